//! `hand_ds`: the hand DS of the CDS (seed 002 §3.2): the nine hand joints − the hand goal,
//! pulled to the arm→hand coupling's `/cds/hand_desired` (`/cds/hand_state`,
//! `/icub/right_hand/command`). The node: [`cds_reach::nodes::ds_node`].

use cds_reach::nodes::ds_node::shell::{run, HAND as NODE};

fn main() {
    if let Err(e) = run(&NODE) {
        eprintln!("{}: {e:#}", NODE.name);
        std::process::exit(1);
    }
}
