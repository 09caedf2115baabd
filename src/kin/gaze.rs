//! Gaze kinematics of the iCub head: where the two cameras fixate, and which neck + eye
//! joints fixate a given 3-D point.
//!
//! Camera frames (`r_eye_camera`, `l_eye_camera`): origin at the eye's centre of rotation,
//! z = optical axis (out of the lens), x = image right, y = image down (iKin eye frames).
//!
//! Fixation point: the optical axes `o_r + s d_r` and `o_l + t d_l` rarely intersect
//! exactly; the fixation point is the midpoint of their closest points
//! (`s = (b e − d)/(1 − b²)`, `t = (e − b d)/(1 − b²)` with `b = d_r·d_l`,
//! `d = d_r·w`, `e = d_l·w`, `w = o_r − o_l`), defined when `s, t > 0`.
//!
//! Inverse: the retinal angles of the target in both cameras (4 equations) are driven to
//! zero over (neck pitch, roll, yaw, eyes tilt, version, vergence) by damped least squares,
//! with the head's rest posture (eyes centred, neck roll 0) in the null space — the
//! preference of the iCub gaze controller for pointing the head and centring the eyes
//! (Roncone, Pattacini, Metta, Natale, "A Cartesian 6-DoF gaze controller for humanoid
//! robots", RSS 2016).

use nalgebra::{Isometry3, Matrix4, Point3, SMatrix, SVector, Vector2, Vector3, Vector4};

use super::error::{ensure_finite, KinError};
use super::fixed_chain::FixedChain;
use super::icub::Icub;
use super::joint_names::{eye_pans, version_vergence};

/// Head joints as the iCub head port has them (radians).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct HeadJoints {
    pub neck_pitch: f64,
    pub neck_roll: f64,
    pub neck_yaw: f64,
    pub eyes_tilt: f64,
    pub eyes_version: f64,
    pub eyes_vergence: f64,
}

impl HeadJoints {
    fn to_vector(self) -> SVector<f64, 6> {
        SVector::<f64, 6>::from([
            self.neck_pitch,
            self.neck_roll,
            self.neck_yaw,
            self.eyes_tilt,
            self.eyes_version,
            self.eyes_vergence,
        ])
    }
    fn from_vector(v: &SVector<f64, 6>) -> Self {
        Self {
            neck_pitch: v[0],
            neck_roll: v[1],
            neck_yaw: v[2],
            eyes_tilt: v[3],
            eyes_version: v[4],
            eyes_vergence: v[5],
        }
    }
    /// Refuses NaN and infinities.
    pub fn check_finite(&self) -> Result<(), KinError> {
        for (name, v) in [
            ("neck_pitch", self.neck_pitch),
            ("neck_roll", self.neck_roll),
            ("neck_yaw", self.neck_yaw),
            ("eyes_tilt", self.eyes_tilt),
            ("eyes_version", self.eyes_version),
            ("eyes_vergence", self.eyes_vergence),
        ] {
            ensure_finite(name, v)?;
        }
        Ok(())
    }
}

/// Where the optical axes meet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fixation {
    /// Midpoint of the closest points of the two axes; `gap` = their distance (m).
    Point { point: Point3<f64>, gap: f64 },
    /// Parallel axes (zero vergence): fixation at infinity along `direction`.
    AtInfinity { direction: Vector3<f64> },
    /// The axes diverge: their closest points lie behind a camera.
    Diverging,
}

/// Result of [`GazeKinematics::fixate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GazeSolution {
    pub head: HeadJoints,
    /// Largest retinal angle of the target over both cameras (rad).
    pub retinal_error: f64,
    /// `retinal_error` below the requested tolerance.
    pub fixated: bool,
    pub iterations: usize,
}

/// Both eye chains (root → camera: torso 3, neck 3, tilt, pan).
#[derive(Debug, Clone)]
pub struct GazeKinematics {
    right: FixedChain<8>,
    left: FixedChain<8>,
    /// Neck and eye limits: (lower, upper) of neck pitch, roll, yaw, tilt; eye pan range.
    head_lower: SVector<f64, 4>,
    head_upper: SVector<f64, 4>,
    pan_range: (f64, f64),
    /// Largest vergence allowed (rad).
    pub max_vergence: f64,
}

impl GazeKinematics {
    pub fn new(icub: &Icub) -> Result<Self, KinError> {
        let right = FixedChain::<8>::from_chain(&icub.chain("right_eye")?)?;
        let left = FixedChain::<8>::from_chain(&icub.chain("left_eye")?)?;
        let head_lower = SVector::<f64, 4>::from([right.lower[3], right.lower[4], right.lower[5], right.lower[6]]);
        let head_upper = SVector::<f64, 4>::from([right.upper[3], right.upper[4], right.upper[5], right.upper[6]]);
        let pan_range = (right.lower[7].max(left.lower[7]), right.upper[7].min(left.upper[7]));
        Ok(Self { right, left, head_lower, head_upper, pan_range, max_vergence: 50f64.to_radians() })
    }

    fn chain_q(torso: &[f64; 3], head: &HeadJoints, pan: f64) -> SVector<f64, 8> {
        SVector::<f64, 8>::from([
            torso[0],
            torso[1],
            torso[2],
            head.neck_pitch,
            head.neck_roll,
            head.neck_yaw,
            head.eyes_tilt,
            pan,
        ])
    }

    /// Poses of the right and left camera frames in the root frame.
    pub fn cameras(&self, torso: &[f64; 3], head: &HeadJoints) -> (Isometry3<f64>, Isometry3<f64>) {
        let (r, l) = eye_pans(head.eyes_version, head.eyes_vergence);
        (self.right.fk(&Self::chain_q(torso, head, r)), self.left.fk(&Self::chain_q(torso, head, l)))
    }

    /// Fixation point of a head + eyes configuration (root frame).
    pub fn fixation(&self, torso: &[f64; 3], head: &HeadJoints) -> Fixation {
        let (cr, cl) = self.cameras(torso, head);
        closest_point_of_axes(&cr, &cl)
    }

    /// Neck + eye joints that fixate `target` (root frame), starting from `start`.
    /// Joint limits are respected; `fixated` says whether the retinal error is below
    /// `tolerance` (rad).
    pub fn fixate(&self, torso: &[f64; 3], target: &Point3<f64>, start: &HeadJoints, tolerance: f64) -> GazeSolution {
        // rest posture: eyes centred, neck roll 0; the neck pitch/yaw are nearly free
        let rest = SVector::<f64, 6>::zeros();
        let weights = SVector::<f64, 6>::from([0.05, 1.0, 0.05, 0.5, 0.5, 0.0]);
        let mut x = self.clamp(&start.to_vector());
        let mut iterations = 0;
        let mut err = self.retinal(torso, &x, target);
        let mut last_step = f64::INFINITY;
        while iterations < 200 {
            // fixated, and the rest posture has settled in the null space
            if err.amax() < tolerance * 0.1 && last_step < 1e-4 {
                break;
            }
            iterations += 1;
            let mut jac = SMatrix::<f64, 4, 6>::zeros();
            let h = 1e-6;
            for k in 0..6 {
                let mut xp = x;
                let mut xm = x;
                xp[k] += h;
                xm[k] -= h;
                let col = (self.retinal(torso, &xp, target) - self.retinal(torso, &xm, target)) / (2.0 * h);
                jac.set_column(k, &col);
            }
            let rest_step = -(x - rest).component_mul(&weights) * 0.2;
            // active set: a joint held by its limit leaves the problem (its column and its
            // rest term), so that the others compensate
            let mut free = SVector::<f64, 6>::repeat(1.0);
            let mut dx = SVector::<f64, 6>::zeros();
            for _pass in 0..3 {
                let mut js = jac;
                for k in 0..6 {
                    if free[k] == 0.0 {
                        js.column_mut(k).fill(0.0);
                    }
                }
                let a: Matrix4<f64> = js * js.transpose() + Matrix4::identity() * 1e-6;
                let Some(a_inv) = a.try_inverse() else { break };
                let pinv: SMatrix<f64, 6, 4> = js.transpose() * a_inv;
                let rs = rest_step.component_mul(&free);
                dx = pinv * (-err) + (rs - pinv * (js * rs));
                let largest = dx.amax();
                if largest > 0.3 {
                    dx *= 0.3 / largest;
                }
                let moved = self.clamp(&(x + dx));
                let mut changed = false;
                for k in 0..6 {
                    if free[k] != 0.0 && (moved[k] - (x[k] + dx[k])).abs() > 1e-12 {
                        free[k] = 0.0;
                        changed = true;
                    }
                }
                if !changed {
                    break;
                }
            }
            let next = self.clamp(&(x + dx));
            last_step = (next - x).amax();
            x = next;
            err = self.retinal(torso, &x, target);
        }
        let retinal_error = err.amax();
        GazeSolution {
            head: HeadJoints::from_vector(&x),
            retinal_error,
            fixated: retinal_error <= tolerance,
            iterations,
        }
    }

    /// Retinal angles (atan2 of image x and y over depth) of `target` in both cameras.
    fn retinal(&self, torso: &[f64; 3], x: &SVector<f64, 6>, target: &Point3<f64>) -> Vector4<f64> {
        let (cr, cl) = self.cameras(torso, &HeadJoints::from_vector(x));
        let r = retinal_angles(&cr, target);
        let l = retinal_angles(&cl, target);
        Vector4::new(r.x, r.y, l.x, l.y)
    }

    /// Clamps neck and tilt into their limits, vergence into [0, max], and both pans into
    /// the eye-pan range (moving version, then vergence).
    fn clamp(&self, x: &SVector<f64, 6>) -> SVector<f64, 6> {
        let mut y = *x;
        for k in 0..4 {
            y[k] = y[k].clamp(self.head_lower[k], self.head_upper[k]);
        }
        y[5] = y[5].clamp(0.0, self.max_vergence);
        let (lo, hi) = self.pan_range;
        let (r, l) = eye_pans(y[4], y[5]);
        let (version, vergence) = version_vergence(r.clamp(lo, hi), l.clamp(lo, hi));
        y[4] = version;
        y[5] = vergence;
        y
    }
}

/// Horizontal and vertical angle of `target` off the optical axis of `camera`.
#[inline]
pub fn retinal_angles(camera: &Isometry3<f64>, target: &Point3<f64>) -> Vector2<f64> {
    let p = camera.inverse_transform_point(target);
    Vector2::new(p.x.atan2(p.z), p.y.atan2(p.z))
}

/// Closest point of the optical axes (z axes) of two camera frames.
pub fn closest_point_of_axes(right: &Isometry3<f64>, left: &Isometry3<f64>) -> Fixation {
    let o_r = right.translation.vector;
    let o_l = left.translation.vector;
    let d_r = right.rotation * Vector3::z();
    let d_l = left.rotation * Vector3::z();
    let w = o_r - o_l;
    let b = d_r.dot(&d_l);
    let d = d_r.dot(&w);
    let e = d_l.dot(&w);
    let denom = 1.0 - b * b;
    if denom < 1e-12 {
        return Fixation::AtInfinity { direction: (d_r + d_l).normalize() };
    }
    let s = (b * e - d) / denom;
    let t = (e - b * d) / denom;
    if s <= 0.0 || t <= 0.0 {
        return Fixation::Diverging;
    }
    let p_r = o_r + d_r * s;
    let p_l = o_l + d_l * t;
    Fixation::Point { point: Point3::from((p_r + p_l) * 0.5), gap: (p_r - p_l).norm() }
}
