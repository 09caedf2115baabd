//! `builtin_interfaces`: Time and Duration.

use serde::{Deserialize, Serialize};

/// `builtin_interfaces/msg/Time`: seconds and nanoseconds since the epoch (or sim start).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct Time {
    pub sec: i32,
    pub nanosec: u32,
}

impl Time {
    /// The time `nanos` nanoseconds after zero; negative values saturate at zero.
    pub fn from_nanos(nanos: i64) -> Self {
        let nanos = nanos.max(0);
        Time { sec: (nanos / 1_000_000_000).min(i32::MAX as i64) as i32, nanosec: (nanos % 1_000_000_000) as u32 }
    }

    /// Nanoseconds since zero.
    pub fn to_nanos(self) -> i64 {
        self.sec as i64 * 1_000_000_000 + self.nanosec as i64
    }

    /// Seconds since zero as a float.
    pub fn to_sec(self) -> f64 {
        self.sec as f64 + self.nanosec as f64 * 1e-9
    }

    /// The wall clock now.
    pub fn now() -> Self {
        let d = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap_or_default();
        Time::from_nanos(d.as_nanos() as i64)
    }
}

impl From<ros2_client::ROSTime> for Time {
    fn from(t: ros2_client::ROSTime) -> Self {
        Time::from_nanos(t.to_nanos())
    }
}

/// `builtin_interfaces/msg/Duration`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Duration {
    pub sec: i32,
    pub nanosec: u32,
}

super::ros_message!(Time, "builtin_interfaces", "Time");
super::ros_message!(Duration, "builtin_interfaces", "Duration");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nanos_round_trip() {
        let t = Time::from_nanos(12_345_678_901);
        assert_eq!(t, Time { sec: 12, nanosec: 345_678_901 });
        assert_eq!(t.to_nanos(), 12_345_678_901);
        assert_eq!(Time::from_nanos(-5), Time::default());
    }
}
