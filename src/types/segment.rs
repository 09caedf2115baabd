//! The task segment: what the forward planner asks of the CDS nodes for one stretch of the
//! reach (seed 002 §3.3: a reach is a sequence of segments, one per via point, then the
//! target). One type from the planner's core to the DS cores; `/planner/segment` is its
//! message (the planner's and the DS nodes' adapters translate).

use nalgebra::{Point3, UnitQuaternion};

use super::HAND_DOF;

/// What a segment asks of the CDS nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SegmentKind {
    /// Pass an obstacle: gaze on it, palm to its via point, hand to the preshape.
    Via,
    /// After a via point, when the straight way on would cut back through the obstacle: gaze
    /// on the target, palm to the approach point in line with the grasp pose, hand open
    /// (`plan::via_points::approach_point`).
    Approach,
    /// Reach the target: gaze on it, palm to the grasp pose, hand to the grasp.
    Grasp,
    /// Hold: the palm lifts with the hand closed; the hand keeps the grasp whatever the
    /// arm→hand coupling asks.
    Lift,
    /// The reach is given up (the planner's give-up rule): the gaze holds, the arm stops, the
    /// hand keeps its posture, until a plan makes a segment of another kind.
    Stop,
}

/// The current visuomotor target and hand goal.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Counts every change of segment in this reach.
    pub index: u32,
    pub kind: SegmentKind,
    /// The label of the object the gaze fixates.
    pub visual_target: String,
    /// Where the planner has that object (root frame, m): vision's estimate, held where the
    /// hand hides it. Not finite when the planner gives none.
    pub visual_target_position: Point3<f64>,
    /// The palm's goal (root frame, m).
    pub palm_goal: Point3<f64>,
    /// The hand's goal, one angle per hand joint (rad).
    pub hand_configuration: [f64; HAND_DOF],
    /// The orientation the arm turns the hand toward (root frame); None: the arm keeps its own.
    pub hand_orientation: Option<UnitQuaternion<f64>>,
    /// Why the reach was given up ([`SegmentKind::Stop`]); empty otherwise.
    pub reason: String,
}

impl Segment {
    /// The visual target's position, if the segment gives a finite one.
    pub fn visual_target_point(&self) -> Option<Point3<f64>> {
        Some(self.visual_target_position).filter(|p| p.coords.iter().all(|v| v.is_finite()))
    }

    /// The planner's reason, if this segment stops the reach.
    pub fn stop_reason(&self) -> Option<&str> {
        (self.kind == SegmentKind::Stop).then_some(self.reason.as_str())
    }

    /// The lift after the grasp.
    pub fn is_lift(&self) -> bool {
        self.kind == SegmentKind::Lift
    }
}
