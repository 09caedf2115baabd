//! Gaussian mixture model over a joint space (eq. 2–4 of seed 002).

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::ds::error::{CdsError, Result};
use crate::ds::gaussian::PreparedGaussian;
use crate::ds::logsumexp::log_sum_exp;

/// Eq. 2 of seed 002: `P(x) = Σₖ πᵏ N(x; μᵏ, Σᵏ)` with means and covariances
/// partitioned as in eq. 4 when the GMM is used for regression.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Gmm {
    pub priors: Vec<f64>,
    pub means: Vec<DVector<f64>>,
    pub covariances: Vec<DMatrix<f64>>,
}

impl Gmm {
    /// Builds and validates a GMM (`what` names it in errors).
    pub fn new(priors: Vec<f64>, means: Vec<DVector<f64>>, covariances: Vec<DMatrix<f64>>, what: &str) -> Result<Self> {
        let g = Self { priors, means, covariances };
        g.validate(what)?;
        Ok(g)
    }

    pub fn n_components(&self) -> usize {
        self.priors.len()
    }

    pub fn dim(&self) -> usize {
        self.means.first().map_or(0, |m| m.len())
    }

    /// Checks shapes, finiteness, priors and positive definiteness.
    pub fn validate(&self, what: &str) -> Result<()> {
        let k = self.priors.len();
        if k == 0 {
            return Err(CdsError::InvalidPriors { what: what.into(), reason: "no components".into() });
        }
        if self.means.len() != k {
            return Err(CdsError::Dimension {
                what: format!("{what}: number of means"),
                expected: k,
                got: self.means.len(),
            });
        }
        if self.covariances.len() != k {
            return Err(CdsError::Dimension {
                what: format!("{what}: number of covariances"),
                expected: k,
                got: self.covariances.len(),
            });
        }
        if let Some(i) = self.priors.iter().position(|p| !p.is_finite() || *p < 0.0) {
            return Err(CdsError::InvalidPriors {
                what: what.into(),
                reason: format!("prior {i} = {} is negative or not finite", self.priors[i]),
            });
        }
        let sum: f64 = self.priors.iter().sum();
        if (sum - 1.0).abs() > 1e-6 {
            return Err(CdsError::InvalidPriors { what: what.into(), reason: format!("priors sum to {sum}, not 1") });
        }
        let d = self.dim();
        if d == 0 {
            return Err(CdsError::Dimension { what: format!("{what}: mean dimension"), expected: 1, got: 0 });
        }
        for (c, (m, s)) in self.means.iter().zip(&self.covariances).enumerate() {
            if m.len() != d {
                return Err(CdsError::Dimension {
                    what: format!("{what}: mean of component {c}"),
                    expected: d,
                    got: m.len(),
                });
            }
            if m.iter().any(|v| !v.is_finite()) {
                return Err(CdsError::NonFinite { what: what.into(), location: format!("mean of component {c}") });
            }
            if s.ncols() != d {
                return Err(CdsError::Dimension {
                    what: format!("{what}: covariance columns of component {c}"),
                    expected: d,
                    got: s.ncols(),
                });
            }
            let asym = (s - s.transpose()).amax();
            if asym > 1e-9 * s.amax().max(1e-300) {
                return Err(CdsError::SingularCovariance {
                    what: what.into(),
                    component: c,
                    reason: format!("not symmetric (max |Σ-Σᵀ| = {asym:e})"),
                });
            }
            PreparedGaussian::new(m, s, what, c)?;
        }
        Ok(())
    }

    /// Prepared (factorised) components, in order.
    pub fn prepared(&self, what: &str) -> Result<Vec<PreparedGaussian>> {
        self.means
            .iter()
            .zip(&self.covariances)
            .enumerate()
            .map(|(c, (m, s))| PreparedGaussian::new(m, s, what, c))
            .collect()
    }

    /// Total log-likelihood `Σₙ ln P(xₙ)` of the columns of `data` (D×N).
    pub fn log_likelihood(&self, data: &DMatrix<f64>) -> Result<f64> {
        check_data(data, self.dim(), "log-likelihood data")?;
        let comps = self.prepared("GMM")?;
        let log_priors: Vec<f64> = self.priors.iter().map(|p| p.ln()).collect();
        let mut buf = vec![0.0; comps.len()];
        let mut total = 0.0;
        for col in data.column_iter() {
            for (k, g) in comps.iter().enumerate() {
                buf[k] = log_priors[k] + g.log_pdf(col.as_slice());
            }
            total += log_sum_exp(&buf);
        }
        Ok(total)
    }

    /// Number of free parameters of a full-covariance GMM.
    pub fn n_free_parameters(&self) -> usize {
        let k = self.n_components();
        let d = self.dim();
        (k - 1) + k * d + k * d * (d + 1) / 2
    }

    /// Bayesian information criterion `-2 ln L + p ln N` (lower is better).
    pub fn bic(&self, data: &DMatrix<f64>) -> Result<f64> {
        let ll = self.log_likelihood(data)?;
        Ok(-2.0 * ll + self.n_free_parameters() as f64 * (data.ncols() as f64).ln())
    }
}

/// Rejects data of the wrong dimension or containing NaN/Inf.
pub fn check_data(data: &DMatrix<f64>, dim: usize, what: &str) -> Result<()> {
    if data.nrows() != dim {
        return Err(CdsError::Dimension { what: what.into(), expected: dim, got: data.nrows() });
    }
    if let Some(idx) = data.iter().position(|v| !v.is_finite()) {
        return Err(CdsError::NonFinite {
            what: what.into(),
            location: format!("point {}, coordinate {}", idx / dim.max(1), idx % dim.max(1)),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_component() -> Gmm {
        Gmm::new(
            vec![0.3, 0.7],
            vec![DVector::from_vec(vec![0.0, 0.0]), DVector::from_vec(vec![3.0, 1.0])],
            vec![DMatrix::identity(2, 2), DMatrix::from_row_slice(2, 2, &[2.0, 0.5, 0.5, 1.0])],
            "test",
        )
        .unwrap()
    }

    #[test]
    fn log_likelihood_is_log_of_weighted_density_sum() {
        let g = two_component();
        let x = DMatrix::from_column_slice(2, 1, &[1.0, 0.5]);
        let comps = g.prepared("t").unwrap();
        let p: f64 = (0..2).map(|k| g.priors[k] * comps[k].log_pdf(&[1.0, 0.5]).exp()).sum();
        assert!((g.log_likelihood(&x).unwrap() - p.ln()).abs() < 1e-12);
    }

    #[test]
    fn bic_penalises_parameters() {
        let g = two_component();
        let x = DMatrix::from_column_slice(2, 3, &[1.0, 0.5, 0.0, 0.0, 2.0, 1.0]);
        let bic = g.bic(&x).unwrap();
        let ll = g.log_likelihood(&x).unwrap();
        assert_eq!(g.n_free_parameters(), 1 + 4 + 6);
        assert!((bic - (-2.0 * ll + 11.0 * 3f64.ln())).abs() < 1e-9);
    }

    #[test]
    fn bad_priors_and_shapes_are_refused() {
        let g = two_component();
        let mut bad = g.clone();
        bad.priors = vec![0.5, 0.6];
        assert!(matches!(bad.validate("m"), Err(CdsError::InvalidPriors { .. })));
        let mut bad = g.clone();
        bad.means[1] = DVector::zeros(3);
        assert!(matches!(bad.validate("m"), Err(CdsError::Dimension { .. })));
        let mut bad = g;
        bad.covariances[0][(0, 1)] = 5.0;
        assert!(matches!(bad.validate("m"), Err(CdsError::SingularCovariance { component: 0, .. })));
    }

    #[test]
    fn nan_data_is_refused_with_location() {
        let x = DMatrix::from_column_slice(2, 2, &[1.0, 0.5, f64::NAN, 0.0]);
        let err = check_data(&x, 2, "demo").unwrap_err();
        assert!(err.to_string().contains("point 1"), "{err}");
    }
}
