//! The one camera model: an ideal pinhole, ROS `CameraInfo` / OpenCV convention.
//!
//! Pixel `(u, v)` centres at integer coordinates; in the optical frame (z out of the lens,
//! x image right, y image down) `u = f_x·x/z + c_x`, `v = f_y·y/z + c_y`. A MuJoCo camera of
//! `W × H` pixels and vertical field of view `fovy` has `f_x = f_y = (H/2) / tan(fovy/2)` and
//! `c = ((W − 1)/2, (H − 1)/2)`.

use nalgebra::{Point2, Point3, Unit, Vector3};
use serde::{Deserialize, Serialize};

/// An ideal pinhole camera: image size and intrinsics in pixels.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PinholeCamera {
    pub width: u32,
    pub height: u32,
    pub fx: f64,
    pub fy: f64,
    pub cx: f64,
    pub cy: f64,
}

impl PinholeCamera {
    /// A symmetric camera of `width × height` pixels and vertical field of view `fovy_rad`.
    pub fn from_fovy(width: u32, height: u32, fovy_rad: f64) -> Self {
        let f = 0.5 * height as f64 / (0.5 * fovy_rad).tan();
        Self { width, height, fx: f, fy: f, cx: (width as f64 - 1.0) / 2.0, cy: (height as f64 - 1.0) / 2.0 }
    }

    /// Valid when the focal lengths are positive and everything is finite.
    pub fn is_valid(&self) -> bool {
        [self.fx, self.fy, self.cx, self.cy].iter().all(|v| v.is_finite()) && self.fx > 0.0 && self.fy > 0.0
    }

    /// The principal point `(c_x, c_y)`.
    pub fn principal_point(&self) -> Point2<f64> {
        Point2::new(self.cx, self.cy)
    }

    /// Unit viewing direction of pixel `(u, v)` in the optical frame.
    #[inline]
    pub fn ray(&self, pixel: &Point2<f64>) -> Unit<Vector3<f64>> {
        Unit::new_normalize(Vector3::new((pixel.x - self.cx) / self.fx, (pixel.y - self.cy) / self.fy, 1.0))
    }

    /// Pixel of an optical-frame point in front of the camera (`z > 0`).
    #[inline]
    pub fn project(&self, p: &Point3<f64>) -> Option<Point2<f64>> {
        (p.z > 0.0).then(|| Point2::new(self.cx + self.fx * p.x / p.z, self.cy + self.fy * p.y / p.z))
    }

    /// The 3×3 camera matrix `K`, row major (as in `CameraInfo.k`).
    pub fn k(&self) -> [f64; 9] {
        [self.fx, 0.0, self.cx, 0.0, self.fy, self.cy, 0.0, 0.0, 1.0]
    }

    /// The camera of a size and a row-major `K` (as in `CameraInfo`).
    pub fn from_k(width: u32, height: u32, k: &[f64; 9]) -> Self {
        Self { width, height, fx: k[0], fy: k[4], cx: k[2], cy: k[5] }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn projection_inverts_the_ray() {
        let c = PinholeCamera::from_fovy(320, 240, 50f64.to_radians());
        let px = Point2::new(40.0, 200.0);
        let p = Point3::from(c.ray(&px).into_inner() * 0.7);
        let back = c.project(&p).expect("in front");
        assert!((back - px).norm() < 1e-9);
        assert_eq!(PinholeCamera::from_k(320, 240, &c.k()), c);
        assert!(c.project(&Point3::new(0.0, 0.0, -1.0)).is_none());
    }
}
