//! `cds_reach_msgs`: the project's own types (`msgs/msg/*.msg`).

use serde::{Deserialize, Serialize};

use super::geometry_msgs::{Point, Quaternion};
use super::std_msgs::Header;

/// `cds_reach_msgs/msg/DsState`: one DS of the coupled model (seed 002, Algorithm 1).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct DsState {
    pub header: Header,
    pub ds_name: String,
    pub state: Vec<f64>,
    pub velocity: Vec<f64>,
    pub desired: Vec<f64>,
    pub attractor: Vec<f64>,
    pub phase: f64,
    pub attractor_reached: bool,
    pub segment_index: u32,
}

/// `cds_reach_msgs/msg/ObjectEstimate`: one object class seen by the stereo cameras.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ObjectEstimate {
    pub header: Header,
    pub label: String,
    pub status: u8,
    pub status_text: String,
    pub seen_left: bool,
    pub seen_right: bool,
    pub centroid_left: [f64; 2],
    pub centroid_right: [f64; 2],
    pub blob_area_left: f64,
    pub blob_area_right: f64,
    pub retinal_error: [f64; 2],
    pub position: Point,
    pub confidence: f64,
    pub fixated: bool,
}

impl ObjectEstimate {
    pub const STATUS_OK: u8 = 0;
    pub const STATUS_NOT_SEEN: u8 = 1;
    pub const STATUS_SEEN_ONE_CAMERA: u8 = 2;
    pub const STATUS_CAMERAS_DISAGREE: u8 = 3;
    pub const STATUS_NO_CAMERA_POSE: u8 = 4;
    pub const STATUS_CUE_DISAGREEMENT: u8 = 5;
    pub const STATUS_BAD_IMAGE: u8 = 6;
}

/// `cds_reach_msgs/msg/ObjectEstimates`: all classes of one stereo pair.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ObjectEstimates {
    pub header: Header,
    pub objects: Vec<ObjectEstimate>,
}

/// `cds_reach_msgs/msg/ObstacleTag`: an object on the predicted reach (seed 002 §3.3).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ObstacleTag {
    pub header: Header,
    pub label: String,
    pub tag: u8,
    pub side: u8,
    pub obstacle_position: Point,
    pub via_point: Point,
    pub clearance: f64,
}

impl ObstacleTag {
    pub const TAG_NONE: u8 = 0;
    pub const TAG_CERTAIN: u8 = 1;
    pub const TAG_LIKELY: u8 = 2;
    pub const SIDE_ANTERIOR: u8 = 0;
    pub const SIDE_VENTRAL: u8 = 1;
}

/// `cds_reach_msgs/msg/ObstacleTags`: all tags and the predicted palm path.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ObstacleTags {
    pub header: Header,
    pub obstacles: Vec<ObstacleTag>,
    pub predicted_path: Vec<Point>,
}

/// `cds_reach_msgs/msg/TaskSegment`: the current visuomotor target and hand goal.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TaskSegment {
    pub header: Header,
    pub index: u32,
    pub kind: u8,
    pub visual_target_label: String,
    pub visual_target: Point,
    pub hand_goal: Point,
    pub hand_configuration: Vec<f64>,
    pub final_segment: bool,
    pub hand_orientation: Quaternion,
    pub reason: String,
}

impl TaskSegment {
    pub const KIND_VIA_POINT: u8 = 0;
    pub const KIND_TARGET: u8 = 1;
    pub const KIND_APPROACH: u8 = 2;
    pub const KIND_STOP: u8 = 3;
}

super::ros_message!(DsState, "cds_reach_msgs", "DsState");
super::ros_message!(ObjectEstimate, "cds_reach_msgs", "ObjectEstimate");
super::ros_message!(ObjectEstimates, "cds_reach_msgs", "ObjectEstimates");
super::ros_message!(ObstacleTag, "cds_reach_msgs", "ObstacleTag");
super::ros_message!(ObstacleTags, "cds_reach_msgs", "ObstacleTags");
super::ros_message!(TaskSegment, "cds_reach_msgs", "TaskSegment");

/// `cds_reach_msgs/msg/SimGroundTruth`: the simulator's truth, for tests and reports only.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SimGroundTruth {
    pub header: Header,
    pub object_names: Vec<String>,
    pub object_poses: Vec<super::geometry_msgs::Pose>,
    pub palm_pose: super::geometry_msgs::Pose,
    pub contacts: Vec<String>,
    pub target_grasped: bool,
    pub target_upright: bool,
    pub target_held: bool,
    pub obstacle_touched: bool,
    pub obstacle_contact_steps: u32,
    pub arm_obstacle_distance: f64,
    pub perturbations: u32,
    pub diverged: bool,
    pub divergence: String,
}

/// `cds_reach_msgs/msg/Perturbation`: move a scene object at once.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Perturbation {
    pub header: Header,
    pub object: String,
    pub displacement: super::geometry_msgs::Vector3,
}

super::ros_message!(SimGroundTruth, "cds_reach_msgs", "SimGroundTruth");
super::ros_message!(Perturbation, "cds_reach_msgs", "Perturbation");
