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

use nalgebra::{Isometry3, Point3, SMatrix, SVector, Vector2, Vector3, Vector4};

use crate::robot::error::{ensure_finite, KinError};
use crate::robot::fixed_chain::FixedChain;
use crate::robot::icub::{Icub, NamedChain};
use crate::robot::names::{eye_pans, version_vergence};
use crate::robot::solve::dls::{dls_step, DlsSettings};
use crate::types::Stereo;

/// Weights of the rest posture per head joint (neck pitch, roll, yaw, eyes tilt, version,
/// vergence): neck roll held hardest, eyes centred, neck pitch and yaw nearly free, vergence
/// free (it follows the distance).
const REST_WEIGHTS: SVector<f64, 6> = SVector::<f64, 6>::new(0.05, 1.0, 0.05, 0.5, 0.5, 0.0);
/// Share of the weighted rest offset taken per iteration.
const REST_GAIN: f64 = 0.2;
/// λ² and the joint-step cap (rad) of the gaze DLS step.
const STEP: DlsSettings = DlsSettings { damping_squared: 1e-6, max_joint_step: 0.3 };
/// Central-difference step of the retinal Jacobian (rad).
const FINITE_DIFFERENCE: f64 = 1e-6;
/// Iteration budget of [`GazeKinematics::fixate`].
const MAX_ITERATIONS: usize = 200;
/// Largest joint change (rad) at which the rest posture counts as settled.
const SETTLED_STEP: f64 = 1e-4;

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
    /// The head's rest posture: eyes centred, neck straight.
    pub const REST: HeadJoints = HeadJoints {
        neck_pitch: 0.0,
        neck_roll: 0.0,
        neck_yaw: 0.0,
        eyes_tilt: 0.0,
        eyes_version: 0.0,
        eyes_vergence: 0.0,
    };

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

/// Torso and head joints at one instant (what the cameras' poses depend on).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadReading {
    pub stamp_ns: i64,
    /// Torso pitch, roll, yaw (rad).
    pub torso: [f64; 3],
    pub head: HeadJoints,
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
        let right = FixedChain::<8>::from_chain(&icub.chain(NamedChain::RightEye)?)?;
        let left = FixedChain::<8>::from_chain(&icub.chain(NamedChain::LeftEye)?)?;
        let head_lower = SVector::<f64, 4>::from([right.lower[3], right.lower[4], right.lower[5], right.lower[6]]);
        let head_upper = SVector::<f64, 4>::from([right.upper[3], right.upper[4], right.upper[5], right.upper[6]]);
        let pan_range = (right.lower[7].max(left.lower[7]), right.upper[7].min(left.upper[7]));
        // clamping needs lower <= upper (f64::clamp panics otherwise)
        for k in 0..4 {
            if !(head_lower[k] <= head_upper[k]) {
                return Err(KinError::BadInput {
                    what: "gaze kinematics".into(),
                    message: format!("head joint {k} has limits [{}, {}]", head_lower[k], head_upper[k]),
                });
            }
        }
        if !(pan_range.0 <= pan_range.1) {
            return Err(KinError::BadInput {
                what: "gaze kinematics".into(),
                message: format!("the eyes' pan limits do not overlap ({:.3}..{:.3} rad)", pan_range.0, pan_range.1),
            });
        }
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

    /// Poses of the camera frames in the root frame (camera → root).
    pub fn cameras(&self, torso: &[f64; 3], head: &HeadJoints) -> Stereo<Isometry3<f64>> {
        let pan = eye_pans(head.eyes_version, head.eyes_vergence);
        Stereo {
            left: self.left.fk(&Self::chain_q(torso, head, pan.left)),
            right: self.right.fk(&Self::chain_q(torso, head, pan.right)),
        }
    }

    /// Fixation point of a head + eyes configuration (root frame).
    pub fn fixation(&self, torso: &[f64; 3], head: &HeadJoints) -> Fixation {
        let c = self.cameras(torso, head);
        closest_point_of_axes(&c.right, &c.left)
    }

    /// Neck + eye joints that fixate `target` (root frame), starting from `start`.
    /// Joint limits are respected; `fixated` says whether the retinal error is below
    /// `tolerance` (rad).
    pub fn fixate(&self, torso: &[f64; 3], target: &Point3<f64>, start: &HeadJoints, tolerance: f64) -> GazeSolution {
        let mut x = self.clamp(&start.to_vector());
        let mut iterations = 0;
        let mut err = self.retinal(torso, &x, target);
        let mut last_step = f64::INFINITY;
        while iterations < MAX_ITERATIONS {
            // fixated, and the rest posture has settled in the null space
            if err.amax() < tolerance * 0.1 && last_step < SETTLED_STEP {
                break;
            }
            iterations += 1;
            let jac = self.retinal_jacobian(torso, &x, target);
            let rest_step = -(x - HeadJoints::REST.to_vector()).component_mul(&REST_WEIGHTS) * REST_GAIN;
            // a joint that the step would clamp leaves the problem, so the others compensate
            let dx = dls_step(&jac, &(-err), &rest_step, STEP, |dx| {
                let moved = self.clamp(&(x + dx));
                std::array::from_fn(|k| (moved[k] - (x[k] + dx[k])).abs() > 1e-12)
            });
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

    /// `∂(retinal angles)/∂(head joints)` by central differences.
    fn retinal_jacobian(&self, torso: &[f64; 3], x: &SVector<f64, 6>, target: &Point3<f64>) -> SMatrix<f64, 4, 6> {
        let mut jac = SMatrix::<f64, 4, 6>::zeros();
        for k in 0..6 {
            let (mut xp, mut xm) = (*x, *x);
            xp[k] += FINITE_DIFFERENCE;
            xm[k] -= FINITE_DIFFERENCE;
            let col = (self.retinal(torso, &xp, target) - self.retinal(torso, &xm, target)) / (2.0 * FINITE_DIFFERENCE);
            jac.set_column(k, &col);
        }
        jac
    }

    /// Retinal angles (atan2 of image x and y over depth) of `target` in both cameras.
    fn retinal(&self, torso: &[f64; 3], x: &SVector<f64, 6>, target: &Point3<f64>) -> Vector4<f64> {
        let c = self.cameras(torso, &HeadJoints::from_vector(x));
        let r = retinal_angles(&c.right, target);
        let l = retinal_angles(&c.left, target);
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
        let pan = eye_pans(y[4], y[5]).map(|p| p.clamp(lo, hi));
        let (version, vergence) = version_vergence(pan);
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
