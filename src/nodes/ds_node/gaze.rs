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
use crate::robot::solve::gaze::{GazeKinematics, HeadJoints, HeadReading};
use crate::types::{PinholeCamera, RetinalError};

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
