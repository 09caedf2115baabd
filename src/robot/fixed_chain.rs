//! A revolute chain with a compile-time number of joints, for the hot loops (IK): fixed-size
//! nalgebra types, no allocation. Same maths as [`Chain`] (see `fk.rs`, `jacobian.rs`).

use nalgebra::{Isometry3, Point3, SMatrix, SVector, Translation3, UnitQuaternion, Vector3};

use crate::robot::chain::{Chain, JointSource, Motion};
use crate::robot::error::KinError;

/// `N` revolute joints, no mimic joints.
#[derive(Debug, Clone)]
pub struct FixedChain<const N: usize> {
    pub names: [String; N],
    fixed_before: [Isometry3<f64>; N],
    axes: [Vector3<f64>; N],
    tip_offset: Isometry3<f64>,
    pub lower: SVector<f64, N>,
    pub upper: SVector<f64, N>,
}

impl<const N: usize> FixedChain<N> {
    /// Converts a dynamic chain; it must have exactly `N` revolute, non-mimic joints.
    pub fn from_chain(chain: &Chain) -> Result<Self, KinError> {
        if chain.joints.len() != N || chain.dof() != N {
            return Err(KinError::WrongLength {
                what: format!("moving joints of chain {} -> {} for a fixed-size chain", chain.base, chain.tip),
                expected: N,
                got: chain.joints.len(),
            });
        }
        let mut fixed_before = [Isometry3::identity(); N];
        let mut axes = [Vector3::zeros(); N];
        let mut lower = SVector::<f64, N>::zeros();
        let mut upper = SVector::<f64, N>::zeros();
        for (i, joint) in chain.joints.iter().enumerate() {
            if joint.motion != Motion::Rotation || joint.source != JointSource::Active(i) {
                return Err(KinError::UnknownJoint {
                    joint: joint.name.clone(),
                    known: "a fixed-size chain takes revolute, non-mimic joints only".to_string(),
                });
            }
            fixed_before[i] = joint.fixed_before;
            axes[i] = joint.axis.into_inner();
            lower[i] = chain.active[i].lower;
            upper[i] = chain.active[i].upper;
        }
        let names = std::array::from_fn(|i| chain.active[i].name.clone());
        Ok(Self { names, fixed_before, axes, tip_offset: chain.tip_offset, lower, upper })
    }

    /// Tip pose at `q`.
    #[inline]
    pub fn fk(&self, q: &SVector<f64, N>) -> Isometry3<f64> {
        let mut pose = Isometry3::identity();
        for i in 0..N {
            pose = pose * self.fixed_before[i] * Self::rotation(&self.axes[i], q[i]);
        }
        pose * self.tip_offset
    }

    #[inline]
    fn rotation(axis: &Vector3<f64>, angle: f64) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_scaled_axis(axis * angle))
    }

    /// Tip position and the 3 × N position Jacobian (`z_i × (p_e − p_i)`).
    #[inline]
    pub fn position_jacobian(&self, q: &SVector<f64, N>) -> (Point3<f64>, SMatrix<f64, 3, N>) {
        let (tip, jac) = self.jacobian(q);
        (Point3::from(tip.translation.vector), jac.fixed_rows::<3>(0).into_owned())
    }

    /// Tip pose and the 6 × N geometric Jacobian (linear rows first).
    #[inline]
    pub fn jacobian(&self, q: &SVector<f64, N>) -> (Isometry3<f64>, SMatrix<f64, 6, N>) {
        let mut origins = [Vector3::zeros(); N];
        let mut axes = [Vector3::zeros(); N];
        let mut pose = Isometry3::identity();
        for i in 0..N {
            pose = pose * self.fixed_before[i] * Self::rotation(&self.axes[i], q[i]);
            origins[i] = pose.translation.vector;
            axes[i] = pose.rotation * self.axes[i];
        }
        let tip = pose * self.tip_offset;
        let p_e = tip.translation.vector;
        let mut jac = SMatrix::<f64, 6, N>::zeros();
        for i in 0..N {
            let lin = axes[i].cross(&(p_e - origins[i]));
            jac.fixed_view_mut::<3, 1>(0, i).copy_from(&lin);
            jac.fixed_view_mut::<3, 1>(3, i).copy_from(&axes[i]);
        }
        (tip, jac)
    }

    /// Clamps `q` into the joint limits.
    #[inline]
    pub fn clamp(&self, q: &SVector<f64, N>) -> SVector<f64, N> {
        q.zip_zip_map(&self.lower, &self.upper, |v, lo, hi| v.clamp(lo, hi))
    }
}
