//! The `vision_segmentation` node's core, without ROS: stereo pairs matched by stamp,
//! camera poses from the head kinematics at the images' stamp, the stereo pipeline, and
//! its result as `cds_reach_msgs/ObjectEstimates`.

use std::collections::VecDeque;

use nalgebra::Isometry3;

use super::image_view::ImageView;
use super::pipeline::{PositionEstimate, StereoPipeline};
use super::triangulation::{PinholeIntrinsics, StereoIntrinsics};
use crate::kin::gaze::{GazeKinematics, HeadJoints};
use crate::msgs::cds_reach_msgs::{ObjectEstimate, ObjectEstimates};
use crate::msgs::geometry_msgs::Point;
use crate::msgs::sensor_msgs::{CameraInfo, Image, JointState};
use crate::msgs::std_msgs::Header;

/// Joint states older than this are dropped from the pose history [ns].
const HISTORY_NS: i64 = 2_000_000_000;

fn view(i: &Image) -> Result<ImageView<'_>, super::error::ImageError> {
    ImageView::rgb8(&i.encoding, i.width, i.height, i.step as usize, &i.data)
}

/// Which eye an image came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Left,
    Right,
}

struct HeadSample {
    stamp_ns: i64,
    torso: [f64; 3],
    head: HeadJoints,
}

/// The node's state between messages.
pub struct VisionNodeCore {
    pipeline: StereoPipeline,
    gaze: GazeKinematics,
    intrinsics: StereoIntrinsics,
    /// Largest stamp difference between an image and the joint state used for its pose [ns].
    pub pose_tolerance_ns: i64,
    history: VecDeque<HeadSample>,
    left: Option<Image>,
    right: Option<Image>,
    /// Images dropped because their partner never came.
    pub unmatched: u64,
}

fn joint(js: &JointState, name: &str) -> Option<f64> {
    js.name.iter().position(|n| n == name).and_then(|i| js.position.get(i).copied()).filter(|v| v.is_finite())
}

impl VisionNodeCore {
    pub fn new(pipeline: StereoPipeline, gaze: GazeKinematics, intrinsics: PinholeIntrinsics) -> Self {
        VisionNodeCore {
            pipeline,
            gaze,
            intrinsics: StereoIntrinsics::same(intrinsics),
            pose_tolerance_ns: 50_000_000,
            history: VecDeque::with_capacity(256),
            left: None,
            right: None,
            unmatched: 0,
        }
    }

    /// Keeps the head and torso joints for camera poses; a state without them is ignored.
    pub fn on_joint_state(&mut self, js: &JointState) {
        let get = |n| joint(js, n);
        let (Some(tp), Some(tr), Some(ty)) = (get("torso_pitch"), get("torso_roll"), get("torso_yaw")) else { return };
        let head = HeadJoints {
            neck_pitch: get("neck_pitch").unwrap_or(f64::NAN),
            neck_roll: get("neck_roll").unwrap_or(f64::NAN),
            neck_yaw: get("neck_yaw").unwrap_or(f64::NAN),
            eyes_tilt: get("eyes_tilt").unwrap_or(f64::NAN),
            eyes_version: get("eyes_version").unwrap_or(f64::NAN),
            eyes_vergence: get("eyes_vergence").unwrap_or(f64::NAN),
        };
        if head.check_finite().is_err() {
            return;
        }
        let stamp_ns = js.header.stamp.to_nanos();
        self.history.push_back(HeadSample { stamp_ns, torso: [tp, tr, ty], head });
        while self.history.front().is_some_and(|s| s.stamp_ns < stamp_ns - HISTORY_NS) {
            self.history.pop_front();
        }
    }

    /// Uses the calibration of a camera (both are alike on the simulated iCub).
    pub fn on_camera_info(&mut self, side: Side, info: &CameraInfo) {
        let k = PinholeIntrinsics { fx: info.k[0], fy: info.k[4], cx: info.k[2], cy: info.k[5] };
        if k.is_valid() {
            match side {
                Side::Left => self.intrinsics.left = k,
                Side::Right => self.intrinsics.right = k,
            }
        }
    }

    /// Camera poses (left, right) in the root frame at `stamp_ns`, from the joint state
    /// nearest in time; None if none is within the tolerance.
    pub fn camera_poses(&self, stamp_ns: i64) -> Option<(Isometry3<f64>, Isometry3<f64>)> {
        let s = self.history.iter().min_by_key(|s| (s.stamp_ns - stamp_ns).abs())?;
        if (s.stamp_ns - stamp_ns).abs() > self.pose_tolerance_ns {
            return None;
        }
        let (right, left) = self.gaze.cameras(&s.torso, &s.head);
        Some((left, right))
    }

    /// Takes one image; when it completes a pair with the same stamp, runs the pipeline
    /// and returns the estimates. An image whose partner has an older stamp replaces it.
    pub fn on_image(&mut self, side: Side, image: Image) -> Option<ObjectEstimates> {
        let slot = match side {
            Side::Left => &mut self.left,
            Side::Right => &mut self.right,
        };
        if slot.replace(image).is_some() {
            self.unmatched += 1;
        }
        let (l, r) = (self.left.as_ref()?, self.right.as_ref()?);
        let (ls, rs) = (l.header.stamp.to_nanos(), r.header.stamp.to_nanos());
        if ls != rs {
            // Keep the newer one waiting for its partner.
            if ls < rs {
                self.left = None;
            } else {
                self.right = None;
            }
            self.unmatched += 1;
            return None;
        }
        let (l, r) = (self.left.take()?, self.right.take()?);
        Some(self.process(&l, &r))
    }

    fn process(&mut self, left: &Image, right: &Image) -> ObjectEstimates {
        let stamp = left.header.stamp;
        let header = Header::new(stamp, "root_link");
        let Some((lp, rp)) = self.camera_poses(stamp.to_nanos()) else {
            return self.all_with_status(
                header,
                ObjectEstimate::STATUS_NO_CAMERA_POSE,
                "no joint state near the images' stamp",
            );
        };
        let result = self.pipeline.step_frames(view(left), view(right), &lp, &rp, &self.intrinsics);
        let objects = result
            .classes
            .iter()
            .map(|c| {
                let point = match c.position {
                    PositionEstimate::Fresh(p) => Point::new(p.x, p.y, p.z),
                    // Never present a stale or unknown position as fresh: NaN with a status.
                    _ => Point::new(f64::NAN, f64::NAN, f64::NAN),
                };
                let held = match c.position {
                    PositionEstimate::Held { age_cycles, .. } => {
                        format!(" (last agreed position {age_cycles} cycles old)")
                    }
                    _ => String::new(),
                };
                ObjectEstimate {
                    header: header.clone(),
                    label: c.label.clone(),
                    status: c.status.code(),
                    status_text: format!("{}{held}", c.status),
                    seen_left: c.left.is_some(),
                    seen_right: c.right.is_some(),
                    centroid_left: c.left.map(|b| [b.centroid.x, b.centroid.y]).unwrap_or([f64::NAN; 2]),
                    centroid_right: c.right.map(|b| [b.centroid.x, b.centroid.y]).unwrap_or([f64::NAN; 2]),
                    blob_area_left: c.left.map(|b| b.area_px2).unwrap_or(0.0),
                    blob_area_right: c.right.map(|b| b.area_px2).unwrap_or(0.0),
                    retinal_error: c.retinal_error_px.map(|e| [e.x, e.y]).unwrap_or([f64::NAN; 2]),
                    position: point,
                    confidence: c.confidence,
                    fixated: c.fixated,
                }
            })
            .collect();
        ObjectEstimates { header, objects }
    }

    /// Every class with one status (no images, no pose).
    pub fn all_with_status(&self, header: Header, status: u8, text: &str) -> ObjectEstimates {
        let objects = self
            .pipeline
            .config()
            .classes
            .iter()
            .map(|c| ObjectEstimate {
                header: header.clone(),
                label: c.label.clone(),
                status,
                status_text: text.to_string(),
                centroid_left: [f64::NAN; 2],
                centroid_right: [f64::NAN; 2],
                retinal_error: [f64::NAN; 2],
                position: Point::new(f64::NAN, f64::NAN, f64::NAN),
                ..Default::default()
            })
            .collect();
        ObjectEstimates { header, objects }
    }
}
