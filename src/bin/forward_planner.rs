//! `forward_planner`: predicts the reach toward the target with the eye–arm CDS, tags the
//! objects in its way, makes them via points, and hands the CDS nodes one task segment at
//! a time (seed 002 §3.2 end, §3.3). Takes `/vision/objects`, `/icub/joint_states` (palm),
//! `/cds/hand_state`; publishes `/planner/obstacles`, `/planner/segment` and, for RViz /
//! Foxglove, `/planner/markers` (visualization_msgs/MarkerArray) (latched).

fn main() {
    if let Err(e) = cds_reach::nodes::forward_planner::shell::run() {
        eprintln!("forward_planner: {e:#}");
        std::process::exit(1);
    }
}
