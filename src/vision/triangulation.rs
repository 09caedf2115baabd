//! 3-D position of an object from its blob centroids in the two cameras (seed 002 §3.4:
//! "the position estimation of the objects in the workspace is done by triangulating the
//! centroids of the blobs for the left and right camera").
//!
//! # Rays
//! A pinhole camera with intrinsics `(f_x, f_y, c_x, c_y)` sees pixel `(u, v)` along the
//! camera-frame direction `d_c ∝ ((u − c_x)/f_x, (v − c_y)/f_y, 1)` (z = optical axis out
//! of the lens, x image right, y image down: the `r_eye_camera` / `l_eye_camera` frames of
//! `urdf/icub.urdf`). With the camera pose `T = (R, o)` in the root frame the ray is
//! `o + s R d_c`, `s > 0`.
//!
//! # Midpoint of closest approach
//! For the right ray `o_r + s d_r` and the left ray `o_l + t d_l` (unit directions),
//! `w = o_r − o_l`, `b = d_r·d_l`, `d = d_r·w`, `e = d_l·w`:
//!
//! ```text
//! s = (b e − d) / (1 − b²),   t = (e − b d) / (1 − b²)
//! p = o_r + s d_r,   q = o_l + t d_l,   X = (p + q)/2,   gap = ‖p − q‖
//! ```
//!
//! It fails when `1 − b² ≈ 0` (parallel rays), when `s ≤ 0` or `t ≤ 0` (the rays diverge,
//! their closest approach is behind a camera), without baseline, or on non-finite input.
//! `gap` is the quality measure: for a correct match it is the vertical-disparity residual,
//! a few mm at arm's length; for blobs of different objects it is large.

use nalgebra::{Isometry3, Point2, Point3};

use super::error::TriangulationError;
use crate::types::{PinholeCamera, Stereo};

/// Intrinsics of the two cameras.
pub type StereoIntrinsics = Stereo<PinholeCamera>;

/// A triangulated point and its quality.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StereoPoint {
    /// Midpoint of closest approach, root frame (m).
    pub position: Point3<f64>,
    /// Distance between the two rays at closest approach (m).
    pub ray_gap_m: f64,
    /// Depth of `position` along each camera's optical axis (camera-frame z, m).
    pub depth_left_m: f64,
    pub depth_right_m: f64,
}

/// Smallest accepted sine of the angle between the rays (about 0.2 mrad: an object at
/// ~300 m for the iCub's 68 mm baseline).
const MIN_SIN_ANGLE: f64 = 2e-4;
/// Smallest accepted baseline (m).
const MIN_BASELINE: f64 = 1e-4;

/// Triangulates the blob centroids `left_px`, `right_px` seen by cameras at `left_pose`,
/// `right_pose` (camera → root), module doc for the maths.
pub fn triangulate(
    left_pose: &Isometry3<f64>,
    left_px: &Point2<f64>,
    right_pose: &Isometry3<f64>,
    right_px: &Point2<f64>,
    intrinsics: &StereoIntrinsics,
) -> Result<StereoPoint, TriangulationError> {
    if !intrinsics.left.is_valid() || !intrinsics.right.is_valid() {
        return Err(TriangulationError::BadIntrinsics);
    }
    let finite_pose = |p: &Isometry3<f64>| {
        p.translation.vector.iter().all(|v| v.is_finite()) && p.rotation.coords.iter().all(|v| v.is_finite())
    };
    let finite_px = |p: &Point2<f64>| p.x.is_finite() && p.y.is_finite();
    if !(finite_pose(left_pose) && finite_pose(right_pose) && finite_px(left_px) && finite_px(right_px)) {
        return Err(TriangulationError::NonFinite);
    }
    let o_r = right_pose.translation.vector;
    let o_l = left_pose.translation.vector;
    let w = o_r - o_l;
    if w.norm() < MIN_BASELINE {
        return Err(TriangulationError::NoBaseline { baseline_m: w.norm() });
    }
    let d_r = right_pose.rotation * intrinsics.right.ray(right_px).into_inner();
    let d_l = left_pose.rotation * intrinsics.left.ray(left_px).into_inner();
    let b = d_r.dot(&d_l);
    let sin2 = 1.0 - b * b;
    if sin2 < MIN_SIN_ANGLE * MIN_SIN_ANGLE {
        return Err(TriangulationError::ParallelRays { sin_angle: sin2.max(0.0).sqrt() });
    }
    let (d, e) = (d_r.dot(&w), d_l.dot(&w));
    let s = (b * e - d) / sin2;
    let t = (e - b * d) / sin2;
    if s <= 0.0 {
        return Err(TriangulationError::BehindCamera { camera: "right", depth_m: s });
    }
    if t <= 0.0 {
        return Err(TriangulationError::BehindCamera { camera: "left", depth_m: t });
    }
    let p = o_r + s * d_r;
    let q = o_l + t * d_l;
    let position = Point3::from((p + q) * 0.5);
    let depth = |pose: &Isometry3<f64>| pose.inverse_transform_point(&position).z;
    Ok(StereoPoint {
        position,
        ray_gap_m: (p - q).norm(),
        depth_left_m: depth(left_pose),
        depth_right_m: depth(right_pose),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion, Vector3};

    fn intr() -> StereoIntrinsics {
        StereoIntrinsics::same(PinholeCamera::from_fovy(320, 240, 50f64.to_radians()))
    }

    /// Camera at `origin` looking at `target` (z toward it, y roughly down = −world z).
    fn look_at(origin: Point3<f64>, target: Point3<f64>) -> Isometry3<f64> {
        let z = (target - origin).normalize();
        let x = z.cross(&Vector3::new(0.0, 0.0, 1.0)).normalize(); // image right
        let y = z.cross(&x); // image down
        let m = nalgebra::Matrix3::from_columns(&[x, y, z]);
        let r = UnitQuaternion::from_matrix(&m);
        Isometry3::from_parts(Translation3::from(origin.coords), r)
    }

    fn pixel(pose: &Isometry3<f64>, p: &Point3<f64>) -> Point2<f64> {
        intr().left.project(&pose.inverse_transform_point(p)).expect("in front")
    }

    #[test]
    fn recovers_a_point_seen_by_both_cameras() {
        let l = look_at(Point3::new(-0.05, -0.034, 0.35), Point3::new(-0.35, 0.0, 0.05));
        let r = look_at(Point3::new(-0.05, 0.034, 0.35), Point3::new(-0.35, 0.0, 0.05));
        let x = Point3::new(-0.32, 0.05, 0.08);
        let sp = triangulate(&l, &pixel(&l, &x), &r, &pixel(&r, &x), &intr()).expect("point");
        assert!((sp.position - x).norm() < 1e-9 && sp.ray_gap_m < 1e-9);
        assert!(sp.depth_left_m > 0.2 && sp.depth_right_m > 0.2);
        // a vertical offset in one camera opens a gap
        let mut off = pixel(&r, &x);
        off.y += 10.0;
        let sp = triangulate(&l, &pixel(&l, &x), &r, &off, &intr()).expect("point");
        assert!(sp.ray_gap_m > 0.005, "{}", sp.ray_gap_m);
    }

    #[test]
    fn names_impossible_geometry() {
        let l = look_at(Point3::new(0.0, -0.034, 0.3), Point3::new(-1.0, -0.034, 0.3));
        let r = look_at(Point3::new(0.0, 0.034, 0.3), Point3::new(-1.0, 0.034, 0.3));
        let c = intr().left.principal_point();
        assert!(matches!(triangulate(&l, &c, &r, &c, &intr()), Err(TriangulationError::ParallelRays { .. })));
        // diverging: each camera sees the object on the outside
        let (lo, ro) = (Point2::new(c.x - 40.0, c.y), Point2::new(c.x + 40.0, c.y));
        assert!(matches!(triangulate(&l, &lo, &r, &ro, &intr()), Err(TriangulationError::BehindCamera { .. })));
        assert!(matches!(triangulate(&r, &c, &r, &c, &intr()), Err(TriangulationError::NoBaseline { .. })));
        let nan = Point2::new(f64::NAN, 0.0);
        assert_eq!(triangulate(&l, &nan, &r, &c, &intr()), Err(TriangulationError::NonFinite));
        let mut bad = intr();
        bad.right.fx = 0.0;
        assert_eq!(triangulate(&l, &c, &r, &c, &bad), Err(TriangulationError::BadIntrinsics));
        let mut nan_pose = r;
        nan_pose.translation.vector.x = f64::NAN;
        assert_eq!(triangulate(&l, &c, &nan_pose, &c, &intr()), Err(TriangulationError::NonFinite));
    }
}
