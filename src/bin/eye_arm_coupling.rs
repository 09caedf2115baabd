//! `eye_arm_coupling`: `ξ̃a = E[ξa | Ψ(ξe)]` for every `/cds/eye_state`, on
//! `/cds/arm_desired` (seed 002 §3.2, Algorithm 1).

use cds_reach::nodes::coupling_node::{shell::run, EYE_ARM as NODE};

fn main() {
    if let Err(e) = run(&NODE) {
        eprintln!("{}: {e:#}", NODE.name);
        std::process::exit(1);
    }
}
