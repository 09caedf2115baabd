//! `arm_hand_coupling`: `ξ̃h = E[ξh | Ψ(ξa)]` for every `/cds/arm_state`, on
//! `/cds/hand_desired` (seed 002 §3.2, Algorithm 1).

use cds_reach::nodes::coupling_node::{shell::run, ARM_HAND as NODE};

fn main() {
    if let Err(e) = run(&NODE) {
        eprintln!("{}: {e:#}", NODE.name);
        std::process::exit(1);
    }
}
