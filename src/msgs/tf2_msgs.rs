//! `tf2_msgs`: the message of `/tf` and `/tf_static`. Where no ROS install provides
//! `tf2_msgs` (the PyPI wheels do not), `msgs_fallback/tf2_msgs` defines it for rclpy and
//! the bag writer.

use serde::{Deserialize, Serialize};

use super::geometry_msgs::TransformStamped;

/// `tf2_msgs/msg/TFMessage`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TFMessage {
    pub transforms: Vec<TransformStamped>,
}

super::ros_message!(TFMessage, "tf2_msgs", "TFMessage");
