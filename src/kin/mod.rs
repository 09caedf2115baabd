//! iCub robot model and kinematics: the URDF (`urdf/icub.urdf`) is the single truth;
//! chains between any two links, forward kinematics, geometric Jacobians, palm-position
//! IK with a rest posture, and gaze (fixation point and its inverse).
//!
//! Frames: `root_link` at the waist, x backward, y to the robot's right, z up (as the
//! official iCub URDF). Angles in radians, lengths in metres.

pub mod chain;
pub mod error;
pub mod fixed_chain;
pub mod fk;
pub mod gaze;
pub mod icub;
pub mod ik;
pub mod jacobian;
pub mod joint_names;
pub mod urdf_model;

pub use chain::Chain;
pub use error::KinError;
pub use fixed_chain::FixedChain;
pub use icub::Icub;
pub use ik::{IkOutcome, IkSettings, IkSolver};
pub use urdf_model::RobotModel;
