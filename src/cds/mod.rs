//! Math core of cds_reach: GMM/EM, GMR, SEDS and coupled dynamical systems (seed 002 §3.1–3.2).

// `!(a > b)` is used on purpose: it is true for NaN, which must fail the check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Index loops keep the small dense linear algebra close to the written maths.
#![allow(clippy::needless_range_loop)]

pub mod chain;
pub mod coupling;
pub mod cv;
pub mod demo_csv;
pub mod demos;
pub mod dynamics;
pub mod em;
pub mod error;
pub mod evaluate;
pub mod gaussian;
pub mod gmm;
pub mod gmr;
pub mod kmeans;
pub mod lasa;
pub mod logsumexp;
pub mod metrics;
pub mod model_file;
pub mod plot;
pub mod posture;
pub mod seds;
pub mod seds_objective;
pub mod seds_params;
pub mod simulate;
pub mod stability;
pub mod synthetic;
pub mod train;

pub use error::{CdsError, Result};
