//! One folder per node: its pure core (`step(inputs, now) -> outputs`, no ROS), its
//! parameters, and the adapter between messages and the core (the only file of a node that
//! imports `msgs`). The binaries in `src/bin/` wire these to the ROS shell.

pub mod control_clock;
pub mod coupling_node;
pub mod ds_node;
pub mod forward_planner;
pub mod icub_sim;
pub mod vision_segmentation;
pub mod watchdog;
