//! The `cds_reach` multi-tool: user commands, one module each.

pub mod bag;
pub mod demo;
pub mod kin;
pub mod probe;
