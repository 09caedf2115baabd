//! The head and torso joints over the last seconds, so that each stereo pair is
//! triangulated with the camera poses of its own instant (seed 002 §3.4: the eyes move).

use std::collections::VecDeque;

use crate::robot::solve::gaze::HeadReading;

/// Readings within `span_ns` of the newest, oldest first.
#[derive(Debug, Clone)]
pub struct PoseHistory {
    readings: VecDeque<HeadReading>,
    span_ns: i64,
}

impl PoseHistory {
    pub fn new(span_ns: i64) -> Self {
        PoseHistory { readings: VecDeque::with_capacity(256), span_ns }
    }

    /// Adds a reading; readings older than the span before it are dropped.
    pub fn push(&mut self, r: HeadReading) {
        let stamp = r.stamp_ns;
        self.readings.push_back(r);
        while self.readings.front().is_some_and(|s| s.stamp_ns < stamp - self.span_ns) {
            self.readings.pop_front();
        }
    }

    /// The reading nearest in time to `stamp_ns`, if within `tolerance_ns`.
    pub fn nearest(&self, stamp_ns: i64, tolerance_ns: i64) -> Option<&HeadReading> {
        let s = self.readings.iter().min_by_key(|s| (s.stamp_ns - stamp_ns).abs())?;
        ((s.stamp_ns - stamp_ns).abs() <= tolerance_ns).then_some(s)
    }

    pub fn len(&self) -> usize {
        self.readings.len()
    }

    pub fn is_empty(&self) -> bool {
        self.readings.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::solve::gaze::HeadJoints;

    fn at(stamp_ns: i64) -> HeadReading {
        HeadReading { stamp_ns, torso: [0.0; 3], head: HeadJoints::default() }
    }

    #[test]
    fn nearest_within_tolerance_and_old_readings_dropped() {
        let mut h = PoseHistory::new(100);
        for t in [0, 40, 80, 120, 160] {
            h.push(at(t));
        }
        assert_eq!(h.len(), 3, "0 and 40 are more than 100 older than 160");
        assert_eq!(h.nearest(85, 10).map(|r| r.stamp_ns), Some(80));
        assert!(h.nearest(100, 10).is_none());
        assert!(h.nearest(40, 30).is_none(), "dropped");
    }
}
