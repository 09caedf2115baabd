//! Messages in and out of the CDS nodes (DS nodes, coupling nodes, planner): joint states,
//! DS states, task segments, object estimates, joint commands. The only file of these nodes
//! that knows `msgs`.

use nalgebra::{Point3, SVector, UnitQuaternion};

use super::gaze::VisualTarget;
use super::level::DsLevel;
use crate::msgs::builtin_interfaces::Time;
use crate::msgs::cds_reach_msgs::{DsState, ObjectEstimate, ObjectEstimates, TaskSegment};
use crate::msgs::geometry_msgs::Point;
use crate::msgs::sensor_msgs::JointState;
use crate::msgs::std_msgs::Header;
use crate::robot::names;
use crate::robot::solve::gaze::HeadJoints;

/// The named joints' positions, in the order of `wanted`; None if one is missing or NaN.
pub fn joints<const N: usize>(js: &JointState, wanted: &[&str]) -> Option<SVector<f64, N>> {
    if wanted.len() != N {
        return None;
    }
    let mut q = SVector::<f64, N>::zeros();
    for (k, name) in wanted.iter().enumerate() {
        let i = js.name.iter().position(|n| n == name)?;
        q[k] = *js.position.get(i).filter(|v| v.is_finite())?;
    }
    Some(q)
}

/// A position command for the named joints.
pub fn joint_command(wanted: &[&str], q: &[f64], stamp: Time) -> JointState {
    JointState {
        header: Header::new(stamp, ""),
        name: wanted.iter().map(|n| n.to_string()).collect(),
        position: q.to_vec(),
        ..Default::default()
    }
}

/// The head port command: neck, then the eyes' tilt, version, vergence.
pub fn head_command(h: &HeadJoints, stamp: Time) -> JointState {
    let q = [h.neck_pitch, h.neck_roll, h.neck_yaw, h.eyes_tilt, h.eyes_version, h.eyes_vergence];
    let wanted = [names::NECK[0], names::NECK[1], names::NECK[2], names::EYES[0], names::EYES[1], names::EYES[2]];
    joint_command(&wanted, &q, stamp)
}

/// What a DS node publishes about its level.
pub struct DsStateView<'a> {
    pub name: &'a str,
    pub state: &'a [f64],
    pub velocity: &'a [f64],
    pub desired: &'a [f64],
    pub attractor: &'a [f64],
    pub phase: f64,
    pub reached: bool,
    pub segment_index: u32,
}

pub fn ds_state(v: &DsStateView<'_>, stamp: Time) -> DsState {
    DsState {
        header: Header::new(stamp, names::ROOT),
        ds_name: v.name.into(),
        state: v.state.to_vec(),
        velocity: v.velocity.to_vec(),
        desired: v.desired.to_vec(),
        attractor: v.attractor.to_vec(),
        phase: v.phase,
        attractor_reached: v.reached,
        segment_index: v.segment_index,
    }
}

/// The DS state message of a level, once its state is set. `with_desired`: false for the
/// master (the gaze), which has no coupling input. `reached`: the node's own word for being
/// at the attractor (the level's [`DsLevel::at_attractor`], for the hand also its fingers at rest).
pub fn level_state<const D: usize>(
    name: &str,
    level: &DsLevel<D>,
    with_desired: bool,
    attractor: &[f64],
    reached: bool,
    segment_index: u32,
    stamp: Time,
) -> Option<DsState> {
    let desired: &[f64] = if with_desired { level.desired().as_slice() } else { &[] };
    Some(ds_state(
        &DsStateView {
            name,
            state: level.state()?.as_slice(),
            velocity: level.velocity().as_slice(),
            desired,
            attractor,
            phase: level.phase(),
            reached,
            segment_index,
        },
        stamp,
    ))
}

/// A DS state's `state` as a fixed vector; None on a wrong length or NaN.
pub fn state_vector<const N: usize>(s: &DsState) -> Option<SVector<f64, N>> {
    (s.state.len() == N && s.state.iter().all(|v| v.is_finite())).then(|| SVector::from_column_slice(&s.state))
}

/// A DS state's `desired` as a fixed vector; None on a wrong length or NaN.
pub fn desired_vector<const N: usize>(s: &DsState) -> Option<SVector<f64, N>> {
    (s.desired.len() == N && s.desired.iter().all(|v| v.is_finite())).then(|| SVector::from_column_slice(&s.desired))
}

/// The goals of a task segment; None if malformed (NaN, wrong hand length).
pub struct SegmentGoals {
    pub index: u32,
    pub visual_target_label: String,
    /// Where the planner has the visual target (vision's estimate, held where the hand hides
    /// it), if the message gives a finite point.
    pub visual_target: Option<Point3<f64>>,
    pub palm_goal: Point3<f64>,
    pub hand_configuration: SVector<f64, 9>,
    /// The lift after the grasp.
    pub final_segment: bool,
    /// The hand orientation of the segment, if it gives one.
    pub hand_orientation: Option<UnitQuaternion<f64>>,
    /// The planner stopped the reach, for this reason (`KIND_STOP`): the node holds where it
    /// is and keeps its goals for when the reach goes on.
    pub stop: Option<String>,
}

/// Whether segment `s` stops the reach; if so and the node was not `stopped` already (the
/// planner sends its segment again while it stands), logs the planner's reason with what the
/// node does meanwhile (`holding`, e.g. "the arm stops").
pub fn stops(s: &SegmentGoals, holding: &str, stopped: bool) -> bool {
    if let Some(reason) = s.stop.as_ref().filter(|_| !stopped) {
        tracing::warn!("the planner stopped the reach ({reason}): {holding}");
    }
    s.stop.is_some()
}

pub fn segment_goals(s: &TaskSegment) -> Option<SegmentGoals> {
    let palm_goal = Point3::from(s.hand_goal);
    let finite = palm_goal.coords.iter().all(|v| v.is_finite());
    let hand = (s.hand_configuration.len() == 9 && s.hand_configuration.iter().all(|v| v.is_finite()))
        .then(|| SVector::from_column_slice(&s.hand_configuration))?;
    finite.then(|| SegmentGoals {
        index: s.index,
        visual_target_label: s.visual_target_label.clone(),
        visual_target: Some(Point3::from(s.visual_target)).filter(|p| p.coords.iter().all(|v| v.is_finite())),
        palm_goal,
        hand_configuration: hand,
        final_segment: s.final_segment,
        hand_orientation: s.hand_orientation.to_unit(),
        stop: (s.kind == TaskSegment::KIND_STOP).then(|| s.reason.clone()),
    })
}

/// The object `label` if vision has a fresh position of it.
pub fn visual_target(objects: &ObjectEstimates, label: &str) -> Option<VisualTarget> {
    let o = objects.objects.iter().find(|o| o.label == label && o.status == ObjectEstimate::STATUS_OK)?;
    let p = Point3::from(o.position);
    p.coords.iter().all(|v| v.is_finite()).then(|| VisualTarget { label: o.label.clone(), position: p })
}

/// The gaze's visual target `label`: vision's fresh position of it, else, while vision
/// cannot place it (hidden by the closing hand, the cameras seeing different parts of it),
/// the position it was `last` seen at, as the planner keeps it; only the planner declares a
/// target lost (its stop segment makes the gaze hold).
pub fn visual_target_or_last(
    objects: Option<&ObjectEstimates>,
    label: &str,
    last: Option<&VisualTarget>,
) -> Option<VisualTarget> {
    objects.and_then(|o| visual_target(o, label)).or_else(|| last.filter(|t| t.label == label).cloned())
}

/// A root-frame point message.
pub fn point(p: &Point3<f64>) -> Point {
    Point::from(*p)
}

#[cfg(test)]
mod visual_target_tests {
    use super::*;

    fn estimates(status: u8, x: f64) -> ObjectEstimates {
        let o = ObjectEstimate {
            label: "target".into(),
            status,
            position: Point { x, y: 0.0, z: 0.0 },
            ..Default::default()
        };
        ObjectEstimates { objects: vec![o], ..Default::default() }
    }

    #[test]
    fn a_target_vision_cannot_place_keeps_its_last_position_and_a_new_label_does_not() {
        let seen = visual_target_or_last(Some(&estimates(ObjectEstimate::STATUS_OK, 0.3)), "target", None);
        let seen = seen.expect("seen");
        assert_eq!(seen.position.x, 0.3);
        let hidden = estimates(ObjectEstimate::STATUS_CAMERAS_DISAGREE, f64::NAN);
        let kept = visual_target_or_last(Some(&hidden), "target", Some(&seen)).expect("kept");
        assert_eq!(kept.position.x, 0.3);
        assert_eq!(visual_target_or_last(None, "target", Some(&seen)).map(|t| t.position.x), Some(0.3));
        assert!(visual_target_or_last(Some(&hidden), "obstacle", Some(&seen)).is_none(), "another target");
        assert!(visual_target_or_last(Some(&hidden), "target", None).is_none(), "never seen");
        let moved = visual_target_or_last(Some(&estimates(ObjectEstimate::STATUS_OK, 0.5)), "target", Some(&seen));
        assert_eq!(moved.map(|t| t.position.x), Some(0.5), "a fresh position wins");
    }
}
