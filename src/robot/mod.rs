//! The iCub robot model: the URDF (`urdf/icub.urdf`) is the single truth; joint names,
//! chains between any two links, forward kinematics, geometric Jacobians, and the solvers
//! (palm-position IK with a rest posture, gaze fixation and its inverse).
//!
//! Frames: `root_link` at the waist, x backward, y to the robot's right, z up (as the
//! official iCub URDF). Angles in radians, lengths in metres.

pub mod chain;
pub mod error;
pub mod fixed_chain;
pub mod fk;
pub mod grasp;
pub mod icub;
pub mod jacobian;
pub mod link_frames;
pub mod link_shapes;
pub mod names;
pub mod parts;
pub mod rest_posture;
pub mod solve;
pub mod urdf_model;

pub use chain::Chain;
pub use error::KinError;
pub use fixed_chain::FixedChain;
pub use icub::{Icub, NamedChain, REACH_DOF};
pub use parts::Part;
pub use solve::palm_ik::{IkOutcome, IkSettings, IkSolver, OrientationTask};
pub use urdf_model::RobotModel;
