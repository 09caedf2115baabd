//! The node's clock: sim time from `/clock` when `use_sim_time` is true, else wall time.

use crate::msgs::builtin_interfaces::Time;

/// Reads the time the way the node was configured to.
pub trait NodeClock {
    /// Now, in nanoseconds (sim time starts at 0).
    fn now_ns(&self) -> i64;
    fn now(&self) -> Time {
        Time::from_nanos(self.now_ns())
    }
}

impl NodeClock for ros2_client::Node {
    fn now_ns(&self) -> i64 {
        self.time_now().to_nanos()
    }
}

/// A clock that tests set by hand.
#[derive(Debug, Default, Clone, Copy)]
pub struct ManualClock(pub i64);

impl NodeClock for ManualClock {
    fn now_ns(&self) -> i64 {
        self.0
    }
}
