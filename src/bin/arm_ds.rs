//! `arm_ds`: the arm DS of the CDS (seed 002 §3.2–3.3): palm − goal, pulled to the eye→arm
//! coupling's `/cds/arm_desired`, then palm IK with a rest posture (`/cds/arm_state`,
//! `/icub/{torso,right_arm}/command`). The node: [`cds_reach::nodes::ds_node`].

use cds_reach::nodes::ds_node::shell::{run, ARM as NODE};

fn main() {
    if let Err(e) = run(&NODE) {
        eprintln!("{}: {e:#}", NODE.name);
        std::process::exit(1);
    }
}
