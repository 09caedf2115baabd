//! The simulated iCub (MuJoCo 3.17 through mujoco-rs): the scene description, the model
//! built from `urdf/icub.urdf` plus the scene, the physics core and its cameras. The ROS
//! shell around it is `src/bin/icub_sim.rs`.

pub mod camera_view;
pub mod divergence;
pub mod error;
pub mod grasp;
pub mod model_builder;
#[cfg(feature = "opengl")]
pub mod opengl_camera;
pub mod primitive_raycast;
pub mod raycast_camera;
pub mod scene;
pub mod sim_core;
pub mod workspace;

pub use divergence::Divergence;
pub use error::SimError;
pub use scene::Scene;
pub use sim_core::{BodyContact, GroundTruth, IcubSim, JointReadings, RendererKind, SimConfig};
pub use workspace::Workspace;
