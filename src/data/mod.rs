//! Data in and out of files: demonstrations (CSV), the LASA set, model files, synthetic toys.

pub mod demo_csv;
pub mod demos;
pub mod lasa;
pub mod model_file;
pub mod starter_models;
pub mod synthetic;
