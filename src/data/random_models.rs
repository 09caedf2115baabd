//! Seeded random models with the structure of learned ones, for benchmarks and tests.

use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::ds::error::Result;
use crate::ds::gmm::Gmm;

fn random_spd(d: usize, rng: &mut ChaCha8Rng, floor: f64) -> DMatrix<f64> {
    let m = DMatrix::from_fn(d, d, |_, _| rng.random_range(-1.0..1.0));
    let c = &m * m.transpose() + DMatrix::identity(d, d) * floor;
    (&c + c.transpose()) * 0.5
}

fn random_priors(k: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let p: Vec<f64> = (0..k).map(|_| rng.random_range(0.2..1.0)).collect();
    let s: f64 = p.iter().sum();
    p.into_iter().map(|v| v / s).collect()
}

/// A K-component GMM over `[ξ; ξ̇]` (ξ ∈ R^d) satisfying the SEDS conditions:
/// `Aᵏ = −(PPᵀ + εI) + (S − Sᵀ)`, `μᵏ_ξ̇ = Aᵏ μᵏ_ξ`, `Σᵏ_ξ̇ξ = Aᵏ Σᵏ_ξξ`.
pub fn random_stable_dynamics(d: usize, k: usize, seed: u64) -> Result<Gmm> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let priors = random_priors(k, &mut rng);
    let mut means = Vec::with_capacity(k);
    let mut covs = Vec::with_capacity(k);
    for _ in 0..k {
        let p = DMatrix::from_fn(d, d, |_, _| rng.random_range(-1.0..1.0));
        let s = DMatrix::from_fn(d, d, |_, _| rng.random_range(-1.0..1.0));
        let a = -(&p * p.transpose() + DMatrix::identity(d, d) * 0.1) + (&s - s.transpose());
        let sxx = random_spd(d, &mut rng, 0.5);
        let mx = DVector::from_fn(d, |_, _| rng.random_range(-5.0..5.0));
        let mv = &a * &mx;
        let svx = &a * &sxx;
        let mut cov = DMatrix::zeros(2 * d, 2 * d);
        cov.view_mut((0, 0), (d, d)).copy_from(&sxx);
        cov.view_mut((d, 0), (d, d)).copy_from(&svx);
        cov.view_mut((0, d), (d, d)).copy_from(&svx.transpose());
        cov.view_mut((d, d), (d, d)).copy_from(&(&svx * a.transpose() + DMatrix::identity(d, d) * 0.1));
        means.push(DVector::from_iterator(2 * d, mx.iter().chain(mv.iter()).copied()));
        covs.push((&cov + cov.transpose()) * 0.5);
    }
    Gmm::new(priors, means, covs, "random stable dynamics")
}

/// A K-component full-covariance GMM in `dim` dimensions.
pub fn random_gmm(dim: usize, k: usize, seed: u64) -> Result<Gmm> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let priors = random_priors(k, &mut rng);
    let means = (0..k).map(|_| DVector::from_fn(dim, |_, _| rng.random_range(-5.0..5.0))).collect();
    let covs = (0..k).map(|_| random_spd(dim, &mut rng, 0.2)).collect();
    Gmm::new(priors, means, covs, "random GMM")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ds::stability::check_dynamics_stability;

    #[test]
    fn random_dynamics_pass_the_stability_check() {
        for (d, seed) in [(2, 1), (3, 2), (9, 3)] {
            let g = random_stable_dynamics(d, 7, seed).unwrap();
            assert!(
                check_dynamics_stability(&g, &crate::ds::lyapunov::LyapunovMetric::euclidean(d), "random").unwrap().0
                    >= 0.2 - 1e-9
            );
        }
        assert_eq!(random_gmm(4, 7, 1).unwrap().n_components(), 7);
    }
}
