//! The `cds_reach` multi-tool: user commands, one module each.

pub mod bag;
pub mod cds;
pub mod demo;
pub mod demos;
pub mod kin;
pub mod lasa;
pub mod models;
pub mod params;
pub mod plan;
pub mod probe;
pub mod progress;
pub mod replay;
pub mod suite;
pub mod train_models;
pub mod values;
