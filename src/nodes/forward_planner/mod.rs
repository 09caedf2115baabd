//! `forward_planner`: the predicted reach, its obstacles and via points (seed 002 §3.2 end,
//! §3.3).

pub mod adapter;
pub mod core;
pub mod give_up;
pub mod log;
pub mod occlusion;
pub mod params;
pub mod prediction;
pub mod replay;
pub mod resend;
pub mod setup;
pub mod shell;
