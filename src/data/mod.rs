//! Data in and out of files: demonstrations (`demonstration`: the trajectories a DS learns from
//! in their CSV, the eye–arm–hand recordings in theirs, and the synthesised study), the LASA
//! set, model files, hand configurations, the starter models, seeded random models.

pub mod demonstration;
pub mod hand_configurations;
pub mod lasa;
pub mod model_file;
pub mod random_models;
pub mod starter_models;
