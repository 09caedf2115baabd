//! Data in and out of files: eye–arm–hand demonstrations (`demonstration`), DS demonstrations (CSV), the LASA set, model files, hand configurations, synthetic toys.

pub mod demo_csv;
pub mod demonstration;
pub mod demos;
pub mod hand_configurations;
pub mod lasa;
pub mod model_file;
pub mod starter_models;
pub mod synthesis;
pub mod synthetic;
