//! Messages in and out of the CDS nodes (DS nodes, coupling nodes, planner): joint states,
//! DS states, task segments, object estimates, joint commands; each DS node's messages
//! ([`DsMessages`]). With the shells, the only file of these nodes that knows `msgs`.

use nalgebra::{Point3, SVector, Vector3};

use super::arm::ArmEmbodiment;
use super::gaze::{GazeCommand, GazeEmbodiment, VisualTarget};
use super::hand::HandEmbodiment;
use super::level::DsLevel;
use super::node::Embodiment;
use crate::msgs::builtin_interfaces::Time;
use crate::msgs::cds_reach_msgs::{DsState, ObjectEstimate, ObjectEstimates, TaskSegment};
use crate::msgs::geometry_msgs::Point;
use crate::msgs::sensor_msgs::JointState;
use crate::msgs::std_msgs::Header;
use crate::msgs::RosMessage;
use crate::nodes::vision_segmentation::adapter::head_reading;
use crate::robot::icub::REACH_DOF;
use crate::robot::solve::gaze::{HeadJoints, HeadReading};
use crate::robot::{names, Part};
use crate::types::{Segment, SegmentKind, HAND_DOF};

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

/// The task segment of a message; None if malformed (a non-finite palm goal, a hand
/// configuration of another length or not finite, an unknown kind). A hand orientation of
/// zeros is none given; the visual target's point may be missing (not finite).
pub fn segment(s: &TaskSegment) -> Option<Segment> {
    let palm_goal = Point3::from(s.hand_goal);
    let hand_configuration: [f64; HAND_DOF] = s.hand_configuration.as_slice().try_into().ok()?;
    let finite = palm_goal.coords.iter().chain(hand_configuration.iter()).all(|v| v.is_finite());
    let kind = match s.kind {
        TaskSegment::KIND_STOP => SegmentKind::Stop,
        _ if s.final_segment => SegmentKind::Lift,
        TaskSegment::KIND_VIA_POINT => SegmentKind::Via,
        TaskSegment::KIND_APPROACH => SegmentKind::Approach,
        TaskSegment::KIND_TARGET => SegmentKind::Grasp,
        _ => return None,
    };
    finite.then(|| Segment {
        index: s.index,
        kind,
        visual_target: s.visual_target_label.clone(),
        visual_target_position: Point3::from(s.visual_target),
        palm_goal,
        hand_configuration,
        hand_orientation: s.hand_orientation.to_unit(),
        reason: s.reason.clone(),
    })
}

/// The objects vision placed (status ok), for the gaze.
pub fn placed_objects(objects: &ObjectEstimates) -> Vec<VisualTarget> {
    objects
        .objects
        .iter()
        .filter(|o| o.status == ObjectEstimate::STATUS_OK)
        .map(|o| VisualTarget { label: o.label.clone(), position: Point3::from(o.position) })
        .collect()
}

/// A DS node's messages: its master's, its joints', its commands' and its state's. The
/// shell ([`super::shell`]) moves them; the [`Embodiment`] never sees one.
pub trait DsMessages: Embodiment {
    /// The master's message type.
    type MasterMessage: RosMessage;
    /// The level's name in its `DsState` (`ds_name`).
    const LEVEL: &'static str;
    /// Where the node publishes its `DsState`.
    const STATE_TOPIC: &'static str;
    /// The parts it commands, in the order of [`DsMessages::commands`].
    const COMMANDS: &'static [Part];
    /// The master's message, if it is well formed.
    fn master(m: &Self::MasterMessage) -> Option<Self::Master>;
    /// The node's joints of a joint state, if it has them all (finite).
    fn reading(js: &JointState) -> Option<Self::Reading>;
    /// One command per part of [`DsMessages::COMMANDS`].
    fn commands(command: &Self::Command, stamp: Time) -> Vec<JointState>;
    /// The level's state message, once its state is set.
    fn state(&self, segment_index: u32, stamp: Time) -> Option<DsState>;
}

impl DsMessages for GazeEmbodiment {
    type MasterMessage = ObjectEstimates;
    const LEVEL: &'static str = "eye";
    const STATE_TOPIC: &'static str = "cds/eye_state";
    const COMMANDS: &'static [Part] = &[Part::Head];

    fn master(m: &ObjectEstimates) -> Option<Vec<VisualTarget>> {
        Some(placed_objects(m))
    }

    fn reading(js: &JointState) -> Option<HeadReading> {
        head_reading(js).ok()
    }

    fn commands(command: &GazeCommand, stamp: Time) -> Vec<JointState> {
        vec![head_command(&command.head, stamp)]
    }

    fn state(&self, segment_index: u32, stamp: Time) -> Option<DsState> {
        let level = &self.core.level;
        let attractor = self.core.target().map(|t| t.position.coords).unwrap_or_default();
        level_state(Self::LEVEL, level, false, attractor.as_slice(), level.at_attractor(), segment_index, stamp)
    }
}

impl DsMessages for ArmEmbodiment {
    type MasterMessage = DsState;
    const LEVEL: &'static str = "arm";
    const STATE_TOPIC: &'static str = "cds/arm_state";
    const COMMANDS: &'static [Part] = &[Part::Torso, Part::RightArm];

    fn master(m: &DsState) -> Option<Vector3<f64>> {
        desired_vector::<3>(m)
    }

    fn reading(js: &JointState) -> Option<SVector<f64, REACH_DOF>> {
        joints(js, &names::right_reach())
    }

    fn commands(q: &SVector<f64, REACH_DOF>, stamp: Time) -> Vec<JointState> {
        let (torso, arm) = q.as_slice().split_at(names::TORSO.len());
        vec![joint_command(&names::TORSO, torso, stamp), joint_command(&names::RIGHT_ARM, arm, stamp)]
    }

    fn state(&self, segment_index: u32, stamp: Time) -> Option<DsState> {
        let level = &self.core.level;
        let goal = self.core.goal().map(|g| g.coords).unwrap_or_default();
        level_state(Self::LEVEL, level, true, goal.as_slice(), level.at_attractor(), segment_index, stamp)
    }
}

impl DsMessages for HandEmbodiment {
    type MasterMessage = DsState;
    const LEVEL: &'static str = "hand";
    const STATE_TOPIC: &'static str = "cds/hand_state";
    const COMMANDS: &'static [Part] = &[Part::RightHand];

    fn master(m: &DsState) -> Option<SVector<f64, HAND_DOF>> {
        desired_vector::<HAND_DOF>(m)
    }

    fn reading(js: &JointState) -> Option<SVector<f64, HAND_DOF>> {
        joints(js, &names::RIGHT_HAND)
    }

    fn commands(q: &SVector<f64, HAND_DOF>, stamp: Time) -> Vec<JointState> {
        vec![joint_command(&names::RIGHT_HAND, q.as_slice(), stamp)]
    }

    /// Reached: closed, at the attractor with the measured fingers at rest.
    fn state(&self, segment_index: u32, stamp: Time) -> Option<DsState> {
        let goal = self.core.goal().copied().unwrap_or_default();
        level_state(Self::LEVEL, &self.core.level, true, goal.as_slice(), self.core.closed(), segment_index, stamp)
    }
}

/// A root-frame point message.
pub fn point(p: &Point3<f64>) -> Point {
    Point::from(*p)
}
