//! SEDS (Khansari-Zadeh & Billard): GMM dynamics made globally stable by construction.

pub mod fit;
pub mod lyapunov;
pub mod objective;
pub mod params;
pub mod reproduction;
