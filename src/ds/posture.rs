//! Rest-posture model of seed 002 §3.3: `q̃ = E[q | x]` from a GMM over `[x; q]`
//! (x ∈ R³ palm position, q ∈ R⁴ torso pitch/yaw and shoulder abduction/flexion),
//! handed to the IK solver as its secondary target.

use crate::ds::error::{CdsError, Result};
use crate::ds::gmm::Gmm;
use crate::ds::gmr::Gmr;

/// GMR `P(q | x)` for rest postures.
#[derive(Debug, Clone)]
pub struct PostureModel {
    gmr: Gmr,
}

impl PostureModel {
    /// `position_dim` leading coordinates of the GMM are x, the rest q.
    pub fn new(gmm: &Gmm, position_dim: usize) -> Result<Self> {
        if position_dim == 0 || position_dim >= gmm.dim() {
            return Err(CdsError::Dimension {
                what: "posture model position part".into(),
                expected: 3,
                got: position_dim,
            });
        }
        let gmr =
            Gmr::new(gmm, &(0..position_dim).collect::<Vec<_>>(), &(position_dim..gmm.dim()).collect::<Vec<_>>())?;
        Ok(Self { gmr })
    }

    /// `out ← E[q | x]`, no allocation; all NaN when `x` or `out` is not of the model's
    /// size (a model file of other dimensions than the caller's).
    #[inline]
    pub fn rest_posture_into(&self, x: &[f64], out: &mut [f64]) {
        if x.len() != self.gmr.n_in() || out.len() != self.gmr.n_out() {
            out.fill(f64::NAN);
            return;
        }
        self.gmr.predict_into(x, out);
    }

    /// The size of x (the palm position).
    pub fn position_dim(&self) -> usize {
        self.gmr.n_in()
    }

    pub fn n_joints(&self) -> usize {
        self.gmr.n_out()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::random_models::random_gmm;
    use nalgebra::DVector;

    #[test]
    fn single_component_posture_is_the_linear_gaussian_conditional() {
        let g = random_gmm(7, 1, 5).unwrap();
        let m = PostureModel::new(&g, 3).unwrap();
        assert_eq!(m.n_joints(), 4);
        let x = [0.3, -0.2, 1.1];
        let mut q = [0.0; 4];
        m.rest_posture_into(&x, &mut q);
        let s = &g.covariances[0];
        let s_xx = s.view((0, 0), (3, 3)).into_owned();
        let s_qx = s.view((3, 0), (4, 3)).into_owned();
        let mu = &g.means[0];
        let expected =
            mu.rows(3, 4) + s_qx * s_xx.try_inverse().unwrap() * (DVector::from_column_slice(&x) - mu.rows(0, 3));
        for j in 0..4 {
            assert!((q[j] - expected[j]).abs() < 1e-10, "joint {j}");
        }
        assert!(PostureModel::new(&g, 7).is_err());
    }
}
