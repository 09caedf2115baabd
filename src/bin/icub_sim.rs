//! `icub_sim`: the MuJoCo iCub as a ROS 2 node.
//!
//! Publishes `/clock`, `/icub/joint_states`, `/icub/cam/{left,right}/image_raw`,
//! `image_raw/compressed` (PNG or JPEG, off the step thread) and `camera_info`, `/icub/sim/ground_truth` (tests and reports only); takes
//! `/icub/{head,torso,right_arm,right_hand}/command` (JointState positions by name) and
//! `/icub/sim/perturb`. Started with no arguments it runs `config/scenes/default.yaml` in
//! real time and, with no controller, holds its posture. Parameters: `config/icub_sim.yaml`.

fn main() {
    if let Err(e) = cds_reach::nodes::icub_sim::shell::run() {
        eprintln!("icub_sim: {e:#}");
        std::process::exit(1);
    }
}
