//! Frames as types: a [`Pose<From, To>`] maps coordinates of frame `From` into frame `To`,
//! so that a camera→root pose cannot be used as root→camera by mistake.

use std::fmt;
use std::marker::PhantomData;

use nalgebra::{Isometry3, Point3, Vector3};

/// The iCub's root frame: origin at the waist, x backward, y to the right, z up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RootFrame;

/// An eye camera's optical frame: z out of the lens, x image right, y image down.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CameraFrame;

/// A rigid transform taking coordinates in frame `From` to frame `To`.
pub struct Pose<From, To> {
    isometry: Isometry3<f64>,
    frames: PhantomData<(From, To)>,
}

impl<From, To> Pose<From, To> {
    /// The pose whose isometry maps `From` coordinates into `To`.
    pub fn from_isometry(isometry: Isometry3<f64>) -> Self {
        Pose { isometry, frames: PhantomData }
    }

    /// The underlying isometry (`From` → `To`).
    pub fn isometry(&self) -> &Isometry3<f64> {
        &self.isometry
    }

    /// A point given in `From`, expressed in `To`.
    pub fn transform_point(&self, p: &Point3<f64>) -> Point3<f64> {
        self.isometry.transform_point(p)
    }

    /// A direction given in `From`, expressed in `To`.
    pub fn transform_vector(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.isometry.transform_vector(v)
    }

    /// The origin of `From`, in `To` coordinates.
    pub fn origin(&self) -> Point3<f64> {
        Point3::from(self.isometry.translation.vector)
    }

    /// The inverse pose, `To` → `From`.
    pub fn inverse(&self) -> Pose<To, From> {
        Pose::from_isometry(self.isometry.inverse())
    }

    /// True when every number is finite.
    pub fn is_finite(&self) -> bool {
        self.isometry.translation.vector.iter().all(|v| v.is_finite())
            && self.isometry.rotation.coords.iter().all(|v| v.is_finite())
    }
}

// Manual impls: derives would demand `From: Clone` etc. of the marker types.
impl<From, To> Clone for Pose<From, To> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<From, To> Copy for Pose<From, To> {}
impl<From, To> PartialEq for Pose<From, To> {
    fn eq(&self, other: &Self) -> bool {
        self.isometry == other.isometry
    }
}
impl<From, To> fmt::Debug for Pose<From, To> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Pose<{}, {}>({:?})", std::any::type_name::<From>(), std::any::type_name::<To>(), self.isometry)
    }
}

/// A camera's pose in the root frame: optical-frame coordinates → root coordinates.
pub type CameraToRoot = Pose<CameraFrame, RootFrame>;

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    #[test]
    fn inverse_maps_back() {
        let iso =
            Isometry3::from_parts(Translation3::new(0.1, -0.2, 0.3), UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3));
        let pose: CameraToRoot = Pose::from_isometry(iso);
        let p = Point3::new(0.01, 0.02, 0.5);
        let back = pose.inverse().transform_point(&pose.transform_point(&p));
        assert!((back - p).norm() < 1e-12);
        assert_eq!(pose.origin(), Point3::new(0.1, -0.2, 0.3));
    }
}
