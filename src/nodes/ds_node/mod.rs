//! The three DS nodes of the CDS (`gaze_ds`, `arm_ds`, `hand_ds`): one generic DS level
//! ([`level`]) and, per node, what turns its state into joint commands.

pub mod adapter;
pub mod arm;
pub mod gaze;
pub mod hand;
pub mod level;
pub mod params;
