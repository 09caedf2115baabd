//! The iCub's rest posture for reaching: where the palm IK's null-space task pulls the
//! torso and arm when nothing else (a learned P(q | x), seed 002 §3.3) says otherwise.

use nalgebra::SVector;

use crate::robot::icub::REACH_DOF;

/// Reach-chain indices of the posture model's joints: torso pitch, torso yaw, shoulder
/// abduction (`r_shoulder_roll`), shoulder flexion (`r_shoulder_pitch`).
pub const POSTURE_JOINTS: [usize; 4] = [0, 2, 4, 3];

/// The iCub home posture of the right arm with an upright torso (radians), in reach-chain
/// order (torso pitch, roll, yaw, then the seven right-arm joints): a natural rest.
pub fn default_rest() -> SVector<f64, REACH_DOF> {
    let deg = std::f64::consts::PI / 180.0;
    SVector::<f64, REACH_DOF>::from([0.0, 0.0, 0.0, -30.0 * deg, 30.0 * deg, 0.0, 45.0 * deg, 0.0, 0.0, 0.0])
}
