//! What a run of the suite did, read back from its bag: success of the grasp (a hold: the
//! target rose with the palm and stayed upright), time to grasp, clearances, obstacle
//! contacts, the planner's tags and via points, re-plans, segments, the arm's speed near
//! the via point; and the time series the run's plots show.

use nalgebra::Point3;
use serde::Serialize;

use crate::bag::reader::BagMessage;
use crate::msgs::cds_reach_msgs::{DsState, ObstacleTag, ObstacleTags, SimGroundTruth, TaskSegment};

/// A lift counts when the palm rose at least this much (the lift's 5 cm, within 1 cm) (m) ...
pub const LIFT_RISE: f64 = 0.04;
/// ... and the target rose with it, within this distance of the palm's rise (m) (issue 9:
/// "the arm lifts the palm by 5 cm, and success means the target rose with the palm (within
/// 1 cm) and stayed upright").
pub const LIFT_TOLERANCE: f64 = 0.01;
/// The arm's speed minimum is sought within this distance of a via point (m).
const NEAR_VIA: f64 = 0.05;

/// A tag as the planner last published it.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TagReport {
    pub label: String,
    pub tag: &'static str,
    pub side: Option<&'static str>,
    pub position: [f64; 3],
    pub via_point: Option<[f64; 3]>,
    pub predicted_clearance: f64,
}

/// A task segment and when it began.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SegmentReport {
    pub index: u32,
    pub kind: &'static str,
    pub visual_target: String,
    pub start_s: f64,
    pub palm_goal: [f64; 3],
}

/// `report.json`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RunReport {
    pub success: bool,
    pub reason: String,
    /// Why the planner stopped the reach, if its last segment was a stop (the target unseen
    /// past its deadline, or out of reach).
    pub stop_reason: Option<String>,
    /// The simulator reported its physics diverged (the run is not judged on its motion).
    pub sim_diverged: bool,
    pub duration_s: f64,
    pub time_to_grasp_s: Option<f64>,
    pub target_rise_m: f64,
    pub palm_rise_m: f64,
    pub target_upright: bool,
    /// The simulator's truth at the end: the target grasped and off the table.
    pub target_held: bool,
    /// Smallest horizontal distance palm centre – obstacle centre (as the paper's d_safety).
    pub min_palm_obstacle_m: Option<f64>,
    /// Smallest distance between the right arm's collision shapes (shoulder to fingertips) and
    /// the obstacle's, from the simulator (ground truth at 30 Hz; negative: interpenetration).
    pub min_arm_obstacle_m: Option<f64>,
    /// How long before the arm the gaze left the obstacle (s): from the end of the via segment
    /// (the gaze turns to the next target) to the palm's closest approach to the via point,
    /// where the arm turns away from the obstacle (people: the gaze leaves ~200 ms, median,
    /// before the arm; seed 002 §2). Negative: the arm left first.
    pub gaze_exit_lead_s: Option<f64>,
    pub obstacle_contact: bool,
    pub obstacle_contact_steps: u32,
    pub tags: Vec<TagReport>,
    pub replans: usize,
    pub segments: Vec<SegmentReport>,
    /// Lowest palm speed within 5 cm of a via point (m/s).
    pub arm_speed_min_near_via: Option<f64>,
    /// Peak palm speed (m/s).
    pub arm_speed_max: f64,
    /// Reactions to the perturbations (ground truth at 30 Hz: ±33 ms).
    pub reactions: Vec<Reaction>,
}

/// The series behind the plots.
#[derive(Debug, Clone, Default)]
pub struct RunSeries {
    pub palm: Vec<(f64, Point3<f64>)>,
    pub objects: Vec<(String, Point3<f64>)>,
    pub predicted_paths: Vec<Vec<Point3<f64>>>,
    pub via_points: Vec<Point3<f64>>,
    /// The approach points after a via point, as published (a new one when it moved by 5 mm).
    pub approach_points: Vec<Point3<f64>>,
    pub eye: Vec<(f64, f64)>,
    pub arm: Vec<(f64, f64)>,
    pub hand: Vec<(f64, f64)>,
    /// |ξ̃h|: the hand's desired state as the arm–hand coupling last asked it, per hand state.
    pub hand_desired: Vec<(f64, f64)>,
    pub speed: Vec<(f64, f64)>,
    pub events: Vec<(f64, String)>,
    /// Every palm goal the planner published, with its time and segment kind.
    pub palm_goals: Vec<(f64, &'static str, Point3<f64>)>,
    /// When the simulator moved an object (its perturbation counter went up).
    pub perturbations: Vec<f64>,
    /// Per perturbation: how long until the planner's palm goal, and until the arm's goal (the
    /// cycle of its first changed command), moved by more than 2 cm (s).
    pub reactions: Vec<Reaction>,
}

/// Latencies of the reaction to one perturbation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Reaction {
    pub at_s: f64,
    pub planner_s: Option<f64>,
    pub arm_s: Option<f64>,
}

/// Palm speeds are differences over at least this long (s): the ground truth's 30 Hz period
/// less its jitter.
const SPEED_MIN_DT: f64 = 0.025;

/// One palm speed: the distance from the sample at `from` to the one at `to` (where the palm
/// is `at`) over their time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PalmSpeed {
    pub from: f64,
    pub to: f64,
    pub at: Point3<f64>,
    pub speed: f64,
}

/// The palm's speeds along time-ordered samples, each a difference over at least
/// [`SPEED_MIN_DT`] (the samples between are skipped).
pub fn palm_speeds(palm: impl IntoIterator<Item = (f64, Point3<f64>)>) -> Vec<PalmSpeed> {
    let mut out = Vec::new();
    let mut from: Option<(f64, Point3<f64>)> = None;
    for (t, p) in palm {
        match from {
            Some((t0, p0)) if t - t0 >= SPEED_MIN_DT => {
                out.push(PalmSpeed { from: t0, to: t, at: p, speed: (p - p0).norm() / (t - t0) });
                from = Some((t, p));
            }
            Some(_) => {}
            None => from = Some((t, p)),
        }
    }
    out
}

/// A goal that moved by more than this counts as a reaction (m).
const REACTION_MOVE: f64 = 0.02;

/// How long after `at` the goal series first differs by more than [`REACTION_MOVE`] from its
/// value at `at`.
fn reaction(goals: &[(f64, Point3<f64>)], at: f64) -> Option<f64> {
    let before = goals.iter().rev().find(|(t, _)| *t <= at)?.1;
    goals.iter().find(|(t, g)| *t > at && (g - before).norm() > REACTION_MOVE).map(|(t, _)| t - at)
}

fn p3(p: &Point3<f64>) -> [f64; 3] {
    [p.x, p.y, p.z]
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// How long before the arm the gaze left obstacle `label` (see [`RunReport::gaze_exit_lead_s`]):
/// the start of the segment after its via segment, to the palm's closest approach to the via
/// point (as last published in that segment) within the via segment and the next one.
fn gaze_exit_lead(
    segments: &[SegmentReport],
    palm: &[(f64, Point3<f64>)],
    palm_goals: &[(f64, &str, Point3<f64>)],
    label: &str,
) -> Option<f64> {
    let via = segments.iter().position(|s| s.kind == "via" && s.visual_target == label)?;
    let (start, gaze_leaves) = (segments[via].start_s, segments.get(via + 1)?.start_s);
    let end = segments.get(via + 2).map_or(f64::INFINITY, |s| s.start_s);
    let goal = palm_goals.iter().rev().find(|(t, kind, _)| *kind == "via" && *t < gaze_leaves)?.2;
    let (arm_leaves, _) = palm
        .iter()
        .filter(|(t, _)| (start..end).contains(t))
        .min_by(|a, b| (a.1 - goal).norm().total_cmp(&(b.1 - goal).norm()))?;
    Some(arm_leaves - gaze_leaves)
}

/// Whether the grasp held through the lift: the palm rose by [`LIFT_RISE`] or more, the
/// target rose with it within [`LIFT_TOLERANCE`], stayed upright, and the simulator saw it held
/// off the table (rises from the grasp to the end of the run, m).
/// Where `name` stands in one ground truth (None when this message does not carry it).
fn position_of<'a>(g: &'a SimGroundTruth, name: &str) -> Option<&'a crate::msgs::geometry_msgs::Point> {
    let k = g.object_names.iter().position(|n| n == name)?;
    g.object_poses.get(k).map(|p| &p.position)
}

pub fn is_hold(target_rise: f64, palm_rise: f64, upright: bool, held: bool) -> bool {
    palm_rise >= LIFT_RISE && (target_rise - palm_rise).abs() <= LIFT_TOLERANCE && upright && held
}

/// Reads a run from its bag's messages (any order; sorted by log time here).
pub fn analyse(messages: &[BagMessage]) -> (RunReport, RunSeries) {
    let mut msgs: Vec<&BagMessage> = messages.iter().collect();
    msgs.sort_by_key(|m| m.log_time_ns);
    let t0 = msgs.first().map_or(0, |m| m.log_time_ns);
    let t = |m: &BagMessage| (m.log_time_ns - t0) as f64 * 1e-9;
    let mut s = RunSeries::default();
    let mut truth: Vec<(f64, SimGroundTruth)> = Vec::new();
    let mut tags: Option<ObstacleTags> = None;
    let mut replans = 0;
    let mut segments: Vec<SegmentReport> = Vec::new();
    let mut stop_reason: Option<String> = None;
    let mut arm_goals: Vec<(f64, Point3<f64>)> = Vec::new();
    for m in &msgs {
        match m.topic.as_str() {
            "/icub/sim/ground_truth" => {
                // names and poses side by side, as the simulator publishes them
                if let Some(g) = m.decode::<SimGroundTruth>().filter(|g| g.object_poses.len() == g.object_names.len()) {
                    truth.push((t(m), g));
                }
            }
            "/planner/obstacles" => {
                if let Some(o) = m.decode::<ObstacleTags>() {
                    replans += 1;
                    s.predicted_paths.push(o.predicted_path.iter().map(|p| Point3::from(*p)).collect());
                    tags = Some(o);
                }
            }
            "/planner/segment" => {
                if let Some(seg) = m.decode::<TaskSegment>() {
                    let kind = match (seg.kind, seg.final_segment) {
                        (TaskSegment::KIND_VIA_POINT, _) => "via",
                        (TaskSegment::KIND_APPROACH, _) => "approach",
                        (TaskSegment::KIND_STOP, _) => "stop",
                        (_, true) => "lift",
                        _ => "grasp",
                    };
                    // a stop holds where the palm is: not a goal
                    stop_reason = (seg.kind == TaskSegment::KIND_STOP).then(|| seg.reason.clone());
                    if stop_reason.is_none() {
                        s.palm_goals.push((t(m), kind, Point3::from(seg.hand_goal)));
                    }
                    if segments.last().is_none_or(|l| l.index != seg.index) {
                        s.events.push((t(m), format!("{kind} ({})", seg.visual_target_label)));
                        segments.push(SegmentReport {
                            index: seg.index,
                            kind,
                            visual_target: seg.visual_target_label.clone(),
                            start_s: t(m),
                            palm_goal: [seg.hand_goal.x, seg.hand_goal.y, seg.hand_goal.z],
                        });
                    }
                    let points = match seg.kind {
                        TaskSegment::KIND_VIA_POINT => Some(&mut s.via_points),
                        TaskSegment::KIND_APPROACH => Some(&mut s.approach_points),
                        _ => None,
                    };
                    if let Some(points) = points {
                        let v = Point3::from(seg.hand_goal);
                        if points.last().is_none_or(|l| (l - v).norm() > 0.005) {
                            points.push(v);
                        }
                    }
                }
            }
            topic @ ("/cds/eye_state" | "/cds/arm_state" | "/cds/hand_state") => {
                if let Some(d) = m.decode::<DsState>() {
                    let series = match topic {
                        "/cds/eye_state" => &mut s.eye,
                        "/cds/arm_state" => &mut s.arm,
                        _ => &mut s.hand,
                    };
                    series.push((t(m), norm(&d.state)));
                    if topic == "/cds/hand_state" && !d.desired.is_empty() {
                        s.hand_desired.push((t(m), norm(&d.desired)));
                    }
                    if topic == "/cds/arm_state" && d.attractor.len() == 3 {
                        arm_goals.push((t(m), Point3::new(d.attractor[0], d.attractor[1], d.attractor[2])));
                    }
                }
            }
            _ => {}
        }
    }
    let mut perturbations_seen = 0;
    for (time, g) in &truth {
        s.palm.push((*time, Point3::from(g.palm_pose.position)));
        if g.perturbations > perturbations_seen {
            perturbations_seen = g.perturbations;
            s.perturbations.push(*time);
            s.events.push((*time, "perturbation".into()));
        }
    }
    let planner_goals: Vec<(f64, Point3<f64>)> = s.palm_goals.iter().map(|(t, _, g)| (*t, *g)).collect();
    s.reactions = s
        .perturbations
        .iter()
        .map(|&at| Reaction { at_s: at, planner_s: reaction(&planner_goals, at), arm_s: reaction(&arm_goals, at) })
        .collect();
    // times are the recorder's receive times: two samples delivered together arrive microseconds
    // apart (measured: 1.7 µs for a 0.1 mm step, "46 m/s"), so differences span at least
    // SPEED_MIN_DT
    let mut speed_at = Vec::new();
    for d in palm_speeds(s.palm.iter().copied()) {
        s.speed.push((d.to, d.speed));
        speed_at.push((d.at, d.speed));
    }
    // objects by name in every ground truth (a later one may carry other objects, or fewer)
    let names = truth.first().map(|(_, g)| g.object_names.clone()).unwrap_or_default();
    let obstacle = names.iter().find(|n| *n != "target").cloned();
    if let Some((_, g)) = truth.first() {
        s.objects =
            g.object_names.iter().zip(&g.object_poses).map(|(n, p)| (n.clone(), Point3::from(p.position))).collect();
    }
    let min_palm_obstacle = obstacle.as_ref().and_then(|name| {
        truth
            .iter()
            .filter_map(|(_, g)| {
                let (o, p) = (position_of(g, name)?, &g.palm_pose.position);
                Some(((o.x - p.x).powi(2) + (o.y - p.y).powi(2)).sqrt())
            })
            .reduce(f64::min)
    });
    let min_arm_obstacle =
        truth.iter().map(|(_, g)| g.arm_obstacle_distance).filter(|d| d.is_finite()).reduce(f64::min);
    let gaze_exit_lead = obstacle.as_ref().and_then(|label| gaze_exit_lead(&segments, &s.palm, &s.palm_goals, label));
    let time_to_grasp = truth.iter().find(|(_, g)| g.target_grasped).map(|(t, _)| *t);
    // The hold: from the grasp to the end, the target rose with the palm.
    let (mut target_rise, mut palm_rise, mut upright) = (0.0, 0.0, false);
    if let Some(tg) = time_to_grasp {
        let at_grasp = truth.iter().find(|(t, _)| *t >= tg);
        if let (Some((_, a)), Some((_, b))) = (at_grasp, truth.last()) {
            if let (Some(ta), Some(tb)) = (position_of(a, "target"), position_of(b, "target")) {
                target_rise = tb.z - ta.z;
            }
            palm_rise = b.palm_pose.position.z - a.palm_pose.position.z;
            upright = b.target_upright;
        }
    }
    let last = truth.last().map(|(_, g)| g);
    let held = last.is_some_and(|g| g.target_held);
    let lifted = is_hold(target_rise, palm_rise, upright, held);
    let contact = last.is_some_and(|g| g.obstacle_touched);
    let speed_near_via = speed_at
        .iter()
        .filter(|(p, _)| s.via_points.iter().any(|v| (v - p).norm() < NEAR_VIA))
        .map(|(_, v)| *v)
        .reduce(f64::min);
    let divergence = truth.iter().find(|(_, g)| g.diverged).map(|(t, g)| (*t, g.divergence.clone()));
    let reason = if truth.is_empty() {
        "no ground truth recorded".to_string()
    } else if let Some((at, why)) = &divergence {
        format!("the simulation diverged at {at:.2} s: {why}")
    } else if let Some(why) = stop_reason.as_ref().filter(|_| time_to_grasp.is_none()) {
        format!("the planner stopped the reach: {why}")
    } else if time_to_grasp.is_none() {
        "the target was never grasped".to_string()
    } else if !lifted {
        format!(
            "no hold: target rose {target_rise:.3} m with the palm {palm_rise:.3} m (upright {upright}, held {held})"
        )
    } else if contact {
        "grasped and lifted, but the obstacle was touched".to_string()
    } else {
        "grasped and lifted".to_string()
    };
    let report = RunReport {
        success: lifted && !contact && divergence.is_none(),
        sim_diverged: divergence.is_some(),
        reason,
        stop_reason,
        duration_s: msgs.last().map_or(0.0, |m| t(m)),
        time_to_grasp_s: time_to_grasp,
        target_rise_m: target_rise,
        palm_rise_m: palm_rise,
        target_upright: upright,
        target_held: held,
        min_palm_obstacle_m: min_palm_obstacle,
        min_arm_obstacle_m: min_arm_obstacle,
        gaze_exit_lead_s: gaze_exit_lead,
        obstacle_contact: contact,
        obstacle_contact_steps: last.map_or(0, |g| g.obstacle_contact_steps),
        tags: tags.map(|o| o.obstacles.iter().map(tag_report).collect()).unwrap_or_default(),
        replans,
        segments,
        arm_speed_min_near_via: speed_near_via,
        arm_speed_max: s.speed.iter().map(|(_, v)| *v).fold(0.0, f64::max),
        reactions: s.reactions.clone(),
    };
    (report, s)
}

fn tag_report(o: &ObstacleTag) -> TagReport {
    let via = Point3::from(o.via_point);
    TagReport {
        label: o.label.clone(),
        tag: match o.tag {
            ObstacleTag::TAG_CERTAIN => "certain",
            ObstacleTag::TAG_LIKELY => "likely",
            _ => "none",
        },
        side: (o.tag != ObstacleTag::TAG_NONE).then_some(if o.side == ObstacleTag::SIDE_VENTRAL {
            "ventral"
        } else {
            "anterior"
        }),
        position: p3(&Point3::from(o.obstacle_position)),
        via_point: via.coords.iter().all(|v| v.is_finite()).then(|| p3(&via)),
        predicted_clearance: o.clearance,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn segment(kind: &'static str, visual_target: &str, start_s: f64) -> SegmentReport {
        SegmentReport { index: 0, kind, visual_target: visual_target.into(), start_s, palm_goal: [0.0; 3] }
    }

    #[test]
    fn a_hold_is_the_glass_rising_with_the_lifted_palm_within_a_centimetre() {
        // measured in the random scenes with the obstacle: the palm 4.7 cm up, the glass 3.9 cm
        assert!(is_hold(0.039, 0.047, true, true));
        assert!(!is_hold(0.030, 0.047, true, true), "slipped 1.7 cm in the hand");
        assert!(!is_hold(0.02, 0.02, true, true), "the lift did not happen");
        assert!(!is_hold(0.045, 0.047, false, true), "tipped over");
        assert!(!is_hold(0.045, 0.047, true, false), "not held off the table");
    }

    #[test]
    fn the_gaze_exit_lead_runs_from_the_segment_switch_to_the_palm_closest_to_the_via_point() {
        let segments =
            [segment("via", "obstacle", 0.0), segment("grasp", "target", 1.0), segment("lift", "target", 3.0)];
        let via = Point3::new(-0.3, 0.1, 0.0);
        let goals = [(0.0, "via", Point3::new(-0.3, 0.2, 0.0)), (0.5, "via", via), (1.0, "grasp", Point3::origin())];
        // the palm closes in on the via point until 1.2 s, then turns away; at 3.5 s (after the
        // next segment) it passes nearer, which does not count
        let palm: Vec<(f64, Point3<f64>)> = (0..40)
            .map(|i| {
                let t = 0.1 * i as f64;
                let off = if t > 3.4 { 0.0 } else { (t - 1.2).abs() * 0.05 + 0.001 };
                (t, via + Vector3::new(off, 0.0, 0.0))
            })
            .collect();
        let lead = gaze_exit_lead(&segments, &palm, &goals, "obstacle").expect("a lead");
        assert!((lead - 0.2).abs() < 1e-9, "{lead}");
        assert_eq!(gaze_exit_lead(&segments, &palm, &goals, "vase"), None, "no via segment for it");
        assert_eq!(gaze_exit_lead(&segments[..1], &palm, &goals, "obstacle"), None, "never left");
    }

    fn truth_message(at_ms: u64, objects: &[(&str, f64)], grasped: bool, diverged: bool) -> BagMessage {
        use crate::msgs::geometry_msgs::{Point, Pose};
        let pose = |x: f64, z: f64| Pose { position: Point::new(x, 0.0, z), ..Default::default() };
        let g = SimGroundTruth {
            object_names: objects.iter().map(|(n, _)| n.to_string()).collect(),
            object_poses: objects.iter().map(|(_, z)| pose(-0.3, *z)).collect(),
            palm_pose: pose(-0.25, 0.0),
            target_grasped: grasped,
            target_upright: true,
            target_held: grasped,
            diverged,
            divergence: if diverged { "qacc NaN at step 812".into() } else { String::new() },
            ..Default::default()
        };
        BagMessage {
            topic: "/icub/sim/ground_truth".into(),
            ros_type: "cds_reach_msgs/msg/SimGroundTruth".into(),
            log_time_ns: at_ms * 1_000_000,
            data: crate::ros::raw::to_raw(&g).expect("cdr").0,
        }
    }

    #[test]
    fn a_later_ground_truth_with_fewer_objects_is_read_by_name_and_a_divergence_fails_the_run() {
        let both = [("target", 0.0), ("obstacle", 0.0)];
        let messages = [
            truth_message(0, &both, false, false),
            // the obstacle no longer carried, and the target listed alone: no index of the first
            truth_message(100, &[("target", 0.0)], true, false),
            truth_message(200, &[("target", 0.05)], true, false),
        ];
        let (report, _) = analyse(&messages);
        assert!((report.target_rise_m - 0.05).abs() < 1e-12, "{report:?}");
        assert!((report.min_palm_obstacle_m.expect("from the first") - 0.05).abs() < 1e-12);
        assert!(!report.sim_diverged);
        let mut diverged = messages.to_vec();
        diverged.push(truth_message(300, &[("target", 0.05)], true, true));
        let (report, _) = analyse(&diverged);
        assert!(report.sim_diverged && !report.success, "{report:?}");
        assert!(report.reason.contains("diverged at 0.30 s: qacc NaN at step 812"), "{}", report.reason);
    }
}
