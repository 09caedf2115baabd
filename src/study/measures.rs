//! One trial judged as the paper judges a person's (seed 002 §2.5–2.6), from the run's bag:
//! the gaze from the head and eye joints ([`super::gaze_track`]), the palm and the objects
//! from the simulator's truth, never from the planner's word (the planner's via point only
//! says where to look for the speed's dip).
//!
//! - **Side** (Fig. 3a): where the palm is when it passes the obstacle closest — anterior
//!   when it is farther from the body than the obstacle's axis (root x smaller), ventral
//!   when nearer.
//! - **Least distance** (Fig. 3c): palm centre to the obstacle's axis in the table plane (as
//!   the paper's d_safety), over the pass: from the movement's onset until the palm crosses
//!   the obstacle's line across the table (its y; the hand moves from the right to the target
//!   on the left). Not to the grasp: the scenes are the people's table at half scale but the
//!   iCub's hand is not half a person's, so its grasp pose beside the target stands 5.5–6.5
//!   cm from the obstacle's axis, nearer than d_safety, without any pass.
//! - **Arm exit** (footnote 5): the moment of that closest pass, where the arm turns toward
//!   the target. **Gaze exit**: the onset of the saccade away from the obstacle, the end of the
//!   last fixation on it before the grasp. Lead = arm exit − gaze exit (Fig. 7).
//! - **Fixations** count from the task's start (the planner's first segment, the cue): the
//!   gaze at rest before it may fall on any object.
//! - **Speed profile** (Fig. 4): the palm's speed from the onset (speed above
//!   [`ONSET_SPEED`]) to the grasp, its peaks, and its least value within 3 cm of the via
//!   point against its peak before there.

use nalgebra::Point3;
use serde::Serialize;

use super::fixation::{fixations, Fixation};
use super::gaze_track::gaze_track;
use crate::bag::reader::BagMessage;
use crate::msgs::cds_reach_msgs::{SimGroundTruth, TaskSegment};
use crate::msgs::sensor_msgs::JointState;
use crate::robot::solve::gaze::GazeKinematics;
use crate::run_report::palm_speeds;
use crate::sim::scene::{Role, Scene};

/// The palm is moving above this speed [m/s].
pub const ONSET_SPEED: f64 = 0.02;
/// A local speed maximum counts as a peak at this share of the run's highest or more ...
const PEAK_FLOOR: f64 = 0.25;
/// ... and as a peak of its own when the speed between it and the last one falls below this
/// share of the lower of the two.
const PEAK_SEPARATION: f64 = 0.8;

/// Which side the palm passed the obstacle on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// Farther from the body than the obstacle.
    Anterior,
    /// Between the body and the obstacle.
    Ventral,
}

/// One fixation of the trial and the object it is on (`None`: neither).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FixationRecord {
    pub start_s: f64,
    pub end_s: f64,
    pub on: Option<String>,
}

/// What one trial did, by the paper's definitions.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrialMeasures {
    pub side: Option<Side>,
    /// At least one fixation on the obstacle between the start and the grasp.
    pub obstacle_fixated: bool,
    pub obstacle_fixations: usize,
    pub least_palm_obstacle_m: Option<f64>,
    /// Times from the run's start [s].
    pub arm_exit_s: Option<f64>,
    pub gaze_exit_s: Option<f64>,
    /// Arm exit − gaze exit [s]: positive when the gaze leaves first.
    pub gaze_exit_lead_s: Option<f64>,
    pub movement_onset_s: Option<f64>,
    /// The grasp (the simulator's first grasped state), else the run's last truth.
    pub movement_end_s: Option<f64>,
    /// Peaks of the palm's speed between onset and end.
    pub speed_peaks: usize,
    /// Where the highest peak lies, as a share of the movement.
    pub peak_share: Option<f64>,
    /// Least speed within [`super::people::VIA_NEAR`] of the via point over the peak before it.
    pub via_speed_ratio: Option<f64>,
    /// The palm's speed over the movement: (share of the movement, m/s).
    pub speed_profile: Vec<(f64, f64)>,
    /// Every fixation of the run.
    pub fixations: Vec<FixationRecord>,
}

/// One ground truth as the measures need it.
#[derive(Debug, Clone, Copy)]
struct Truth {
    t: f64,
    palm: Point3<f64>,
    /// Where the obstacle's axis meets the table.
    obstacle: Option<Point3<f64>>,
    grasped: bool,
}

/// The run's series that the measures need.
#[derive(Debug, Default)]
struct Series {
    truth: Vec<Truth>,
    /// Where each object first stood (its axis on the table).
    first_places: Vec<(String, Point3<f64>)>,
    joint_states: Vec<JointState>,
    via_point: Option<Point3<f64>>,
    /// The first segment's time [s]: the task's start.
    task_start: Option<f64>,
    t0_ns: Option<i64>,
}

fn read(messages: &[BagMessage], obstacle: &str) -> Series {
    let mut msgs: Vec<&BagMessage> = messages.iter().collect();
    msgs.sort_by_key(|m| m.log_time_ns);
    let mut s = Series::default();
    for m in msgs {
        match m.topic.as_str() {
            "/icub/sim/ground_truth" => {
                let Some(g) = m.decode::<SimGroundTruth>() else { continue };
                let stamp = g.header.stamp.to_nanos();
                let t0 = *s.t0_ns.get_or_insert(stamp);
                if s.first_places.is_empty() {
                    s.first_places = g
                        .object_names
                        .iter()
                        .zip(&g.object_poses)
                        .map(|(n, p)| (n.clone(), Point3::from(p.position)))
                        .collect();
                }
                let at = g
                    .object_names
                    .iter()
                    .position(|n| n == obstacle)
                    .and_then(|k| g.object_poses.get(k))
                    .map(|p| Point3::from(p.position));
                s.truth.push(Truth {
                    t: (stamp - t0) as f64 * 1e-9,
                    palm: Point3::from(g.palm_pose.position),
                    obstacle: at,
                    grasped: g.target_grasped,
                });
            }
            "/icub/joint_states" => {
                if let Some(js) = m.decode::<JointState>() {
                    s.joint_states.push(js);
                }
            }
            "/planner/segment" => {
                if let Some(seg) = m.decode::<TaskSegment>() {
                    if let (None, Some(t0)) = (s.task_start, s.t0_ns) {
                        s.task_start = Some((seg.header.stamp.to_nanos() - t0) as f64 * 1e-9);
                    }
                    if seg.kind == TaskSegment::KIND_VIA_POINT && seg.visual_target_label == obstacle {
                        s.via_point = Some(Point3::from(seg.hand_goal));
                    }
                }
            }
            _ => {}
        }
    }
    s
}

/// Palm speeds (t at the middle of each difference, m/s; [`palm_speeds`]), smoothed over three.
fn speeds(truth: &[Truth]) -> Vec<(f64, f64)> {
    let raw: Vec<(f64, f64)> =
        palm_speeds(truth.iter().map(|x| (x.t, x.palm))).iter().map(|d| ((d.from + d.to) / 2.0, d.speed)).collect();
    (0..raw.len())
        .map(|k| {
            let w = &raw[k.saturating_sub(1)..(k + 2).min(raw.len())];
            (raw[k].0, w.iter().map(|x| x.1).sum::<f64>() / w.len() as f64)
        })
        .collect()
}

/// The indices of the peaks of `v` (see [`PEAK_FLOOR`], [`PEAK_SEPARATION`]).
fn peaks(v: &[f64]) -> Vec<usize> {
    let top = v.iter().copied().fold(0.0, f64::max);
    let mut out: Vec<usize> = Vec::new();
    for i in 0..v.len() {
        let left = i == 0 || v[i] >= v[i - 1];
        let right = i + 1 == v.len() || v[i] > v[i + 1];
        if !(left && right) || v[i] < PEAK_FLOOR * top {
            continue;
        }
        if let Some(&last) = out.last() {
            let dip = v[last..=i].iter().copied().fold(f64::INFINITY, f64::min);
            if dip > PEAK_SEPARATION * v[i].min(v[last]) {
                if let Some(l) = out.last_mut().filter(|_| v[i] > v[last]) {
                    *l = i;
                }
                continue;
            }
        }
        out.push(i);
    }
    out
}

fn horizontal(a: &Point3<f64>, b: &Point3<f64>) -> f64 {
    (a.x - b.x).hypot(a.y - b.y)
}

/// One trial's measures from its bag's messages, the scene it ran and the robot's gaze
/// kinematics. `None` when the scene has no obstacle.
pub fn measure(messages: &[BagMessage], scene: &Scene, kinematics: &GazeKinematics) -> Option<TrialMeasures> {
    let obstacle = scene.objects.iter().find(|o| o.role == Role::Obstacle)?;
    let s = read(messages, &obstacle.name);
    let speed = speeds(&s.truth);
    let onset = speed.iter().find(|(_, v)| *v > ONSET_SPEED).map(|(t, _)| *t);
    let end = s.truth.iter().find(|x| x.grasped).or(s.truth.last()).map(|x| x.t);
    let in_movement = |t: f64| onset.is_some_and(|o| t >= o) && end.is_some_and(|e| t <= e);
    // the closest pass: arm exit, side, least distance
    let closest = s
        .truth
        .iter()
        .filter(|x| in_movement(x.t))
        .filter_map(|x| x.obstacle.map(|o| (x.t, x.palm, o, horizontal(&x.palm, &o))))
        .take_while(|(_, p, o, _)| p.y >= o.y)
        .min_by(|a, b| a.3.total_cmp(&b.3));
    let side = closest.map(|(_, p, o, _)| if p.x < o.x { Side::Anterior } else { Side::Ventral });
    // the gaze
    let track = gaze_track(&s.joint_states, kinematics, s.t0_ns.unwrap_or(0));
    let all = fixations(&track);
    let on = |f: &Fixation| {
        scene.objects.iter().find_map(|o| {
            let (_, a) = s.first_places.iter().find(|(n, _)| *n == o.name)?;
            let centre = Point3::new(a.x, a.y, a.z + o.shape.volume_centroid_height());
            f.is_on(&centre, o.shape.radius()).then(|| o.name.clone())
        })
    };
    let records: Vec<FixationRecord> =
        all.iter().map(|f| FixationRecord { start_s: f.start, end_s: f.end, on: on(f) }).collect();
    let on_obstacle: Vec<&FixationRecord> = records
        .iter()
        .filter(|f| s.task_start.is_none_or(|t| f.start_s >= t) && end.is_none_or(|e| f.start_s < e))
        .filter(|f| f.on.as_deref() == Some(obstacle.name.as_str()))
        .collect();
    let gaze_exit = on_obstacle.last().map(|f| f.end_s);
    let arm_exit = closest.map(|c| c.0);
    // the speed profile
    let moving: Vec<(f64, f64)> = speed.iter().copied().filter(|(t, _)| in_movement(*t)).collect();
    let peak_idx = peaks(&moving.iter().map(|x| x.1).collect::<Vec<_>>());
    let span = match (onset, end) {
        (Some(o), Some(e)) if e > o => Some((o, e - o)),
        _ => None,
    };
    let share = |t: f64| span.map_or(0.0, |(o, d)| (t - o) / d);
    let highest = peak_idx.iter().copied().max_by(|a, b| moving[*a].1.total_cmp(&moving[*b].1));
    let via_speed_ratio = s.via_point.and_then(|via| {
        let near: Vec<(f64, f64)> = moving
            .iter()
            .copied()
            .filter(|(t, _)| {
                s.truth
                    .iter()
                    .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
                    .is_some_and(|x| (x.palm - via).norm() <= super::people::VIA_NEAR)
            })
            .collect();
        let (t_min, v_min) = near.into_iter().min_by(|a, b| a.1.total_cmp(&b.1))?;
        let before = moving.iter().filter(|(t, _)| *t <= t_min).map(|x| x.1).fold(0.0, f64::max);
        (before > 0.0).then(|| v_min / before)
    });
    Some(TrialMeasures {
        side,
        obstacle_fixated: !on_obstacle.is_empty(),
        obstacle_fixations: on_obstacle.len(),
        least_palm_obstacle_m: closest.map(|c| c.3),
        arm_exit_s: arm_exit,
        gaze_exit_s: gaze_exit,
        gaze_exit_lead_s: arm_exit.zip(gaze_exit).map(|(a, g)| a - g),
        movement_onset_s: onset,
        movement_end_s: end,
        speed_peaks: peak_idx.len(),
        peak_share: highest.map(|i| share(moving[i].0)),
        via_speed_ratio,
        speed_profile: moving.iter().map(|(t, v)| (share(*t), *v)).collect(),
        fixations: records,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bell_has_one_peak_and_a_dip_between_two_bells_makes_two() {
        let bell = |x: f64| (-(x * x) / 0.02).exp();
        let one: Vec<f64> = (0..=100).map(|k| bell(k as f64 / 100.0 - 0.5)).collect();
        assert_eq!(peaks(&one).len(), 1);
        let two: Vec<f64> =
            (0..=100).map(|k| bell(k as f64 / 100.0 - 0.3) + 0.8 * bell(k as f64 / 100.0 - 0.7)).collect();
        assert_eq!(peaks(&two).len(), 2);
        // a shallow shoulder is no peak of its own
        let shoulder: Vec<f64> =
            (0..=100).map(|k| bell(k as f64 / 100.0 - 0.4) + 0.9 * bell(k as f64 / 100.0 - 0.55)).collect();
        assert_eq!(peaks(&shoulder).len(), 1);
    }

    #[test]
    fn speeds_are_taken_over_the_truths_period_and_smoothed() {
        let at = |k: usize| Truth {
            t: k as f64 / 30.0,
            palm: Point3::new(0.1 * k as f64 / 30.0, 0.0, 0.0),
            obstacle: None,
            grasped: false,
        };
        let truth: Vec<Truth> = (0..30).map(at).collect();
        let v = speeds(&truth);
        assert_eq!(v.len(), 29);
        assert!(v.iter().all(|(_, s)| (s - 0.1).abs() < 1e-9), "{v:?}");
    }
}
