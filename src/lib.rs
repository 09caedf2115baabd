//! cds_reach: coupled dynamical systems for eye–arm–hand coordination (seed 002,
//! Lukic, Santos-Victor & Billard) on a MuJoCo-simulated iCub, as ROS 2 nodes.
//!
//! Module map (one line each; see ARCHITECTURE.md for the data flow):
//! - [`msgs`]: serde mirrors of the ROS 2 messages (standard and `cds_reach_msgs`), `.msg` parser.
//! - [`ros`]: the thin node shell: `--ros-args`, parameters, QoS presets, sim time, rosout, watchdog.
//! - [`bag`]: rosbag2 (MCAP) recording, reading and playback.
//! - [`cds`]: the coupled dynamical systems of seed 002: GMM/EM, GMR, SEDS, couplings, model files.
//! - [`cli`]: the `cds_reach` user commands.
//! - [`kin`]: iCub kinematics from `urdf/icub.urdf`: chains, FK, Jacobians, palm IK, gaze.
//! - [`sim`]: the MuJoCo iCub: scenes, model from the URDF, physics, ray-cast cameras, ground truth.
//! - [`vision`]: log-polar stereo colour segmentation, blobs, retinal error, triangulation (seed 002 §3.4).
//! - [`paths`]: where the checkout's config, models and venv are.

pub mod bag;
pub mod cds;
pub mod cli;
pub mod kin;
pub mod msgs;
pub mod paths;
pub mod ros;
pub mod sim;
pub mod vision;
