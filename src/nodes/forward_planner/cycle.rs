//! What goes into the planner's core each cycle and what comes out of it.

use nalgebra::Point3;

use crate::plan::grasp_choice::GraspChoice;
use crate::plan::{CollisionKind, ObjectCylinder, PassSide, SeenObject, TaggingError};
use crate::types::{RetinalError, Segment};

/// The tag of one object (for `/planner/obstacles`).
#[derive(Debug, Clone, PartialEq)]
pub struct Tag {
    pub label: String,
    pub kind: CollisionKind,
    pub side: Option<PassSide>,
    pub position: Point3<f64>,
    pub via_point: Option<Point3<f64>>,
    pub clearance: f64,
    pub passed: bool,
}

/// One object a (re-)plan was made with, as the planner saw it (for `/planner/markers`).
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedObject {
    pub label: String,
    /// The grasp target (never tagged).
    pub target: bool,
    /// The cylinder the tagging checks: the object's grown by the margin (radius + m,
    /// height + 2m, same centre); the target's own cylinder, since it is not checked.
    pub cylinder: ObjectCylinder,
}

/// The planner's view after a (re-)plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    pub tags: Vec<Tag>,
    pub predicted_path: Vec<Point3<f64>>,
    pub grasp_pose: Point3<f64>,
    /// The side the target is grasped from, and how the arm fits it.
    pub grasp: GraspChoice,
    /// The objects of this plan (tracked estimates), in input order.
    pub objects: Vec<PlannedObject>,
}

/// What the planner needs each cycle.
#[derive(Debug, Clone, Default)]
pub struct PlannerInputs<'a> {
    /// The latest estimate of every seen object (unseen ones left out).
    pub objects: &'a [SeenObject],
    /// The measured palm position.
    pub palm: Option<Point3<f64>>,
    /// The gaze state ξe of the target, for the prediction (0 when unknown).
    pub eye: Option<RetinalError>,
    /// The hand has reached its goal configuration (hand DS at its attractor).
    pub hand_at_goal: bool,
}

/// What changed this cycle.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlannerOutputs {
    pub plan: Option<Plan>,
    pub segment: Option<Segment>,
}

/// Why there is no plan.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    #[error("the target `{0}` is not seen")]
    NoTarget(String),
    #[error("the target is out of reach by {distance:.3} m")]
    Unreachable { distance: f64 },
    #[error("tagging: {0}")]
    Tagging(#[from] TaggingError),
}
