//! QoS presets, named for what the data is.

use std::time::Duration;

use ros2_client::qos::{Durability, History, Reliability, WhenFull};
use ros2_client::QosProfile;

/// What kind of data a topic carries, which fixes its QoS.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QosPreset {
    /// Camera images, joint states at high rate: best effort, keep last 5
    /// (rclpy's `qos_profile_sensor_data`).
    SensorData,
    /// Joint commands, DS states: reliable, keep last 10, volatile (ROS default).
    Command,
    /// Slowly changing state a late joiner must get (task segment, obstacle tags,
    /// camera info): reliable, transient local, keep last 1.
    LatchedState,
    /// `/clock`: best effort, keep last 1 (as Gazebo and rosbag2 publish it).
    Clock,
    /// `/rosout`: rcl's `rcl_qos_profile_rosout_default`: reliable, transient local, keep
    /// last 1000, lifespan 10 s, so that a late `ros2 topic echo /rosout` gets what an rcl
    /// node would give it.
    Rosout,
}

impl QosPreset {
    pub fn profile(self) -> QosProfile {
        let reliable = Reliability::Reliable { when_full: WhenFull::Wait(Duration::from_millis(100)) };
        let base = QosProfile::publisher_default();
        match self {
            QosPreset::SensorData => base
                .reliability(Reliability::BestEffort)
                .durability(Durability::Volatile)
                .history(History::KeepLast { depth: 5 }),
            QosPreset::Command => {
                base.reliability(reliable).durability(Durability::Volatile).history(History::KeepLast { depth: 10 })
            }
            QosPreset::LatchedState => base
                .reliability(reliable)
                .durability(Durability::TransientLocal)
                .history(History::KeepLast { depth: 1 }),
            QosPreset::Clock => base
                .reliability(Reliability::BestEffort)
                .durability(Durability::Volatile)
                .history(History::KeepLast { depth: 1 }),
            QosPreset::Rosout => base
                .reliability(reliable)
                .durability(Durability::TransientLocal)
                .history(History::KeepLast { depth: 1000 })
                .lifespan(Some(Duration::from_secs(10))),
        }
    }
}
