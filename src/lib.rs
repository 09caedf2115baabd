//! cds_reach: coupled dynamical systems for eye–arm–hand coordination (seed 002,
//! Lukic, Santos-Victor & Billard) on a MuJoCo-simulated iCub, as ROS 2 nodes.
//!
//! Module map (one line each; see ARCHITECTURE.md for the data flow):
//! - [`msgs`]: serde mirrors of the ROS 2 messages (standard and `cds_reach_msgs`), `.msg` parser.
//! - [`ros`]: the thin node shell: `--ros-args`, parameters, QoS presets, sim time, rosout, watchdog.
//! - [`bag`]: rosbag2 (MCAP) recording, reading and playback.
//! - [`types`]: one type per concept: sides, the camera model, frames, typed DS states.
//! - [`ds`]: online dynamical systems: GMR, dynamics, couplings, the Algorithm 1 cascade, roll-out.
//! - [`learn`]: offline learning: EM, SEDS, training, cross-validation, scores.
//! - [`data`]: demonstrations, LASA, model files.
//! - [`plot`]: PNG plots.
//! - [`nodes`]: each node's pure core, parameters and message adapters.
//! - [`cli`]: the `cds_reach` user commands.
//! - [`robot`]: the iCub from `urdf/icub.urdf`: names, chains, FK, Jacobians, solvers (palm IK, gaze).
//! - [`sim`]: the MuJoCo iCub: scenes, model from the URDF, physics, ray-cast cameras, ground truth.
//! - [`vision`]: log-polar stereo colour segmentation, blobs, retinal error, triangulation (seed 002 §3.4).
//! - [`launch`]: the suite's processes, started and stopped together.
//! - [`run_report`]: what a run did, read back from its bag (report.json, plot series).
//! - [`recorded_demonstration`]: a bag of the running suite as an eye–arm–hand demonstration.
//! - [`paths`]: where the checkout's config, models and venv are.

pub mod bag;
pub mod cli;
pub mod data;
pub mod ds;
pub mod launch;
pub mod learn;
pub mod msgs;
pub mod nodes;
pub mod paths;
pub mod plan;
pub mod plot;
pub mod recorded_demonstration;
pub mod robot;
pub mod ros;
pub mod run_report;
pub mod sim;
pub mod types;
pub mod vision;
