//! Global asymptotic stability conditions of SEDS (Khansari-Zadeh & Billard 2011,
//! Thm. 1) checked on a dynamics GMM over `[ξ; ξ̇]` with attractor at ξ = 0, for the
//! Lyapunov function `V = ξᵀPξ` of the model ([`crate::ds::lyapunov`]; SEDS's own: P = I).

use nalgebra::DMatrix;

use crate::ds::error::{CdsError, Result};
use crate::ds::gmm::Gmm;
use crate::ds::gmr::Gmr;
use crate::ds::lyapunov::LyapunovMetric;

/// Stability margin of a dynamics model: `min over k of −λ_max(AᵏᵀP + PAᵏ)`
/// (P = I: `−λ_max(Aᵏ + Aᵏᵀ)`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StabilityMargin(pub f64);

/// SEDS conditions for every component k of a GMM over `[ξ; ξ̇]` (ξ ∈ R^d) under
/// `V = ξᵀPξ`: `(Aᵏ)ᵀP + PAᵏ ≺ 0` and `bᵏ = −Aᵏ ξ* = 0` (the attractor ξ* is the origin
/// of the state); together `V̇ = 2ξᵀPξ̇ < 0` away from the attractor. `what` names the model
/// (typically its file) in the error, which names the offending component.
pub fn check_dynamics_stability(gmm: &Gmm, metric: &LyapunovMetric, what: &str) -> Result<StabilityMargin> {
    let d = metric.dim();
    if gmm.dim() != 2 * d {
        return Err(CdsError::Dimension {
            what: format!("{what}: joint [ξ; ξ̇] dimension"),
            expected: 2 * d,
            got: gmm.dim(),
        });
    }
    let inputs: Vec<usize> = (0..d).collect();
    let outputs: Vec<usize> = (d..2 * d).collect();
    let gmr = Gmr::new(gmm, &inputs, &outputs)?;
    let p = metric.matrix();
    let mut margin = f64::INFINITY;
    for k in 0..gmr.n_components() {
        let a = gmr.a_matrix(k);
        let pa: DMatrix<f64> = &p * &a;
        let sym: DMatrix<f64> = &pa + pa.transpose();
        let max_eig = sym.symmetric_eigenvalues().max();
        if !(max_eig < 0.0) {
            return Err(CdsError::UnstableComponent { what: what.into(), component: k, max_eigenvalue: max_eig });
        }
        let b = gmr.b_vector(k);
        let scale = a.norm() * gmm.means[k].rows(0, d).norm() + gmm.means[k].rows(d, d).norm();
        let tolerance = 1e-6 * scale.max(1e-12);
        if b.norm() > tolerance {
            return Err(CdsError::AttractorOffset { what: what.into(), component: k, b_norm: b.norm(), tolerance });
        }
        margin = margin.min(-max_eig);
    }
    Ok(StabilityMargin(margin))
}

#[cfg(test)]
pub(crate) mod tests_support {
    use super::*;
    use nalgebra::DVector;

    /// One-component joint GMM with Σ_ξ̇ξ = A Σ_ξξ and μ_ξ̇ = A μ_ξ.
    pub(crate) fn linear_model(a: DMatrix<f64>) -> Gmm {
        let sxx = DMatrix::from_row_slice(2, 2, &[1.0, 0.2, 0.2, 0.5]);
        let mx = DVector::from_vec(vec![1.0, -2.0]);
        let mut cov = DMatrix::zeros(4, 4);
        cov.view_mut((0, 0), (2, 2)).copy_from(&sxx);
        let svx = &a * &sxx;
        cov.view_mut((2, 0), (2, 2)).copy_from(&svx);
        cov.view_mut((0, 2), (2, 2)).copy_from(&svx.transpose());
        cov.view_mut((2, 2), (2, 2)).copy_from(&(&a * &sxx * a.transpose() + DMatrix::identity(2, 2) * 0.1));
        let mv = &a * &mx;
        let mean = DVector::from_iterator(4, mx.iter().chain(mv.iter()).copied());
        Gmm::new(vec![1.0], vec![mean], vec![cov], "lin").unwrap()
    }

    /// A stable one-component example (A = [[-1, 0.5], [-0.5, -2]]).
    pub(crate) fn stable_linear_gmm() -> Gmm {
        linear_model(DMatrix::from_row_slice(2, 2, &[-1.0, 0.5, -0.5, -2.0]))
    }
}

#[cfg(test)]
mod tests {
    use super::tests_support::linear_model;
    use super::*;

    #[test]
    fn stable_component_passes_with_its_margin() {
        let a = DMatrix::from_row_slice(2, 2, &[-1.0, 0.5, -0.5, -2.0]);
        let m = check_dynamics_stability(&linear_model(a), &LyapunovMetric::euclidean(2), "m").unwrap();
        assert!((m.0 - 2.0).abs() < 1e-9, "{m:?}");
    }

    #[test]
    fn unstable_component_is_named() {
        // Eigenvalues of A are negative but A + Aᵀ is indefinite.
        let a = DMatrix::from_row_slice(2, 2, &[-1.0, 5.0, 0.0, -1.0]);
        let err = check_dynamics_stability(&linear_model(a), &LyapunovMetric::euclidean(2), "arm.yaml").unwrap_err();
        assert!(matches!(err, CdsError::UnstableComponent { component: 0, .. }), "{err}");
        assert!(err.to_string().contains("arm.yaml"));
    }

    #[test]
    fn a_component_stable_only_under_its_weighted_lyapunov_function_passes_with_it() {
        // eigenvalues −1, −1, A + Aᵀ indefinite; AᵀP + PA ≺ 0 for P solving AᵀP + PA = −I
        let a = DMatrix::from_row_slice(2, 2, &[-1.0, 4.0, 0.0, -1.0]);
        let p = DMatrix::from_row_slice(2, 2, &[0.5, 1.0, 1.0, 4.5]);
        let lyapunov = &a.transpose() * &p + &p * &a;
        assert!((lyapunov + DMatrix::<f64>::identity(2, 2)).abs().max() < 1e-12);
        let metric = LyapunovMetric::from_matrix(&p, "m").unwrap();
        let model = linear_model(a);
        assert!(check_dynamics_stability(&model, &LyapunovMetric::euclidean(2), "m").is_err());
        let margin = check_dynamics_stability(&model, &metric, "m").unwrap();
        assert!((margin.0 - 1.0).abs() < 1e-9, "{margin:?}");
    }

    #[test]
    fn attractor_offset_is_refused() {
        let a = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -1.0]);
        let mut g = linear_model(a);
        g.means[0][2] += 0.5;
        assert!(matches!(
            check_dynamics_stability(&g, &LyapunovMetric::euclidean(2), "m"),
            Err(CdsError::AttractorOffset { .. })
        ));
    }
}
