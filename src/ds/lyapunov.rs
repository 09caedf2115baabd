//! A weighted quadratic Lyapunov function `V(ξ) = ξᵀPξ` for a SEDS model.
//!
//! SEDS as published (Khansari-Zadeh & Billard 2011, Thm. 1) proves stability with
//! `V = |ξ|²` (`Aᵏ + Aᵏᵀ ≺ 0`): along its roll-outs the Euclidean distance to the
//! attractor never grows, so a demonstration that moves away from the target for a while
//! cannot be followed (docs/seds_accuracy.md §1). With `P = LLᵀ ≻ 0` and `z = Lᵀξ`, the
//! same conditions on a model learned in z, `A_z + A_zᵀ ≺ 0`, carry over to ξ as
//! `A_ξ = L⁻ᵀ A_z Lᵀ` with
//!
//! `A_ξᵀP + PA_ξ = L (A_z + A_zᵀ) Lᵀ ≺ 0`,
//!
//! so `V = ξᵀPξ` decreases and only the P-distance to the attractor has to shrink. The
//! Gaussian mixture maps exactly: with `T = diag(L⁻ᵀ, L⁻ᵀ)`, the mixture over `[ξ; ξ̇]` has
//! means `Tμ` and covariances `TΣTᵀ`, and its regression is `ξ̇ = L⁻ᵀ f_z(Lᵀξ)`.
//! [`crate::ds::stability`] checks `AᵏᵀP + PAᵏ ≺ 0` on every loaded model.

use nalgebra::DMatrix;

use crate::ds::error::{CdsError, Result};
use crate::ds::gmm::Gmm;

/// `V(ξ) = ξᵀPξ`, `P = LLᵀ`, held as its factor L (lower triangular, positive diagonal).
#[derive(Debug, Clone, PartialEq)]
pub struct LyapunovMetric {
    factor: DMatrix<f64>,
}

impl LyapunovMetric {
    /// `V = |ξ|²`, SEDS's own.
    pub fn euclidean(d: usize) -> Self {
        Self { factor: DMatrix::identity(d, d) }
    }

    /// The metric of `P` (symmetric positive definite, d×d).
    pub fn from_matrix(p: &DMatrix<f64>, what: &str) -> Result<Self> {
        if !p.is_square() || p.nrows() == 0 {
            return Err(CdsError::Dimension {
                what: format!("{what}: rows of P"),
                expected: p.ncols(),
                got: p.nrows(),
            });
        }
        if p.iter().any(|v| !v.is_finite()) {
            return Err(CdsError::NonFinite { what: what.into(), location: "Lyapunov matrix P".into() });
        }
        if (p - p.transpose()).abs().max() > 1e-9 * p.abs().max().max(1.0) {
            return Err(CdsError::InvalidArgument { name: format!("{what}: P"), reason: "not symmetric".into() });
        }
        let chol = p.clone().cholesky().ok_or_else(|| CdsError::InvalidArgument {
            name: format!("{what}: P"),
            reason: "not positive definite".into(),
        })?;
        Ok(Self { factor: chol.l() })
    }

    /// The metric of the factor `l` (lower triangular, positive diagonal).
    pub(crate) fn from_factor(l: DMatrix<f64>) -> Self {
        Self { factor: l }
    }

    pub fn dim(&self) -> usize {
        self.factor.nrows()
    }

    /// P = LLᵀ.
    pub fn matrix(&self) -> DMatrix<f64> {
        &self.factor * self.factor.transpose()
    }

    /// Whether P is the identity (to within rounding).
    pub fn is_euclidean(&self) -> bool {
        (&self.factor - DMatrix::identity(self.dim(), self.dim())).abs().max() < 1e-12
    }

    /// `z = Lᵀξ` of each column.
    pub fn to_metric_coordinates(&self, x: &DMatrix<f64>) -> DMatrix<f64> {
        self.factor.transpose() * x
    }

    /// `L⁻ᵀ`, the map from the metric coordinates back to the state: `ξ = L⁻ᵀz`.
    pub fn from_metric_coordinates(&self) -> Result<DMatrix<f64>> {
        let d = self.dim();
        self.factor
            .transpose()
            .solve_upper_triangular(&DMatrix::identity(d, d))
            .ok_or_else(|| CdsError::InvalidArgument { name: "Lyapunov factor L".into(), reason: "singular".into() })
    }

    /// A mixture over `[z; ż]` expressed over `[ξ; ξ̇]` (`T = diag(L⁻ᵀ, L⁻ᵀ)`).
    pub fn mixture_from_metric_coordinates(&self, gmm: &Gmm) -> Result<Gmm> {
        let d = self.dim();
        if gmm.dim() != 2 * d {
            return Err(CdsError::Dimension { what: "mixture over [z; ż]".into(), expected: 2 * d, got: gmm.dim() });
        }
        let inv_t = self.from_metric_coordinates()?;
        let mut t = DMatrix::zeros(2 * d, 2 * d);
        t.view_mut((0, 0), (d, d)).copy_from(&inv_t);
        t.view_mut((d, d), (d, d)).copy_from(&inv_t);
        let means = gmm.means.iter().map(|m| &t * m).collect();
        let covariances = gmm
            .covariances
            .iter()
            .map(|s| {
                let c = &t * s * t.transpose();
                // exact symmetry for the Cholesky checks of the mixture
                (&c + c.transpose()) * 0.5
            })
            .collect();
        Gmm::new(gmm.priors.clone(), means, covariances, "SEDS mixture in the state's coordinates")
    }

    /// Share of the samples (ξᵢ, ξ̇ᵢ ≠ 0) whose velocity raises V: `ξᵢᵀPξ̇ᵢ > 0`.
    pub fn rising_share(&self, x: &DMatrix<f64>, v: &DMatrix<f64>) -> f64 {
        let p = self.matrix();
        let (mut rising, mut n) = (0usize, 0usize);
        for (xi, vi) in x.column_iter().zip(v.column_iter()) {
            if xi.norm() > 0.0 && vi.norm() > 0.0 {
                n += 1;
                rising += usize::from((xi.transpose() * &p * vi)[(0, 0)] > 0.0);
            }
        }
        rising as f64 / n.max(1) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ds::gmr::Gmr;
    use nalgebra::DVector;

    #[test]
    fn a_mixture_learned_in_metric_coordinates_regresses_the_same_field() {
        let p = DMatrix::from_row_slice(2, 2, &[2.0, 0.7, 0.7, 0.8]);
        let metric = LyapunovMetric::from_matrix(&p, "test").unwrap();
        let mean = DVector::from_vec(vec![0.3, -0.2, -0.5, 0.1]);
        let cov = DMatrix::from_row_slice(
            4,
            4,
            &[1.0, 0.2, -0.3, 0.1, 0.2, 0.5, 0.05, -0.2, -0.3, 0.05, 0.9, 0.1, 0.1, -0.2, 0.1, 0.7],
        );
        let in_z = Gmm::new(vec![1.0], vec![mean], vec![cov], "z").unwrap();
        let in_xi = metric.mixture_from_metric_coordinates(&in_z).unwrap();
        let (fz, fx) = (Gmr::new(&in_z, &[0, 1], &[2, 3]).unwrap(), Gmr::new(&in_xi, &[0, 1], &[2, 3]).unwrap());
        let xi = DMatrix::from_column_slice(2, 1, &[0.4, -0.9]);
        let z = metric.to_metric_coordinates(&xi);
        let mut vz = [0.0; 2];
        fz.predict_into(z.as_slice(), &mut vz);
        // ξ̇ = L⁻ᵀ ż  ⇔  Lᵀξ̇ = ż
        let mut vx = [0.0; 2];
        fx.predict_into(xi.as_slice(), &mut vx);
        let back = metric.to_metric_coordinates(&DMatrix::from_column_slice(2, 1, &vx));
        assert!((back[0] - vz[0]).abs() < 1e-12 && (back[1] - vz[1]).abs() < 1e-12, "{back} vs {vz:?}");
    }

    #[test]
    fn a_matrix_that_is_not_positive_definite_is_refused_by_name() {
        let p = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        let e = LyapunovMetric::from_matrix(&p, "arm.yaml").unwrap_err().to_string();
        assert!(e.contains("arm.yaml") && e.contains("positive definite"), "{e}");
    }
}
