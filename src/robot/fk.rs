//! Forward kinematics of a [`Chain`]: `T_base_tip(q) = Π_i (F_i · M_i(q_i)) · T_tip`, where
//! `F_i` is the fixed transform before joint i and `M_i` its rotation about (or translation
//! along) the joint axis.

use nalgebra::{Isometry3, Translation3, UnitQuaternion};

use crate::robot::chain::{Chain, ChainJoint, Motion};
use crate::robot::error::KinError;

/// The motion of one joint at value `value`.
#[inline]
pub fn joint_motion(joint: &ChainJoint, value: f64) -> Isometry3<f64> {
    match joint.motion {
        Motion::Rotation => {
            Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&joint.axis, value))
        }
        Motion::Translation => {
            Isometry3::from_parts(Translation3::from(joint.axis.into_inner() * value), UnitQuaternion::identity())
        }
    }
}

impl Chain {
    /// Pose of the tip link in the base link frame; refuses wrong lengths and NaN.
    pub fn fk(&self, q: &[f64]) -> Result<Isometry3<f64>, KinError> {
        self.check_configuration(q)?;
        Ok(self.fk_unchecked(q))
    }

    /// As [`Chain::fk`], for configurations already checked.
    pub fn fk_unchecked(&self, q: &[f64]) -> Isometry3<f64> {
        let mut pose = Isometry3::identity();
        for joint in &self.joints {
            pose = pose * joint.fixed_before * joint_motion(joint, Self::joint_value(joint, q));
        }
        pose * self.tip_offset
    }

    /// Pose (in the base frame) of each moving joint's frame after its motion, written into
    /// `frames` (resized to the number of moving joints); returns the tip pose.
    pub fn fk_frames(&self, q: &[f64], frames: &mut Vec<Isometry3<f64>>) -> Isometry3<f64> {
        frames.clear();
        let mut pose = Isometry3::identity();
        for joint in &self.joints {
            pose = pose * joint.fixed_before * joint_motion(joint, Self::joint_value(joint, q));
            frames.push(pose);
        }
        pose * self.tip_offset
    }
}
