//! The `vision_segmentation` node's pure core: stereo pairs matched by stamp, camera poses
//! from the head kinematics at the images' stamp, and the stereo pipeline (seed 002 §3.4).
//! No ROS here: [`super::adapter`] turns messages into these inputs and the report into
//! `cds_reach_msgs/ObjectEstimates`.

use nalgebra::Isometry3;

use super::pairing::{Stamped, StereoPairing};
use super::pose_history::PoseHistory;
use crate::robot::solve::gaze::GazeKinematics;
use crate::robot::solve::gaze::HeadReading;
use crate::types::{PinholeCamera, Side, Stereo};
use crate::vision::image_view::ImageView;
use crate::vision::pipeline::{ClassEstimate, StereoPipeline};
use crate::vision::triangulation::StereoIntrinsics;
use crate::vision::{ColourClassConfig, ConfigError};

/// Head readings older than this (before the newest) are dropped [ns].
const HISTORY_NS: i64 = 2_000_000_000;
/// How long the gaze must have been still for a fixation (seed 002 §2.5: 80 ms).
const FIXATION_STEADY_NS: i64 = 80_000_000;
/// How far a torso or head joint may move during it (seed 002 §2.5: 1° of gaze).
const FIXATION_STEADY_RAD: f64 = std::f64::consts::PI / 180.0;

/// One camera image as it arrived (any encoding; the pipeline checks it).
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub stamp_ns: i64,
    pub encoding: String,
    pub width: u32,
    pub height: u32,
    /// Bytes per row.
    pub step: usize,
    pub data: Vec<u8>,
}

impl Stamped for Frame {
    fn stamp_ns(&self) -> i64 {
        self.stamp_ns
    }
}

impl Frame {
    fn view(&self) -> Result<ImageView<'_>, crate::vision::error::ImageError> {
        ImageView::rgb8(&self.encoding, self.width, self.height, self.step, &self.data)
    }
}

/// What one completed stereo pair gave.
#[derive(Debug, Clone, PartialEq)]
pub enum VisionReport {
    /// Every configured class, in order.
    Estimates { stamp_ns: i64, classes: Vec<ClassEstimate> },
    /// No head reading near the pair's stamp: no camera poses, nothing triangulated.
    NoCameraPose { stamp_ns: i64 },
    /// An image of the pair the pipeline cannot take (checked before the camera poses).
    BadImage { stamp_ns: i64, camera: Side, error: crate::vision::error::ImageError },
}

impl VisionReport {
    /// The fault of a pair whose images the pipeline refused (wrong encoding, size, step,
    /// truncated data), if it did: its kind (camera and error, for logging once) and text.
    pub fn image_fault(&self) -> Option<(String, String)> {
        let VisionReport::BadImage { camera, error, .. } = self else {
            return None;
        };
        Some((format!("image/{camera}/{:?}", std::mem::discriminant(error)), format!("bad {camera} image: {error}")))
    }
}

/// A `camera_info` that is no calibration (the one before is kept).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "{side} camera_info {}×{} with fx {}, fy {}, cx {}, cy {} is no calibration; the one before is kept",
    camera.width, camera.height, camera.fx, camera.fy, camera.cx, camera.cy
)]
pub struct NoCalibration {
    pub side: Side,
    pub camera: PinholeCamera,
}

/// The node's state between messages.
pub struct VisionCore {
    pipeline: StereoPipeline,
    gaze: GazeKinematics,
    intrinsics: StereoIntrinsics,
    /// Largest stamp difference between an image and the head reading used for its pose [ns].
    pub pose_tolerance_ns: i64,
    history: PoseHistory,
    pairing: StereoPairing<Frame>,
}

impl VisionCore {
    pub fn new(pipeline: StereoPipeline, gaze: GazeKinematics, camera: PinholeCamera) -> Self {
        VisionCore {
            pipeline,
            gaze,
            intrinsics: StereoIntrinsics::same(camera),
            pose_tolerance_ns: 50_000_000,
            history: PoseHistory::new(HISTORY_NS),
            pairing: StereoPairing::new(),
        }
    }

    /// Keeps the head and torso joints for camera poses; non-finite readings are ignored.
    pub fn on_head_reading(&mut self, reading: HeadReading) {
        if reading.head.check_finite().is_ok() && reading.torso.iter().all(|v| v.is_finite()) {
            self.history.push(reading);
        }
    }

    /// Uses the calibration of a camera when it is valid; otherwise keeps the one before
    /// and says why.
    pub fn on_camera(&mut self, side: Side, camera: PinholeCamera) -> Result<(), NoCalibration> {
        if !camera.is_valid() {
            return Err(NoCalibration { side, camera });
        }
        self.intrinsics[side] = camera;
        Ok(())
    }

    /// Camera poses (camera → root) at `stamp_ns`, from the head reading nearest in time;
    /// None if none is within the tolerance.
    pub fn camera_poses(&self, stamp_ns: i64) -> Option<Stereo<Isometry3<f64>>> {
        let s = self.history.nearest(stamp_ns, self.pose_tolerance_ns)?;
        Some(self.gaze.cameras(&s.torso, &s.head))
    }

    /// Takes one image; when it completes a pair, runs the pipeline on it.
    pub fn on_frame(&mut self, side: Side, frame: Frame) -> Option<VisionReport> {
        let pair = self.pairing.push(side, frame)?;
        let stamp_ns = pair.left.stamp_ns;
        for (camera, frame) in [(Side::Left, &pair.left), (Side::Right, &pair.right)] {
            if let Err(error) = self.pipeline.check_image(frame.view()) {
                return Some(VisionReport::BadImage { stamp_ns, camera, error });
            }
        }
        let Some(poses) = self.camera_poses(stamp_ns) else {
            return Some(VisionReport::NoCameraPose { stamp_ns });
        };
        let result =
            self.pipeline.step_frames(pair.left.view(), pair.right.view(), &poses.left, &poses.right, &self.intrinsics);
        // fixated: on the fovea with the gaze steady (seed 002 §2.5: ≥ 80 ms, < 1°); while
        // the head moves, an image and the joint reading paired with it are up to a frame
        // apart and the estimate is off by up to a centimetre (measured 9.4 mm)
        let steady = self.history.steady(stamp_ns, FIXATION_STEADY_NS, FIXATION_STEADY_RAD);
        let mut classes = result.classes.clone();
        for c in &mut classes {
            c.fixated &= steady;
        }
        Some(VisionReport::Estimates { stamp_ns, classes })
    }

    /// The classes' colours, thresholds and sizes.
    pub fn classes(&self) -> &[ColourClassConfig] {
        &self.pipeline.config().classes
    }

    /// New colours, thresholds and sizes for the same classes (see
    /// [`StereoPipeline::set_classes`]).
    pub fn set_classes(&mut self, classes: Vec<ColourClassConfig>) -> Result<(), ConfigError> {
        self.pipeline.set_classes(classes)
    }

    /// The configured class labels, in order.
    pub fn labels(&self) -> impl Iterator<Item = &str> {
        self.pipeline.config().classes.iter().map(|c| c.label.as_str())
    }

    /// Images dropped because their partner never came.
    pub fn unmatched(&self) -> u64 {
        self.pairing.unmatched
    }
}
