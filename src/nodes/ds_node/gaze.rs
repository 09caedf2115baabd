//! `gaze_ds`'s core: `ξe` = the right camera's retinal error of the visual target (px), the
//! gaze DS integrated as `ξe ← ξe + ξ̇e Δt`, and the result turned into neck + eye joints.
//!
//! From pixels to joints (seed 002 line 431): ξe is where the target should appear in the
//! right image after this step. With the right camera at its measured pose `(R, o)` and the
//! target seen at `m` px off the principal point `c` (the target's 3-D estimate projected
//! into the camera), the camera must turn so that the pixel `c + m − ξe` comes to the image
//! centre: the fixation point is on that pixel's ray at the target's distance,
//! `F = o + R · ray(c + m − ξe) · ‖target − o‖`. The gaze inverse kinematics then fixates
//! `F` with the neck and both eyes, the left eye verged to it. At ξe = 0, `F` is the target.
//!
//! ξe is measured when a new visual target comes (a new segment) or the target jumps, and
//! integrated otherwise.

use nalgebra::{Isometry3, Point2, Point3};

use super::level::DsLevel;
use super::node::Embodiment;
use crate::nodes::first_command::Need;
use crate::robot::solve::gaze::{GazeKinematics, HeadJoints, HeadReading};
use crate::types::{PinholeCamera, RetinalError, Segment};

/// A jump of the target larger than this re-measures ξe (m).
pub const JUMP_DISTANCE: f64 = 0.02;
/// Retinal tolerance of the gaze inverse (rad).
const FIXATION_TOLERANCE: f64 = 1e-3;

/// The visual target as vision sees it now.
#[derive(Debug, Clone, PartialEq)]
pub struct VisualTarget {
    pub label: String,
    /// Triangulated position (root frame, m).
    pub position: Point3<f64>,
}

/// What the gaze core takes each cycle.
#[derive(Debug, Clone, Default)]
pub struct GazeInputs {
    pub target: Option<VisualTarget>,
    pub head: Option<HeadReading>,
}

/// The neck + eyes command and where it fixates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GazeCommand {
    pub head: HeadJoints,
    pub fixation: Point3<f64>,
}

/// The gaze DS node between cycles.
pub struct GazeCore {
    pub level: DsLevel<2>,
    gaze: GazeKinematics,
    camera: PinholeCamera,
    target: Option<VisualTarget>,
    last_head: Option<HeadJoints>,
}

impl GazeCore {
    pub fn new(level: DsLevel<2>, gaze: GazeKinematics, right_camera: PinholeCamera) -> Self {
        GazeCore { level, gaze, camera: right_camera, target: None, last_head: None }
    }

    pub fn target(&self) -> Option<&VisualTarget> {
        self.target.as_ref()
    }

    /// The retinal error of `target` in the right camera at the head reading `head` (px).
    pub fn measured_error(&self, head: &HeadReading, target: &Point3<f64>) -> Option<RetinalError> {
        self.error_seen_from(&self.gaze.cameras(&head.torso, &head.head).right, target)
    }

    fn error_seen_from(&self, right_camera: &Isometry3<f64>, target: &Point3<f64>) -> Option<RetinalError> {
        let p = self.camera.project(&right_camera.inverse_transform_point(target))?;
        Some(RetinalError::new(p - self.camera.principal_point()))
    }

    /// One control cycle of `dt` seconds.
    pub fn step(&mut self, inputs: &GazeInputs, dt: f64) -> Option<GazeCommand> {
        let target = inputs.target.as_ref()?;
        let head = inputs.head.as_ref()?;
        let pose = self.gaze.cameras(&head.torso, &head.head).right;
        let measured = self.error_seen_from(&pose, &target.position)?;
        let new_target = self
            .target
            .as_ref()
            .is_none_or(|t| t.label != target.label || (t.position - target.position).norm() > JUMP_DISTANCE);
        if new_target || self.level.state().is_none() {
            self.level.reset(measured.px);
        }
        self.target = Some(target.clone());
        let xi = *self.level.step(dt)?;
        let pixel: Point2<f64> = self.camera.principal_point() + measured.px - xi;
        let distance = (target.position - Point3::from(pose.translation.vector)).norm();
        let fixation =
            Point3::from(pose.translation.vector) + pose.rotation * self.camera.ray(&pixel).into_inner() * distance;
        let start = self.last_head.unwrap_or(head.head);
        let solution = self.gaze.fixate(&head.torso, &fixation, &start, FIXATION_TOLERANCE);
        self.last_head = Some(solution.head);
        Some(GazeCommand { head: solution.head, fixation })
    }
}

/// The gaze DS node's own part ([`Embodiment`]): the visual target is where the planner's
/// segment has it (vision's estimate, held where the closing hand hides it: vision's
/// centroid then slides and jumps by centimetres, and every jump would re-measure ξe and,
/// through the eye→arm coupling, pull the arm off the glass it is closing on); before the
/// first segment, vision's estimate of `initial_target`, kept while vision cannot place it.
pub struct GazeEmbodiment {
    pub core: GazeCore,
    inputs: GazeInputs,
    /// The label of the visual target.
    label: String,
    /// The planner's visual target, if its segment gives one.
    planned: Option<VisualTarget>,
    /// Vision's last objects (those it placed).
    objects: Option<Vec<VisualTarget>>,
}

impl GazeEmbodiment {
    /// Fixates `initial_target` until the planner's first segment.
    pub fn new(core: GazeCore, initial_target: String) -> Self {
        GazeEmbodiment { core, inputs: GazeInputs::default(), label: initial_target, planned: None, objects: None }
    }
}

impl Embodiment for GazeEmbodiment {
    /// Vision's objects that it placed (status ok).
    type Master = Vec<VisualTarget>;
    type Reading = HeadReading;
    type Command = GazeCommand;
    const MASTER: &'static str = "vision/objects";
    const HOLDING: &'static str = "the gaze holds";

    fn take_segment(&mut self, s: &Segment) {
        self.planned =
            s.visual_target_point().map(|position| VisualTarget { label: s.visual_target.clone(), position });
        self.label = s.visual_target.clone();
    }

    fn take_master(&mut self, objects: Vec<VisualTarget>) {
        self.objects = Some(objects);
    }

    fn take_reading(&mut self, head: HeadReading) {
        self.inputs.head = Some(head);
    }

    fn needs(&self) -> Vec<Need> {
        vec![
            Need { what: "/vision/objects", has: self.objects.is_some() },
            Need { what: "/icub/joint_states (head)", has: self.inputs.head.is_some() },
        ]
    }

    fn step(&mut self, dt: f64, _: &mut Vec<String>) -> Option<GazeCommand> {
        self.inputs.target = self
            .planned
            .clone()
            .or_else(|| visual_target_or_last(self.objects.as_deref(), &self.label, self.core.target()));
        self.core.step(&self.inputs, dt)
    }
}

/// The gaze's visual target `label`: vision's fresh position of it (among `placed`, the
/// objects vision placed), else, while vision cannot place it (hidden by the closing hand,
/// the cameras seeing different parts of it), the position it was `last` seen at, as the
/// planner keeps it; only the planner declares a target lost (its stop segment makes the
/// gaze hold).
pub fn visual_target_or_last(
    placed: Option<&[VisualTarget]>,
    label: &str,
    last: Option<&VisualTarget>,
) -> Option<VisualTarget> {
    let seen = placed
        .and_then(|objects| objects.iter().find(|o| o.label == label))
        .filter(|o| o.position.coords.iter().all(|v| v.is_finite()));
    seen.cloned().or_else(|| last.filter(|t| t.label == label).cloned())
}

#[cfg(test)]
mod visual_target_tests {
    use super::*;

    fn placed(x: f64) -> Vec<VisualTarget> {
        vec![VisualTarget { label: "target".into(), position: Point3::new(x, 0.0, 0.0) }]
    }

    #[test]
    fn a_target_vision_cannot_place_keeps_its_last_position_and_a_new_label_does_not() {
        let seen = visual_target_or_last(Some(&placed(0.3)), "target", None).expect("seen");
        assert_eq!(seen.position.x, 0.3);
        let hidden: Vec<VisualTarget> = Vec::new();
        let kept = visual_target_or_last(Some(&hidden), "target", Some(&seen)).expect("kept");
        assert_eq!(kept.position.x, 0.3);
        assert_eq!(visual_target_or_last(None, "target", Some(&seen)).map(|t| t.position.x), Some(0.3));
        assert!(visual_target_or_last(Some(&hidden), "obstacle", Some(&seen)).is_none(), "another target");
        assert!(visual_target_or_last(Some(&hidden), "target", None).is_none(), "never seen");
        let nan = visual_target_or_last(Some(&placed(f64::NAN)), "target", Some(&seen));
        assert_eq!(nan.map(|t| t.position.x), Some(0.3), "a non-finite position is not a fresh one");
        let moved = visual_target_or_last(Some(&placed(0.5)), "target", Some(&seen));
        assert_eq!(moved.map(|t| t.position.x), Some(0.5), "a fresh position wins");
    }
}
