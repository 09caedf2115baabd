//! A joint trajectory followed in the simulator, as ros2_control's joint_trajectory_controller
//! follows one: from the joints' positions when it arrives, through each point at its
//! `time_from_start`, the commanded position linear in sim time between two knots,
//!
//!   q(t) = q_k + (t − t_k) / (t_{k+1} − t_k) · (q_{k+1} − q_k),   t_k ≤ t ≤ t_{k+1},
//!
//! and the last point held after its time. A zero stamp starts it on arrival; another stamp
//! is its start in sim time.

use thiserror::Error;

use crate::robot::Part;

/// Why a trajectory is refused (nothing of it moves).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TrajectoryRefused {
    #[error("no joint names or no points")]
    Empty,
    #[error("`{joint}` is not a joint of {part}")]
    UnknownJoint { joint: String, part: Part },
    #[error("joint `{0}` is named twice")]
    NamedTwice(String),
    #[error("point {index}: {found} positions for {expected} joints")]
    Length { index: usize, found: usize, expected: usize },
    #[error("point {index}: a position or its time is not finite")]
    NotFinite { index: usize },
    #[error("point {index}: time_from_start {at:.3} s is not after the point before ({before:.3} s)")]
    NotIncreasing { index: usize, at: f64, before: f64 },
    #[error("the stamp is {0:.1} s from the simulator's time (a wall-clock stamp? send 0 to start on arrival)")]
    StartFarOff(f64),
}

/// Farthest a stamped start may lie from the simulator's time.
pub const MAX_START_OFFSET_S: f64 = 10.0;

/// A trajectory being followed by one part.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryFollower {
    pub part: Part,
    names: Vec<String>,
    /// (sim time [ns], positions in `names` order), strictly increasing in time after the
    /// first (the start, at the positions on arrival).
    knots: Vec<(i64, Vec<f64>)>,
}

impl TrajectoryFollower {
    /// Checks a trajectory of `part` that arrived at sim time `now_ns`. `points`:
    /// (time_from_start [s], positions in `names` order); `stamp_ns` 0 = start now;
    /// `current(name)` = a joint's position now.
    pub fn new(
        part: Part,
        names: Vec<String>,
        points: &[(f64, Vec<f64>)],
        stamp_ns: i64,
        now_ns: i64,
        current: impl Fn(&str) -> f64,
    ) -> Result<Self, TrajectoryRefused> {
        if names.is_empty() || points.is_empty() {
            return Err(TrajectoryRefused::Empty);
        }
        for (k, name) in names.iter().enumerate() {
            if !part.has_joint(name) {
                return Err(TrajectoryRefused::UnknownJoint { joint: name.clone(), part });
            }
            if names[..k].contains(name) {
                return Err(TrajectoryRefused::NamedTwice(name.clone()));
            }
        }
        let start_ns = if stamp_ns == 0 { now_ns } else { stamp_ns };
        let offset_s = (start_ns - now_ns) as f64 * 1e-9;
        if offset_s.abs() > MAX_START_OFFSET_S {
            return Err(TrajectoryRefused::StartFarOff(offset_s));
        }
        let mut knots = vec![(start_ns, names.iter().map(|n| current(n)).collect::<Vec<_>>())];
        let mut before = f64::NEG_INFINITY;
        for (index, (at, positions)) in points.iter().enumerate() {
            if positions.len() != names.len() {
                return Err(TrajectoryRefused::Length { index, found: positions.len(), expected: names.len() });
            }
            if !at.is_finite() || positions.iter().any(|q| !q.is_finite()) {
                return Err(TrajectoryRefused::NotFinite { index });
            }
            if *at <= before || *at < 0.0 {
                return Err(TrajectoryRefused::NotIncreasing { index, at: *at, before: before.max(0.0) });
            }
            before = *at;
            knots.push((start_ns + (at * 1e9).round() as i64, positions.clone()));
        }
        Ok(TrajectoryFollower { part, names, knots })
    }

    /// The joints it moves.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The commanded positions at sim time `t_ns` (in [`TrajectoryFollower::names`] order);
    /// `None` before the start.
    pub fn positions_at(&self, t_ns: i64) -> Option<Vec<f64>> {
        let (t0, _) = self.knots.first()?;
        if t_ns < *t0 {
            return None;
        }
        let after = self.knots.iter().position(|(t, _)| *t > t_ns);
        let Some(k) = after else {
            return self.knots.last().map(|(_, q)| q.clone());
        };
        let ((ta, qa), (tb, qb)) = (&self.knots[k - 1], &self.knots[k]);
        let s = (t_ns - ta) as f64 / (tb - ta) as f64;
        Some(qa.iter().zip(qb).map(|(a, b)| a + s * (b - a)).collect())
    }

    /// Whether the last point's time has passed.
    pub fn finished(&self, t_ns: i64) -> bool {
        self.knots.last().is_none_or(|(t, _)| t_ns >= *t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: i64 = 1_000_000_000;

    fn elbow(points: &[(f64, Vec<f64>)], stamp: i64) -> Result<TrajectoryFollower, TrajectoryRefused> {
        TrajectoryFollower::new(Part::RightArm, vec!["r_elbow".into()], points, stamp, 5 * S, |_| 0.2)
    }

    #[test]
    fn positions_are_interpolated_from_the_arrival_through_each_point_and_the_last_held() {
        let t = elbow(&[(1.0, vec![0.6]), (2.0, vec![1.2])], 0).expect("a good trajectory");
        assert_eq!(t.positions_at(4 * S), None, "before the start");
        let at = |s: f64| t.positions_at(5 * S + (s * 1e9) as i64).expect("started")[0];
        assert!((at(0.0) - 0.2).abs() < 1e-12, "starts where the joint was");
        assert!((at(0.5) - 0.4).abs() < 1e-12);
        assert!((at(1.5) - 0.9).abs() < 1e-12);
        assert!((at(3.0) - 1.2).abs() < 1e-12, "the last point held");
        assert!(!t.finished(6 * S) && t.finished(7 * S));
        let stamped = elbow(&[(1.0, vec![0.6])], 6 * S).expect("a stamped start");
        assert_eq!(stamped.positions_at(5 * S + S / 2), None, "waits for its stamp");
    }

    #[test]
    fn bad_trajectories_are_refused_with_the_reason() {
        let refuse = |points: &[(f64, Vec<f64>)], stamp: i64| elbow(points, stamp).unwrap_err();
        assert_eq!(refuse(&[], 0), TrajectoryRefused::Empty);
        assert!(matches!(refuse(&[(1.0, vec![0.1, 0.2])], 0), TrajectoryRefused::Length { expected: 1, found: 2, .. }));
        assert!(matches!(refuse(&[(1.0, vec![f64::NAN])], 0), TrajectoryRefused::NotFinite { index: 0 }));
        assert!(matches!(
            refuse(&[(1.0, vec![0.1]), (1.0, vec![0.2])], 0),
            TrajectoryRefused::NotIncreasing { index: 1, .. }
        ));
        assert!(matches!(refuse(&[(1.0, vec![0.1])], 1_700_000_000 * S), TrajectoryRefused::StartFarOff(_)));
        let other =
            TrajectoryFollower::new(Part::RightArm, vec!["neck_pitch".into()], &[(1.0, vec![0.1])], 0, 0, |_| 0.0);
        assert!(matches!(other, Err(TrajectoryRefused::UnknownJoint { .. })));
        let twice = TrajectoryFollower::new(
            Part::RightArm,
            vec!["r_elbow".into(), "r_elbow".into()],
            &[(1.0, vec![0.1, 0.1])],
            0,
            0,
            |_| 0.0,
        );
        assert_eq!(twice.unwrap_err(), TrajectoryRefused::NamedTwice("r_elbow".into()));
    }
}
