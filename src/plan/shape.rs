//! The shapes the planner reasons with: each object an upright cylinder (axis along z) in the
//! root frame (m), grown by a margin where the tagging checks it (seed 002 line 383: the hand
//! a point, the objects grown instead).

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::shape::Cylinder;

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
