//! Joint and frame names of the iCub model (as in the official iCub URDF, `icub-models`),
//! and the couplings between the model's joints and the iCub's motor-level commands.

use crate::types::HAND_DOF;
use crate::types::{Side, Stereo};

/// Torso, in chain order from the waist (the iCub torso *port* lists them yaw, roll, pitch).
pub const TORSO: [&str; 3] = ["torso_pitch", "torso_roll", "torso_yaw"];
/// The right reach chain's joints, as the palm IK orders them: torso, then right arm.
pub fn right_reach() -> [&'static str; 10] {
    std::array::from_fn(|k| if k < TORSO.len() { TORSO[k] } else { RIGHT_ARM[k - TORSO.len()] })
}

/// Right arm, shoulder to wrist.
pub const RIGHT_ARM: [&str; 7] = [
    "r_shoulder_pitch",
    "r_shoulder_roll",
    "r_shoulder_yaw",
    "r_elbow",
    "r_wrist_prosup",
    "r_wrist_pitch",
    "r_wrist_yaw",
];
/// Left arm, shoulder to wrist.
pub const LEFT_ARM: [&str; 7] = [
    "l_shoulder_pitch",
    "l_shoulder_roll",
    "l_shoulder_yaw",
    "l_elbow",
    "l_wrist_prosup",
    "l_wrist_pitch",
    "l_wrist_yaw",
];
/// Neck, in chain order.
pub const NECK: [&str; 3] = ["neck_pitch", "neck_roll", "neck_yaw"];
/// The iCub head port's eye joints (the model has `eyes_tilt`, `r_eye_pan`, `l_eye_pan`).
pub const EYES: [&str; 3] = ["eyes_tilt", "eyes_version", "eyes_vergence"];
/// URDF joints of the eyes.
pub const EYES_TILT: &str = "eyes_tilt";
/// The head port's virtual joints: mean and difference of the eye pans.
pub const EYES_VERSION: &str = "eyes_version";
pub const EYES_VERGENCE: &str = "eyes_vergence";
pub const RIGHT_EYE_PAN: &str = "r_eye_pan";
pub const LEFT_EYE_PAN: &str = "l_eye_pan";

/// The nine actuated joints of the right hand (iCub order of arm joints 7–15). In the model
/// each is the *physical* angle of one finger joint; see [`hand_motor_from_joint`].
pub const RIGHT_HAND: [&str; 9] = [
    "r_hand_finger",
    "r_thumb_oppose",
    "r_thumb_proximal",
    "r_thumb_distal",
    "r_index_proximal",
    "r_index_distal",
    "r_middle_proximal",
    "r_middle_distal",
    "r_pinky",
];
/// Passive joints of the right hand, each `(joint, leader, multiplier)` as URDF `<mimic>`.
pub const RIGHT_HAND_MIMIC: [(&str, &str, f64); 10] = [
    ("r_thumb_distal_2", "r_thumb_distal", 1.0),
    ("r_index_distal_2", "r_index_distal", 1.0),
    ("r_middle_distal_2", "r_middle_distal", 1.0),
    ("r_ring_abduction", "r_hand_finger", 1.0),
    ("r_little_abduction", "r_hand_finger", 1.0),
    ("r_ring_distal", "r_pinky", 1.0),
    ("r_ring_distal_2", "r_pinky", 1.0),
    ("r_little_proximal", "r_pinky", 1.0),
    ("r_little_distal", "r_pinky", 1.0),
    ("r_little_distal_2", "r_pinky", 1.0),
];
/// iCub motor angle = factor × model joint angle, per [`RIGHT_HAND`] entry (iKin
/// `iCubFinger`: abduction is spread over three fingers, distal motors drive two phalanges,
/// the pinky motor drives six joints of ring and little).
pub const HAND_MOTOR_FACTOR: [f64; HAND_DOF] = [3.0, 1.0, 1.0, 2.0, 1.0, 2.0, 1.0, 2.0, 3.0];

/// iCub motor-level hand command from the model's nine joint angles.
pub fn hand_motor_from_joint(joint: &[f64; HAND_DOF]) -> [f64; HAND_DOF] {
    std::array::from_fn(|i| joint[i] * HAND_MOTOR_FACTOR[i])
}

/// The model's nine hand joint angles from an iCub motor-level command.
pub fn hand_joint_from_motor(motor: &[f64; HAND_DOF]) -> [f64; HAND_DOF] {
    std::array::from_fn(|i| motor[i] / HAND_MOTOR_FACTOR[i])
}

/// Frames.
pub const ROOT: &str = "root_link";
pub const RIGHT_PALM: &str = "r_hand";
pub const LEFT_PALM: &str = "l_hand";
pub const HEAD: &str = "head";
pub const RIGHT_CAMERA: &str = "r_eye_camera";
pub const LEFT_CAMERA: &str = "l_eye_camera";

/// Eye pans from the iCub's version and vergence (iKinGazeCtrl convention, radians):
/// `right pan = version − vergence/2`, `left pan = version + vergence/2`. Positive vergence
/// converges the optical axes.
#[inline]
pub fn eye_pans(version: f64, vergence: f64) -> Stereo<f64> {
    Stereo { left: version + 0.5 * vergence, right: version - 0.5 * vergence }
}

/// Inverse of [`eye_pans`]: `(version, vergence)` from the two pans.
#[inline]
pub fn version_vergence(pan: Stereo<f64>) -> (f64, f64) {
    (0.5 * (pan.right + pan.left), pan.left - pan.right)
}

/// The camera link of an eye.
pub fn camera_link(eye: Side) -> &'static str {
    match eye {
        Side::Left => LEFT_CAMERA,
        Side::Right => RIGHT_CAMERA,
    }
}
