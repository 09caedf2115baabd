//! `geometry_msgs`: points, vectors, poses.

use serde::{Deserialize, Serialize};

use super::std_msgs::Header;

/// `geometry_msgs/msg/Point` [m].
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Point {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl Point {
    pub fn new(x: f64, y: f64, z: f64) -> Self {
        Point { x, y, z }
    }
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
}

impl From<nalgebra::Point3<f64>> for Point {
    fn from(p: nalgebra::Point3<f64>) -> Self {
        Point::new(p.x, p.y, p.z)
    }
}

impl From<Point> for nalgebra::Point3<f64> {
    fn from(p: Point) -> Self {
        nalgebra::Point3::new(p.x, p.y, p.z)
    }
}

/// `geometry_msgs/msg/Vector3`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Vector3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// `geometry_msgs/msg/Quaternion` (x, y, z, w).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub w: f64,
}

impl Default for Quaternion {
    fn default() -> Self {
        Quaternion { x: 0.0, y: 0.0, z: 0.0, w: 1.0 }
    }
}

impl From<nalgebra::UnitQuaternion<f64>> for Quaternion {
    fn from(q: nalgebra::UnitQuaternion<f64>) -> Self {
        let q = q.into_inner();
        Quaternion { x: q.i, y: q.j, z: q.k, w: q.w }
    }
}

impl Quaternion {
    /// The rotation, normalised; None for a zero or non-finite quaternion ("none given").
    pub fn to_unit(&self) -> Option<nalgebra::UnitQuaternion<f64>> {
        let q = nalgebra::Quaternion::new(self.w, self.x, self.y, self.z);
        (q.coords.iter().all(|c| c.is_finite()) && q.norm() > 1e-6)
            .then(|| nalgebra::UnitQuaternion::from_quaternion(q))
    }
}

/// `geometry_msgs/msg/Pose`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    pub position: Point,
    pub orientation: Quaternion,
}

impl From<nalgebra::Isometry3<f64>> for Pose {
    fn from(iso: nalgebra::Isometry3<f64>) -> Self {
        let t = iso.translation.vector;
        Pose { position: Point::new(t.x, t.y, t.z), orientation: Quaternion::from(iso.rotation) }
    }
}

/// `geometry_msgs/msg/PoseStamped`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PoseStamped {
    pub header: Header,
    pub pose: Pose,
}

/// `geometry_msgs/msg/PointStamped`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PointStamped {
    pub header: Header,
    pub point: Point,
}

/// `geometry_msgs/msg/Transform`: a child frame in its parent frame.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Transform {
    pub translation: Vector3,
    pub rotation: Quaternion,
}

impl From<nalgebra::Isometry3<f64>> for Transform {
    fn from(iso: nalgebra::Isometry3<f64>) -> Self {
        let t = iso.translation.vector;
        Transform { translation: Vector3 { x: t.x, y: t.y, z: t.z }, rotation: Quaternion::from(iso.rotation) }
    }
}

/// `geometry_msgs/msg/TransformStamped`: `child_frame_id`'s frame in `header.frame_id`'s.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TransformStamped {
    pub header: Header,
    pub child_frame_id: String,
    pub transform: Transform,
}

super::ros_message!(Point, "geometry_msgs", "Point");
super::ros_message!(Vector3, "geometry_msgs", "Vector3");
super::ros_message!(Quaternion, "geometry_msgs", "Quaternion");
super::ros_message!(Pose, "geometry_msgs", "Pose");
super::ros_message!(PoseStamped, "geometry_msgs", "PoseStamped");
super::ros_message!(PointStamped, "geometry_msgs", "PointStamped");
super::ros_message!(Transform, "geometry_msgs", "Transform");
super::ros_message!(TransformStamped, "geometry_msgs", "TransformStamped");
