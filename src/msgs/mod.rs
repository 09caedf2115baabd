//! Serde mirrors of the ROS 2 messages the nodes exchange.
//!
//! Each type serialises to exactly the CDR layout that rosidl generates for its
//! `.msg` definition (fields in order, fixed arrays without length, sequences with a
//! u32 length), so ros2-client carries them to and from any ROS 2 Jazzy peer. The
//! standard types follow the Jazzy definitions; the `cds_reach_msgs` types follow
//! `msgs/msg/*.msg`, and `tests/msg_mirrors.rs` fails if a mirror drifts from them.

pub mod builtin_interfaces;
pub mod cds_reach_msgs;
pub mod geometry_msgs;
pub mod msg_def;
pub mod rcl_interfaces;
pub mod rosgraph_msgs;
pub mod sensor_msgs;
pub mod std_msgs;
pub mod tf2_msgs;
pub mod trajectory_msgs;
pub mod visualization_msgs;

use ros2_client::{Message, MessageTypeName};

/// A message type with its ROS 2 name (`package/msg/Type`).
pub trait RosMessage: Message + Clone + Send + 'static {
    /// The ROS package, e.g. `sensor_msgs`.
    const PACKAGE: &'static str;
    /// The type name inside the package, e.g. `JointState`.
    const NAME: &'static str;

    /// The type name for ros2-client topics.
    fn type_name() -> MessageTypeName {
        MessageTypeName::new(Self::PACKAGE, Self::NAME)
    }

    /// `package/msg/Type`, as ROS 2 tools and rosbag2 spell it.
    fn ros_name() -> String {
        format!("{}/msg/{}", Self::PACKAGE, Self::NAME)
    }
}

/// Declares the ROS name of a mirror type and marks it as a ros2-client message.
macro_rules! ros_message {
    ($ty:ty, $pkg:literal, $name:literal) => {
        impl ros2_client::Message for $ty {}
        impl $crate::msgs::RosMessage for $ty {
            const PACKAGE: &'static str = $pkg;
            const NAME: &'static str = $name;
        }
    };
}
pub(crate) use ros_message;
