//! `forward_planner`: the predicted reach, its obstacles and via points (seed 002 §3.2 end,
//! §3.3).

pub mod adapter;
pub mod core;
pub mod cycle;
pub mod give_up;
pub mod grasp_side;
pub mod log;
pub mod occlusion;
pub mod params;
pub mod prediction;
pub mod replay;
pub mod resend;
pub mod sequencer;
pub mod settings;
pub mod setup;
pub mod shell;
pub mod tag_memory;
