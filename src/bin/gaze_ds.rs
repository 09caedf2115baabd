//! `gaze_ds`: the gaze DS of the CDS (seed 002 §3.2): the right camera's retinal error of the
//! visual target driven to zero, turned into neck + eye commands (`/cds/eye_state`,
//! `/icub/head/command`). The node: [`cds_reach::nodes::ds_node`].

use cds_reach::nodes::ds_node::shell::{run, GAZE as NODE};

fn main() {
    if let Err(e) = run(&NODE) {
        eprintln!("{}: {e:#}", NODE.name);
        std::process::exit(1);
    }
}
