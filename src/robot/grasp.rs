//! The iCub hand's grasp of an upright glass: where the palm goes beside it and how the
//! hand is turned, and the same grasp from another side.
//!
//! A grasp around an upright, round object is the same grasp from every side: turning it by
//! an azimuth φ about the vertical axis through the object's centre turns both the palm's
//! offset from the centre and the hand's orientation, `R_z(φ)`:
//!
//! ```text
//!   offset(φ) = R_z(φ) · offset(0),    hand(φ) = R_z(φ) · hand(0)
//! ```
//!
//! The arm does not reach every side equally (the right arm comes from the right and behind);
//! which side leaves the arm clear of the other objects is the planner's choice
//! (`plan::grasp_choice`).

use crate::types::HAND_DOF;
use nalgebra::{Point3, Quaternion, UnitQuaternion, Vector3};

/// Palm goal minus the target's volume centre for the hand the arm IK brings beside a
/// champagne glass (palm to −y, fingers to −x, thumb up): the palm beside the flute's lower
/// half, 4 cm from its axis and 3.5 cm behind it, where the starter grasp configuration
/// closes around it (the centre of the patch of places where the MuJoCo hand held the glass
/// through a lift; the wider wine-glass bowl does not fit this hand, and lower, round the
/// stem, the little finger drags on the table) [m].
pub const GRASP_OFFSET: [f64; 3] = [0.035, 0.040, -0.005];

/// The palm frame (root frame, `[w, x, y, z]`) in which the MuJoCo hand held the champagne
/// glass at [`GRASP_OFFSET`] (palm to −y, fingers forward and a little down, thumb up): the
/// posture the reach came to in `no_obstacle` when the grasp search was made.
pub const GRASP_HAND_ORIENTATION: [f64; 4] = [0.2088, -0.0609, 0.7089, -0.6709];

/// Open hand (every joint at its lower limit but the thumb opposed), rad, iCub hand order (`names::RIGHT_HAND`).
pub const HAND_OPEN: [f64; HAND_DOF] = [0.0, 0.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
/// Wrap grasp of a champagne glass's flute from the side, rad, iCub hand order (`names::RIGHT_HAND`): found in
/// MuJoCo by a random search over the closing hand and the glass's place beside the palm
/// (the arm in the posture the CDS brings it to), chosen as the configuration that held the
/// glass through the lift over the widest patch of places (22 of a 4 × 3 × 3 grid of palm
/// offsets 3–4.5 cm × 3.5–4.5 cm × 6–7.6 cm).
pub const HAND_GRASP: [f64; HAND_DOF] = [0.06, 0.89, 0.75, 0.19, 0.22, 0.79, 1.24, 1.04, 0.71];

/// A grasp of an upright object: the palm's goal relative to the object's volume centre and
/// the hand's orientation, both in the root frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grasp {
    pub offset: Vector3<f64>,
    pub hand: UnitQuaternion<f64>,
}

impl Default for Grasp {
    /// The champagne-glass grasp of [`GRASP_OFFSET`] and [`GRASP_HAND_ORIENTATION`].
    fn default() -> Self {
        Grasp { offset: Vector3::from(GRASP_OFFSET), hand: grasp_hand_orientation() }
    }
}

impl Grasp {
    /// The same grasp from a side turned by `azimuth` (rad, counter-clockwise seen from above:
    /// from +x, behind the object, toward +y, its right).
    pub fn turned(&self, azimuth: f64) -> Grasp {
        let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), azimuth);
        Grasp { offset: turn * self.offset, hand: turn * self.hand }
    }

    /// The palm goal for an object whose volume centre is at `centre`.
    pub fn palm_goal(&self, centre: &Point3<f64>) -> Point3<f64> {
        centre + self.offset
    }
}

/// Why four numbers are not a hand orientation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NotAQuaternion {
    #[error("{0} values, want a quaternion [w, x, y, z]")]
    Length(usize),
    #[error("{0:?}: want a finite, non-zero quaternion [w, x, y, z]")]
    Degenerate(Vec<f64>),
}

/// [`GRASP_HAND_ORIENTATION`] as the rotation the code works with.
pub fn grasp_hand_orientation() -> UnitQuaternion<f64> {
    let [w, x, y, z] = GRASP_HAND_ORIENTATION;
    UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z))
}

/// A quaternion given as `[w, x, y, z]` (a ROS parameter), normalised; zero, non-finite or
/// of another length is an error naming what is wrong.
pub fn unit_quaternion(wxyz: &[f64]) -> Result<UnitQuaternion<f64>, NotAQuaternion> {
    let &[w, x, y, z] = wxyz else {
        return Err(NotAQuaternion::Length(wxyz.len()));
    };
    let q = Quaternion::new(w, x, y, z);
    if !(q.coords.iter().all(|c| c.is_finite()) && q.norm() > 1e-6) {
        return Err(NotAQuaternion::Degenerate(wxyz.to_vec()));
    }
    Ok(UnitQuaternion::from_quaternion(q))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quaternions_are_checked_and_normalised() {
        let q = unit_quaternion(&[0.0, 0.0, 0.0, 2.0]).unwrap();
        assert!((q.quaternion().k - 1.0).abs() < 1e-12);
        assert!(unit_quaternion(&[0.0; 4]).unwrap_err().to_string().contains("non-zero"));
        assert!(unit_quaternion(&[f64::NAN, 0.0, 0.0, 1.0]).is_err());
        assert!(unit_quaternion(&[1.0, 0.0, 0.0]).unwrap_err().to_string().contains("3 values"));
    }

    #[test]
    fn a_turned_grasp_keeps_its_distance_and_height_and_turns_the_hand_alike() {
        let g = Grasp::default();
        let t = g.turned(-0.5);
        assert!((t.offset.norm() - g.offset.norm()).abs() < 1e-12 && (t.offset.z - g.offset.z).abs() < 1e-12);
        // the hand's pose relative to the offset is unchanged: the same grasp from another side
        let rel = |g: &Grasp| g.hand.inverse() * g.offset;
        assert!((rel(&t) - rel(&g)).norm() < 1e-12);
        assert!((t.hand.angle_to(&g.hand) - 0.5).abs() < 1e-9);
        assert_eq!(g.turned(0.0), g);
    }
}
