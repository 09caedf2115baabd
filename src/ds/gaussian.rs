//! A multivariate Gaussian prepared for fast log-density evaluation.

use nalgebra::{DMatrix, DVector};

use crate::ds::error::{CdsError, Result};

/// ln(2π).
pub const LN_2PI: f64 = 1.837_877_066_409_345_5;

/// Eq. 3 of seed 002, in log form:
/// `ln N(x; μ, Σ) = -½ (d ln 2π + ln|Σ| + (x-μ)ᵀ Σ⁻¹ (x-μ))`,
/// evaluated as `-½ |L⁻¹(x-μ)|² + c` with `Σ = L Lᵀ` (Cholesky) and
/// `c = -½ d ln 2π - Σᵢ ln Lᵢᵢ`.
#[derive(Debug, Clone)]
pub struct PreparedGaussian {
    pub mean: DVector<f64>,
    /// Inverse of the lower Cholesky factor of Σ (lower triangular).
    pub chol_inv: DMatrix<f64>,
    /// Constant term `-½ d ln 2π - ½ ln|Σ|`.
    pub log_norm: f64,
}

impl PreparedGaussian {
    /// Factorises `cov`; fails with the component named if it is not positive definite.
    pub fn new(mean: &DVector<f64>, cov: &DMatrix<f64>, what: &str, component: usize) -> Result<Self> {
        let d = mean.len();
        if cov.nrows() != d || cov.ncols() != d {
            return Err(CdsError::Dimension {
                what: format!("{what}: covariance of component {component}"),
                expected: d,
                got: cov.nrows(),
            });
        }
        if cov.iter().any(|v| !v.is_finite()) {
            return Err(CdsError::NonFinite {
                what: what.to_string(),
                location: format!("covariance of component {component}"),
            });
        }
        let chol = cov.clone().cholesky().ok_or_else(|| CdsError::SingularCovariance {
            what: what.to_string(),
            component,
            reason: "Cholesky factorisation failed".into(),
        })?;
        let l = chol.l();
        let min_diag = l.diagonal().min();
        if !(min_diag > 1e-150) {
            return Err(CdsError::SingularCovariance {
                what: what.to_string(),
                component,
                reason: format!("smallest Cholesky pivot {min_diag:e}"),
            });
        }
        let chol_inv =
            l.solve_lower_triangular(&DMatrix::identity(d, d)).ok_or_else(|| CdsError::SingularCovariance {
                what: what.to_string(),
                component,
                reason: "triangular inverse failed".into(),
            })?;
        let log_det_half: f64 = l.diagonal().iter().map(|v| v.ln()).sum();
        Ok(Self { mean: mean.clone(), chol_inv, log_norm: -0.5 * d as f64 * LN_2PI - log_det_half })
    }

    /// Log density at `x` (slice of the same dimension). Allocation free.
    #[inline]
    pub fn log_pdf(&self, x: &[f64]) -> f64 {
        self.log_norm - 0.5 * self.mahalanobis_sq(x)
    }

    /// `(x-μ)ᵀ Σ⁻¹ (x-μ)` through the triangular inverse factor.
    #[inline]
    pub fn mahalanobis_sq(&self, x: &[f64]) -> f64 {
        let d = self.mean.len();
        let mut acc = 0.0;
        for i in 0..d {
            let mut z = 0.0;
            for j in 0..=i {
                z += self.chol_inv[(i, j)] * (x[j] - self.mean[j]);
            }
            acc += z * z;
        }
        acc
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_pdf_matches_closed_form_in_1d() {
        let g =
            PreparedGaussian::new(&DVector::from_vec(vec![1.0]), &DMatrix::from_vec(1, 1, vec![4.0]), "t", 0).unwrap();
        let x = 2.5_f64;
        let expected = -0.5 * LN_2PI - 0.5 * 4.0_f64.ln() - 0.5 * (x - 1.0).powi(2) / 4.0;
        assert!((g.log_pdf(&[x]) - expected).abs() < 1e-12);
    }

    #[test]
    fn log_pdf_matches_inverse_and_determinant_in_2d() {
        let cov = DMatrix::from_row_slice(2, 2, &[2.0, 0.6, 0.6, 1.0]);
        let mean = DVector::from_vec(vec![0.5, -1.0]);
        let g = PreparedGaussian::new(&mean, &cov, "t", 0).unwrap();
        let x = DVector::from_vec(vec![1.5, 0.25]);
        let d = &x - &mean;
        let inv = cov.clone().try_inverse().unwrap();
        let expected = -LN_2PI - 0.5 * cov.determinant().ln() - 0.5 * (d.transpose() * inv * &d)[(0, 0)];
        assert!((g.log_pdf(x.as_slice()) - expected).abs() < 1e-12);
    }

    #[test]
    fn singular_covariance_is_refused_with_component() {
        let cov = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0]);
        let err = PreparedGaussian::new(&DVector::zeros(2), &cov, "model", 3).unwrap_err();
        assert!(matches!(err, CdsError::SingularCovariance { component: 3, .. }), "{err}");
    }
}
