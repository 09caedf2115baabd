//! PNG plots of learned models and of runs (plotters, no GUI).

pub mod dynamics;
