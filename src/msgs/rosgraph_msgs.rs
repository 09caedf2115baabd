//! `rosgraph_msgs`: the simulation clock.

use serde::{Deserialize, Serialize};

use super::builtin_interfaces::Time;

/// `rosgraph_msgs/msg/Clock`, published on `/clock` by the simulator.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Clock {
    pub clock: Time,
}

super::ros_message!(Clock, "rosgraph_msgs", "Clock");
