//! The LASA research (issue 3 item 7, issue 10 item 4): SEDS against an unconstrained GMR on
//! the LASA handwriting shapes ([`benchmark`]), the diffeomorphism fitted so that the
//! demonstrations straighten for SEDS ([`warp`]; its runtime half, which the nodes and model
//! files use, is `ds::diffeomorphism`), and the markdown table of `cds_reach lasa` ([`table`]).
//! The examples `lasa_held_out` and `lasa_lyapunov_bound` are research runs on it.

pub mod benchmark;
pub mod table;
pub mod warp;
