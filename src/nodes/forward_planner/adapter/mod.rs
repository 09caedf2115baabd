//! The planner's messages: object estimates in; `/planner/obstacles` and `/planner/segment`
//! out.

pub mod intake;
pub mod markers;

use nalgebra::{Point3, Vector3};

use super::core::{Plan, SeenObject, Segment, SegmentKind};
use crate::msgs::builtin_interfaces::Time;
use crate::msgs::cds_reach_msgs::{ObjectEstimate, ObjectEstimates, ObstacleTag, ObstacleTags, TaskSegment};
use crate::msgs::geometry_msgs::{Point, Quaternion};
use crate::msgs::std_msgs::Header;
use crate::plan::{CollisionKind, PassSide};
use crate::robot::names;
use crate::types::RetinalError;

/// The objects with a fresh position, as volume centres (vision's point lies
/// `silhouette_offset` above the centre); `size(label)` gives radius and height.
pub fn seen_objects(
    estimates: &ObjectEstimates,
    silhouette_offset: f64,
    mut size: impl FnMut(&str) -> [f64; 2],
) -> Vec<SeenObject> {
    estimates
        .objects
        .iter()
        .filter(|o| o.status == ObjectEstimate::STATUS_OK)
        .filter_map(|o| {
            let p = Point3::from(o.position);
            p.coords.iter().all(|v| v.is_finite()).then(|| {
                let [radius, height] = size(&o.label);
                SeenObject { label: o.label.clone(), centre: p - Vector3::z() * silhouette_offset, radius, height }
            })
        })
        .collect()
}

/// Vision's retinal error of `label` in the right camera.
pub fn retinal_error(estimates: &ObjectEstimates, label: &str) -> Option<RetinalError> {
    let o = estimates.objects.iter().find(|o| o.label == label && o.seen_right)?;
    let e = nalgebra::Vector2::new(o.retinal_error[0], o.retinal_error[1]);
    e.iter().all(|v| v.is_finite()).then(|| RetinalError::new(e))
}

fn header(stamp: Time) -> Header {
    Header::new(stamp, names::ROOT)
}

pub fn obstacles(plan: &Plan, stamp: Time) -> ObstacleTags {
    let obstacles = plan
        .tags
        .iter()
        .map(|t| ObstacleTag {
            header: header(stamp),
            label: t.label.clone(),
            tag: match t.kind {
                CollisionKind::None => ObstacleTag::TAG_NONE,
                CollisionKind::Certain => ObstacleTag::TAG_CERTAIN,
                CollisionKind::Likely => ObstacleTag::TAG_LIKELY,
            },
            side: match t.side {
                Some(PassSide::Ventral) => ObstacleTag::SIDE_VENTRAL,
                _ => ObstacleTag::SIDE_ANTERIOR,
            },
            obstacle_position: Point::from(t.position),
            via_point: t.via_point.map(Point::from).unwrap_or(Point::new(f64::NAN, f64::NAN, f64::NAN)),
            clearance: t.clearance,
        })
        .collect();
    ObstacleTags {
        header: header(stamp),
        obstacles,
        predicted_path: plan.predicted_path.iter().map(|p| Point::from(*p)).collect(),
    }
}

pub fn segment(s: &Segment, stamp: Time) -> TaskSegment {
    TaskSegment {
        header: header(stamp),
        index: s.index,
        kind: match s.kind {
            SegmentKind::Via => TaskSegment::KIND_VIA_POINT,
            SegmentKind::Approach => TaskSegment::KIND_APPROACH,
            SegmentKind::Grasp | SegmentKind::Lift => TaskSegment::KIND_TARGET,
            SegmentKind::Stop => TaskSegment::KIND_STOP,
        },
        visual_target_label: s.visual_target.clone(),
        visual_target: Point::from(s.visual_target_position),
        hand_goal: Point::from(s.palm_goal),
        hand_configuration: s.hand_configuration.to_vec(),
        final_segment: s.kind == SegmentKind::Lift,
        // all zeros: none given
        hand_orientation: s.hand_orientation.map_or(Quaternion { x: 0.0, y: 0.0, z: 0.0, w: 0.0 }, Quaternion::from),
        reason: s.reason.clone(),
    }
}
