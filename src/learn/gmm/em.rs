//! Expectation–maximisation for a full-covariance GMM (Bishop 2007, §9.2), used by
//! seed 002 §3.2.1 for the coupling models and as the SEDS initial guess.

use nalgebra::{DMatrix, DVector};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::ds::error::{CdsError, Result};
use crate::ds::gaussian::PreparedGaussian;
use crate::ds::gmm::{check_data, Gmm};
use crate::ds::logsumexp::log_sum_exp;
use crate::learn::gmm::kmeans::kmeans_pp;

/// Settings of one EM run.
#[derive(Debug, Clone)]
pub struct EmConfig {
    pub k: usize,
    pub max_iter: usize,
    /// Stop when the mean log-likelihood per point improves by less than this.
    pub tol: f64,
    /// Covariance regularisation: `reg · var_j(data)` is added to diagonal entry j.
    pub reg: f64,
    pub seed: u64,
}

impl Default for EmConfig {
    fn default() -> Self {
        Self { k: 5, max_iter: 300, tol: 1e-7, reg: 1e-4, seed: 1 }
    }
}

/// Result of [`fit_em`].
#[derive(Debug, Clone)]
pub struct EmFit {
    pub gmm: Gmm,
    pub log_likelihood: f64,
    pub iterations: usize,
    pub converged: bool,
}

/// Fits a K-component GMM to the columns of `data` (D×N).
pub fn fit_em(data: &DMatrix<f64>, cfg: &EmConfig) -> Result<EmFit> {
    let d = data.nrows();
    let n = data.ncols();
    check_data(data, d, "EM data")?;
    if cfg.k == 0 {
        return Err(CdsError::InvalidArgument { name: "k".into(), reason: "must be at least 1".into() });
    }
    let needed = cfg.k * (d + 1);
    if n < needed {
        return Err(CdsError::TooFewPoints {
            what: "EM data".into(),
            got: n,
            needed,
            reason: format!("K·(D+1) for K = {}, D = {d}", cfg.k),
        });
    }
    let mean = data.column_mean();
    let var: Vec<f64> =
        (0..d).map(|j| data.row(j).iter().map(|v| (v - mean[j]).powi(2)).sum::<f64>() / n as f64).collect();
    let max_var = var.iter().copied().fold(0.0, f64::max);
    if let Some(j) = var.iter().position(|v| !(*v > 1e-14 * max_var.max(1e-300))) {
        return Err(CdsError::SingularCovariance {
            what: "EM data".into(),
            component: 0,
            reason: format!(
                "coordinate {j} is constant (variance {:e}); the data span a lower-dimensional space",
                var[j]
            ),
        });
    }
    let reg = DMatrix::from_diagonal(&DVector::from_iterator(d, var.iter().map(|v| cfg.reg * v)));

    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
    let (centres, labels) = kmeans_pp(data, cfg.k, 10, &mut rng);
    let mut resp = DMatrix::<f64>::zeros(cfg.k, n);
    for (i, &l) in labels.iter().enumerate() {
        resp[(l, i)] = 1.0;
    }
    let mut gmm = m_step(data, &resp, &reg, &centres)?;
    let mut prev = f64::NEG_INFINITY;
    let mut converged = false;
    let mut iterations = 0;
    let mut ll = f64::NEG_INFINITY;
    for it in 0..cfg.max_iter {
        iterations = it + 1;
        ll = e_step(data, &gmm, &mut resp)?;
        let mean_ll = ll / n as f64;
        if (mean_ll - prev).abs() < cfg.tol {
            converged = true;
            break;
        }
        prev = mean_ll;
        gmm = m_step(data, &resp, &reg, &centres)?;
    }
    if !ll.is_finite() {
        return Err(CdsError::EmFailed("log-likelihood is not finite".into()));
    }
    Ok(EmFit { gmm, log_likelihood: ll, iterations, converged })
}

/// Responsibilities `r_kn ∝ πᵏ N(xₙ; μᵏ, Σᵏ)` in log space; returns the total log-likelihood.
fn e_step(data: &DMatrix<f64>, gmm: &Gmm, resp: &mut DMatrix<f64>) -> Result<f64> {
    let comps: Vec<PreparedGaussian> = gmm.prepared("EM")?;
    let log_pri: Vec<f64> = gmm.priors.iter().map(|p| p.max(1e-300).ln()).collect();
    let k = comps.len();
    let mut buf = vec![0.0; k];
    let mut total = 0.0;
    for (i, col) in data.column_iter().enumerate() {
        for c in 0..k {
            buf[c] = log_pri[c] + comps[c].log_pdf(col.as_slice());
        }
        let lse = log_sum_exp(&buf);
        total += lse;
        for c in 0..k {
            resp[(c, i)] = (buf[c] - lse).exp();
        }
    }
    Ok(total)
}

/// Weighted means and covariances; an empty component is re-seeded at its k-means centre.
fn m_step(data: &DMatrix<f64>, resp: &DMatrix<f64>, reg: &DMatrix<f64>, centres: &[DVector<f64>]) -> Result<Gmm> {
    let (d, n) = data.shape();
    let k = resp.nrows();
    let mut priors = Vec::with_capacity(k);
    let mut means = Vec::with_capacity(k);
    let mut covs = Vec::with_capacity(k);
    let data_cov = {
        let m = data.column_mean();
        let c = data.map_with_location(|r, _, v| v - m[r]);
        (&c * c.transpose()) / n as f64
    };
    for c in 0..k {
        let w = resp.row(c);
        let nk: f64 = w.iter().sum();
        if nk < 1e-6 {
            priors.push(1e-6);
            means.push(centres[c].clone());
            covs.push(&data_cov * 0.01 + reg);
            continue;
        }
        let mu = (data * w.transpose()) / nk;
        let centred = data.map_with_location(|r, _, v| v - mu[r]);
        let weighted = DMatrix::from_fn(d, n, |r, i| centred[(r, i)] * w[i]);
        let mut cov = (&weighted * centred.transpose()) / nk;
        cov = (&cov + cov.transpose()) * 0.5 + reg;
        priors.push(nk / n as f64);
        means.push(mu);
        covs.push(cov);
    }
    let s: f64 = priors.iter().sum();
    priors.iter_mut().for_each(|p| *p /= s);
    Gmm::new(priors, means, covs, "EM iterate")
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;
    use rand_distr_free::normal;

    /// Tiny Box–Muller normal sampler so the tests need no extra crate.
    mod rand_distr_free {
        use rand::Rng;
        pub fn normal(rng: &mut impl Rng) -> f64 {
            let u1: f64 = rng.random::<f64>().max(1e-300);
            let u2: f64 = rng.random();
            (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
        }
    }

    fn sample_two_blobs(n_each: usize, seed: u64) -> DMatrix<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut cols = Vec::new();
        for _ in 0..n_each {
            cols.push(normal(&mut rng) * 0.5);
            cols.push(normal(&mut rng) * 0.5);
            cols.push(5.0 + normal(&mut rng));
            cols.push(-3.0 + 0.3 * normal(&mut rng));
        }
        let _ = rng.random::<u8>();
        DMatrix::from_column_slice(2, 2 * n_each, &cols)
    }

    #[test]
    fn recovers_means_and_weights_of_two_blobs() {
        let data = sample_two_blobs(2000, 7);
        let fit = fit_em(&data, &EmConfig { k: 2, ..Default::default() }).unwrap();
        assert!(fit.converged);
        let far = if fit.gmm.means[0][0] > fit.gmm.means[1][0] { 0 } else { 1 };
        let m = &fit.gmm.means[far];
        assert!((m[0] - 5.0).abs() < 0.1 && (m[1] + 3.0).abs() < 0.05, "{m}");
        assert!((fit.gmm.priors[far] - 0.5).abs() < 0.02);
        let s = &fit.gmm.covariances[far];
        assert!((s[(0, 0)] - 1.0).abs() < 0.1 && (s[(1, 1)] - 0.09).abs() < 0.02, "{s}");
    }

    #[test]
    fn same_seed_same_fit_and_likelihood_increases_with_k() {
        let data = sample_two_blobs(300, 3);
        let a = fit_em(&data, &EmConfig { k: 2, seed: 9, ..Default::default() }).unwrap();
        let b = fit_em(&data, &EmConfig { k: 2, seed: 9, ..Default::default() }).unwrap();
        assert_eq!(a.gmm, b.gmm);
        let one = fit_em(&data, &EmConfig { k: 1, ..Default::default() }).unwrap();
        assert!(a.log_likelihood > one.log_likelihood + 100.0);
        assert!(a.gmm.bic(&data).unwrap() < one.gmm.bic(&data).unwrap());
    }

    #[test]
    fn degenerate_inputs_are_refused_with_reason() {
        let few = DMatrix::from_column_slice(2, 3, &[0.0, 1.0, 1.0, 2.0, 3.0, 1.0]);
        assert!(matches!(fit_em(&few, &EmConfig { k: 2, ..Default::default() }), Err(CdsError::TooFewPoints { .. })));
        let flat = DMatrix::from_fn(2, 50, |r, c| if r == 0 { c as f64 } else { 1.0 });
        let err = fit_em(&flat, &EmConfig { k: 2, ..Default::default() }).unwrap_err();
        assert!(err.to_string().contains("coordinate 1"), "{err}");
        let mut nan = sample_two_blobs(20, 1);
        nan[(1, 5)] = f64::INFINITY;
        assert!(matches!(fit_em(&nan, &EmConfig { k: 2, ..Default::default() }), Err(CdsError::NonFinite { .. })));
    }
}
