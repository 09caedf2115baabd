//! `icub_sim`: the MuJoCo iCub ([`crate::sim`]) as a node: when to publish what, lock-step
//! with a controller, real-time pacing, commands per part.

pub mod adapter;
pub mod commands;
pub mod lock_step;
pub mod pacing;
pub mod params;
pub mod schedule;
pub mod shell;
pub mod trajectory;
