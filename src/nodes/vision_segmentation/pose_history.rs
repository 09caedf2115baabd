//! The head and torso joints over the last seconds, so that each stereo pair is
//! triangulated with the camera poses of its own instant (seed 002 §3.4: the eyes move).

use std::collections::VecDeque;

use crate::robot::solve::gaze::HeadReading;

/// Most readings kept, whatever their stamps (a span of 2 s at the simulator's 100 Hz is 200).
pub const MAX_READINGS: usize = 1024;

/// Readings within `span_ns` of the newest, oldest first, at most [`MAX_READINGS`]. Stamps
/// only move forward within one run: a reading older than the newest starts the history
/// again (a new simulator run: the earlier run's poses must not be matched to this run's
/// images), and one with the newest's stamp replaces it.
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
        match self.readings.back().map(|b| b.stamp_ns) {
            Some(newest) if stamp < newest => self.readings.clear(),
            Some(newest) if stamp == newest => {
                self.readings.pop_back();
            }
            _ => {}
        }
        if self.readings.len() >= MAX_READINGS {
            self.readings.pop_front();
        }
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

    /// Whether torso and head held still over the `window_ns` before `stamp_ns`: the
    /// readings cover the window and no joint moved more than `max_rad` from its value at
    /// `stamp_ns` (the reading nearest it).
    pub fn steady(&self, stamp_ns: i64, window_ns: i64, max_rad: f64) -> bool {
        let Some(now) = self.nearest(stamp_ns, window_ns) else { return false };
        let joints = |r: &HeadReading| {
            let h = r.head;
            [
                r.torso[0],
                r.torso[1],
                r.torso[2],
                h.neck_pitch,
                h.neck_roll,
                h.neck_yaw,
                h.eyes_tilt,
                h.eyes_version,
                h.eyes_vergence,
            ]
        };
        let reference = joints(now);
        let covered = self.readings.front().is_some_and(|r| r.stamp_ns <= stamp_ns - window_ns);
        covered
            && self
                .readings
                .iter()
                .filter(|r| r.stamp_ns >= stamp_ns - window_ns && r.stamp_ns <= stamp_ns)
                .all(|r| joints(r).iter().zip(&reference).all(|(a, b)| (a - b).abs() <= max_rad))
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
    fn steady_needs_the_whole_window_still_within_the_angle() {
        let ms = 1_000_000;
        let mut h = PoseHistory::new(2_000 * ms);
        for i in 0..20 {
            let mut r = at(i * 10 * ms);
            // the eyes turn 2 rad/s until 100 ms, then hold
            r.head.eyes_version = 2.0 * (i.min(10) as f64 * 0.01);
            h.push(r);
        }
        let deg = std::f64::consts::PI / 180.0;
        assert!(!h.steady(50 * ms, 80 * ms, deg), "the window reaches before the first reading");
        assert!(!h.steady(150 * ms, 80 * ms, deg), "moved 3.4° within the 80 ms before 150 ms");
        assert!(h.steady(190 * ms, 80 * ms, deg), "still since 100 ms");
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

    #[test]
    fn a_new_simulator_run_clears_the_poses_of_the_earlier_one() {
        let mut h = PoseHistory::new(2_000);
        for t in (0..=5_000).step_by(10) {
            h.push(at(t));
        }
        // the simulator restarted: its clock begins again at 1000
        h.push(at(1_000));
        assert_eq!(h.len(), 1);
        assert!(h.nearest(4_000, 50).is_none(), "no pose of the earlier run");
        assert_eq!(h.nearest(1_005, 10).map(|r| r.stamp_ns), Some(1_000));
    }

    #[test]
    fn equal_stamps_and_a_long_span_do_not_grow_the_history() {
        let mut h = PoseHistory::new(i64::MAX / 4);
        for _ in 0..10_000 {
            h.push(at(7));
        }
        assert_eq!(h.len(), 1, "a stamp that never advances replaces its reading");
        for t in 0..10_000 {
            h.push(at(8 + t));
        }
        assert_eq!(h.len(), MAX_READINGS);
    }
}
