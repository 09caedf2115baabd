//! Online dynamical systems of seed 002 (§3.1–3.2), what a node runs each cycle: GMR (eq. 5–6),
//! DS dynamics, couplings, the cascade of Algorithm 1, roll-outs and the rest-posture query.

// `!(a > b)` is used on purpose: it is true for NaN, which must fail the check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Index loops keep the small dense linear algebra close to the written maths.
#![allow(clippy::needless_range_loop)]

pub mod cascade;
pub mod coupling;
pub mod diffeomorphism;
pub mod dynamics;
pub mod error;
pub mod gaussian;
pub mod gmm;
pub mod gmr;
pub mod logsumexp;
pub mod lyapunov;
pub mod posture;
pub mod rollout;
pub mod stability;

pub use error::{CdsError, Result};
