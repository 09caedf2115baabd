//! Messages in and out of the vision core: `sensor_msgs/Image`, `CameraInfo`, `JointState`
//! in; `cds_reach_msgs/ObjectEstimates` out. The only file of this node that knows `msgs`.

use super::core::{Frame, VisionReport};
use crate::msgs::builtin_interfaces::Time;
use crate::msgs::cds_reach_msgs::{ObjectEstimate, ObjectEstimates};
use crate::msgs::geometry_msgs::Point;
use crate::msgs::sensor_msgs::{CameraInfo, Image, JointState};
use crate::msgs::std_msgs::Header;
use crate::robot::names;
use crate::robot::solve::gaze::{HeadJoints, HeadReading};
use crate::types::PinholeCamera;
use crate::vision::pipeline::{ClassEstimate, PositionEstimate};

/// An image message as a frame (the pixel buffer moves, no copy).
pub fn frame(image: Image) -> Frame {
    Frame {
        stamp_ns: image.header.stamp.to_nanos(),
        encoding: image.encoding,
        width: image.width,
        height: image.height,
        step: image.step as usize,
        data: image.data,
    }
}

/// The camera of a `CameraInfo` (size and K).
pub fn camera(info: &CameraInfo) -> PinholeCamera {
    PinholeCamera::from_k(info.width, info.height, &info.k)
}

/// Why a joint state gives no head reading.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HeadReadingError {
    #[error("a joint state without `{0}`")]
    Missing(&'static str),
    #[error("a joint state with {names} names but {positions} positions (none for `{joint}`)")]
    NoPosition { joint: &'static str, names: usize, positions: usize },
    #[error("a joint state with `{joint}` = {value}")]
    NotFinite { joint: &'static str, value: f64 },
}

fn joint(js: &JointState, name: &'static str) -> Result<f64, HeadReadingError> {
    let i = js.name.iter().position(|n| n == name).ok_or(HeadReadingError::Missing(name))?;
    let q = js.position.get(i).copied().ok_or(HeadReadingError::NoPosition {
        joint: name,
        names: js.name.len(),
        positions: js.position.len(),
    })?;
    if q.is_finite() {
        Ok(q)
    } else {
        Err(HeadReadingError::NotFinite { joint: name, value: q })
    }
}

/// The torso and head joints of a joint state; the reason when it lacks any of them (a
/// missing name, a shorter position array, a value that is not finite).
pub fn head_reading(js: &JointState) -> Result<HeadReading, HeadReadingError> {
    let get = |n| joint(js, n);
    let torso = [get(names::TORSO[0])?, get(names::TORSO[1])?, get(names::TORSO[2])?];
    let head = HeadJoints {
        neck_pitch: get(names::NECK[0])?,
        neck_roll: get(names::NECK[1])?,
        neck_yaw: get(names::NECK[2])?,
        eyes_tilt: get(names::EYES_TILT)?,
        eyes_version: get(names::EYES_VERSION)?,
        eyes_vergence: get(names::EYES_VERGENCE)?,
    };
    Ok(HeadReading { stamp_ns: js.header.stamp.to_nanos(), torso, head })
}

fn header(stamp_ns: i64) -> Header {
    Header::new(Time::from_nanos(stamp_ns), names::ROOT)
}

/// The report as the message of `/vision/objects`. Positions are NaN unless fresh.
pub fn estimates<'a>(report: &VisionReport, labels: impl Iterator<Item = &'a str>) -> ObjectEstimates {
    match report {
        VisionReport::Estimates { stamp_ns, classes } => {
            let header = header(*stamp_ns);
            let objects = classes.iter().map(|c| object(c, &header)).collect();
            ObjectEstimates { header, objects }
        }
        VisionReport::NoCameraPose { stamp_ns } => all_with_status(
            labels,
            header(*stamp_ns),
            ObjectEstimate::STATUS_NO_CAMERA_POSE,
            "no joint state near the images' stamp",
        ),
        VisionReport::BadImage { stamp_ns, camera, error } => all_with_status(
            labels,
            header(*stamp_ns),
            ObjectEstimate::STATUS_BAD_IMAGE,
            &format!("bad {camera} image: {error}"),
        ),
    }
}

fn object(c: &ClassEstimate, header: &Header) -> ObjectEstimate {
    let position = match c.position {
        PositionEstimate::Fresh(p) => Point::new(p.x, p.y, p.z),
        // Never present a stale or unknown position as fresh: NaN with a status.
        _ => Point::new(f64::NAN, f64::NAN, f64::NAN),
    };
    let held = match c.position {
        PositionEstimate::Held { age_cycles, .. } => format!(" (last agreed position {age_cycles} cycles old)"),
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
        position,
        confidence: c.confidence,
        fixated: c.fixated,
    }
}

/// Every class with one status and no data (no images, no pose).
pub fn all_with_status<'a>(
    labels: impl Iterator<Item = &'a str>,
    header: Header,
    status: u8,
    text: &str,
) -> ObjectEstimates {
    let objects = labels
        .map(|label| ObjectEstimate {
            header: header.clone(),
            label: label.to_string(),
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
