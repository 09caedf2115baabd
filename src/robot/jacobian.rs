//! Geometric Jacobian of a [`Chain`] in the base frame (Siciliano et al., Robotics, §3.1):
//! for a revolute joint with axis `z_i` through `p_i`, column `[z_i × (p_e − p_i); z_i]`;
//! for a prismatic one `[z_i; 0]`. Rows: linear velocity of the tip origin, then angular
//! velocity. Mimic joints add `multiplier ×` their column to the leader's column.

use nalgebra::{Isometry3, Matrix6xX, Vector3};

use crate::robot::chain::{Chain, JointSource, Motion};
use crate::robot::error::KinError;

impl Chain {
    /// Tip pose and the 6 × dof geometric Jacobian at `q`.
    pub fn jacobian(&self, q: &[f64]) -> Result<(Isometry3<f64>, Matrix6xX<f64>), KinError> {
        self.check_configuration(q)?;
        let mut frames = Vec::with_capacity(self.joints.len());
        let tip = self.fk_frames(q, &mut frames);
        let p_e = tip.translation.vector;
        let mut jac = Matrix6xX::zeros(self.dof());
        for (joint, frame) in self.joints.iter().zip(&frames) {
            let z: Vector3<f64> = frame.rotation * joint.axis.into_inner();
            let (lin, ang) = match joint.motion {
                Motion::Rotation => (z.cross(&(p_e - frame.translation.vector)), z),
                Motion::Translation => (z, Vector3::zeros()),
            };
            let (column, factor) = match joint.source {
                JointSource::Active(i) => (i, 1.0),
                JointSource::Mimic { leader, multiplier, .. } => (leader, multiplier),
            };
            for r in 0..3 {
                jac[(r, column)] += factor * lin[r];
                jac[(r + 3, column)] += factor * ang[r];
            }
        }
        Ok((tip, jac))
    }
}
