//! `vision_segmentation`: stereo colour segmentation of the eye cameras (seed 002 §3.4).

pub mod adapter;
pub mod core;
pub mod pairing;
pub mod params;
pub mod pose_history;
