//! The three DS nodes of the CDS (`gaze_ds`, `arm_ds`, `hand_ds`): one generic DS level
//! ([`level`]), what every DS node does around it ([`node`]), per node the embodiment that
//! turns its state into joint commands ([`gaze`], [`arm`], [`hand`]), and one ROS shell
//! ([`shell`]) with the messages in [`adapter`].

pub mod adapter;
pub mod arm;
pub mod gaze;
pub mod hand;
pub mod level;
pub mod node;
pub mod params;
pub mod shell;
