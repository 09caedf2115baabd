//! The shapes the planner reasons with: each object an upright cylinder (axis along z) in the
//! root frame (m), grown by a margin where the tagging checks it (seed 002 line 383: the hand
//! a point, the objects grown instead).

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::query::{self, PointQuery};
use parry3d_f64::shape::{Cylinder, Segment, Shape, Triangle};

/// An upright cylinder (axis along z) enclosing one object, in the root frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectCylinder {
    /// Centre of the cylinder's volume (half-way up its axis).
    pub centre: Point3<f64>,
    /// Radius, > 0.
    pub radius: f64,
    /// Full height along z, > 0.
    pub height: f64,
}

impl ObjectCylinder {
    /// The cylinder grown by `margin` in every direction (radius + m, height + 2m, same centre):
    /// what the tagging checks, the hand being a point (seed 002 line 383).
    pub fn grown(&self, margin: f64) -> ObjectCylinder {
        ObjectCylinder { centre: self.centre, radius: self.radius + margin, height: self.height + 2.0 * margin }
    }
}

impl ObjectCylinder {
    /// The cylinder as a parry shape and its pose in the root frame (parry's cylinders run
    /// along their local y: a quarter turn about x takes it onto the root z axis).
    pub fn to_parry(&self) -> (Cylinder, Isometry3<f64>) {
        let rotation = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), FRAC_PI_2);
        let pose = Isometry3::from_parts(Translation3::from(self.centre.coords), rotation);
        (Cylinder::new(0.5 * self.height, self.radius), pose)
    }
}

/// One object as the planner sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct SeenObject {
    pub label: String,
    /// The volume centre of the object, root frame (m).
    pub centre: Point3<f64>,
    pub radius: f64,
    pub height: f64,
}

impl SeenObject {
    /// The cylinder enclosing the object.
    pub fn cylinder(&self) -> ObjectCylinder {
        ObjectCylinder { centre: self.centre, radius: self.radius, height: self.height }
    }
}

/// An object's cylinder grown by the margin, posed for parry (whose cylinders run along their local y).
pub(super) struct Grown {
    shape: Cylinder,
    pose: Isometry3<f64>,
    aabb: Aabb,
}

impl Grown {
    pub(super) fn new(object: &ObjectCylinder, margin: f64) -> Self {
        let object = object.grown(margin);
        let half = Vector3::new(object.radius, object.radius, 0.5 * object.height);
        let (shape, pose) = object.to_parry();
        Self { shape, pose, aabb: Aabb::new(object.centre - half, object.centre + half) }
    }

    /// Exact test, for a shape given in root coordinates. Segment and triangle against a cylinder are
    /// support-map pairs, which parry always supports, so `Err` cannot occur and reads as "no contact".
    fn meets(&self, shape: &dyn Shape) -> bool {
        matches!(query::intersection_test(&Isometry3::identity(), shape, &self.pose, &self.shape), Ok(true))
    }

    /// Certain collision: some path segment enters the grown cylinder.
    pub(super) fn meets_path(&self, path: &[Point3<f64>]) -> bool {
        path.windows(2).any(|pair| {
            let (a, b) = (pair[0], pair[1]);
            if !Aabb::new(a.inf(&b), a.sup(&b)).intersects(&self.aabb) {
                false
            } else if a == b {
                self.shape.contains_point(&self.pose, &a)
            } else {
                self.meets(&Segment::new(a, b))
            }
        })
    }

    /// Likely collision: the forearm sweep between the path and the coronal plane meets the grown cylinder.
    pub(super) fn meets_sweep(&self, path: &[Point3<f64>]) -> bool {
        let on_plane = |p: Point3<f64>| Point3::new(0.0, p.y, p.z);
        path.windows(2).any(|pair| {
            let (a, b) = (pair[0], pair[1]);
            let (a0, b0) = (on_plane(a), on_plane(b));
            let quad = Aabb::new(a.inf(&b).inf(&a0).inf(&b0), a.sup(&b).sup(&a0).sup(&b0));
            quad.intersects(&self.aabb)
                && (self.meets(&Triangle::new(a, b, b0)) || self.meets(&Triangle::new(a, b0, a0)))
        })
    }
}
