//! Unconstrained parameterisation of a SEDS model in which the stability
//! conditions hold by construction.
//!
//! Per component k (state dimension d):
//! - `wᵏ`: prior logit, `πᵏ = softmax(w)ᵏ`;
//! - `μᵏ_ξ ∈ R^d`;
//! - `Lᵏ`: lower triangular, diagonal stored as its logarithm, with
//!   `Σᵏ_ξξ = Lᵏ Lᵏᵀ + δI` (δ = [`SIGMA_FLOOR`]): the floor bounds the condition
//!   number of Σ_ξξ, so that `Aᵏ = Σ_ξ̇ξ Σ_ξξ⁻¹` recomputed from a saved GMM is accurate;
//! - `Pᵏ` (lower triangular) and `Sᵏ` (strictly upper) give
//!   `Aᵏ = −(Pᵏ Pᵏᵀ + εI) + (Sᵏ − Sᵏᵀ)`, so `Aᵏ + Aᵏᵀ = −2(PPᵀ + εI) ≺ −2εI`;
//! - `Rᵏ` (likelihood objective only): lower Cholesky factor, log diagonal, of the
//!   conditional covariance `Qᵏ = Σᵏ_ξ̇ξ̇ − Aᵏ Σᵏ_ξξ Aᵏᵀ`.
//!
//! `μᵏ_ξ̇ = Aᵏ μᵏ_ξ` and `Σᵏ_ξ̇ξ = Aᵏ Σᵏ_ξξ` then give `bᵏ = 0` (attractor at the
//! origin) exactly.

use nalgebra::{DMatrix, DVector};

/// Floor δ on the eigenvalues of Σ_ξξ in normalised units (data RMS 1).
pub const SIGMA_FLOOR: f64 = 1e-4;

/// Lower Cholesky factor of a row-major SPD matrix; `None` if not positive definite.
pub fn cholesky(m: &[f64], d: usize) -> Option<Vec<f64>> {
    let mut c = vec![0.0; d * d];
    for r in 0..d {
        for q in 0..=r {
            let mut s = m[r * d + q];
            for t in 0..q {
                s -= c[r * d + t] * c[q * d + t];
            }
            if r == q {
                if !(s > 0.0) {
                    return None;
                }
                c[r * d + r] = s.sqrt();
            } else {
                c[r * d + q] = s / c[q * d + q];
            }
        }
    }
    Some(c)
}

/// Index layout of the parameter vector.
#[derive(Debug, Clone, Copy)]
pub struct Layout {
    pub d: usize,
    pub k: usize,
    pub with_q: bool,
}

impl Layout {
    pub fn n_tri(&self) -> usize {
        self.d * (self.d + 1) / 2
    }
    pub fn n_skew(&self) -> usize {
        self.d * (self.d - 1) / 2
    }
    /// Parameters of one component.
    pub fn per_component(&self) -> usize {
        1 + self.d + 2 * self.n_tri() + self.n_skew() + if self.with_q { self.n_tri() } else { 0 }
    }
    pub fn len(&self) -> usize {
        self.k * self.per_component()
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    pub fn offset(&self, c: usize) -> usize {
        c * self.per_component()
    }
}

/// One component decoded into dense row-major d×d matrices.
#[derive(Debug, Clone)]
pub struct Component {
    pub logit: f64,
    pub mu: Vec<f64>,
    /// The free lower-triangular factor (Σ_ξξ = L Lᵀ + δI).
    pub l: Vec<f64>,
    /// Σ_ξξ, its lower Cholesky factor and inverse (row-major).
    pub sigma: Vec<f64>,
    pub sigma_chol: Vec<f64>,
    pub sigma_inv: Vec<f64>,
    pub p: Vec<f64>,
    pub a: Vec<f64>,
    /// Lower Cholesky factor of Q (identity when the objective does not use it).
    pub r: Vec<f64>,
    /// `½ ln|Σ_ξξ|` and `Σᵢ ln Rᵢᵢ`.
    pub log_diag_l: f64,
    pub log_diag_r: f64,
}

/// Reads a lower-triangular matrix (log diagonal when `log_diag`) from `src`.
fn read_tri(src: &[f64], d: usize, log_diag: bool, out: &mut [f64]) -> f64 {
    out.iter_mut().for_each(|v| *v = 0.0);
    let mut i = 0;
    let mut log_sum = 0.0;
    for r in 0..d {
        for c in 0..=r {
            let v = src[i];
            i += 1;
            if r == c && log_diag {
                out[r * d + c] = v.exp();
                log_sum += v;
            } else {
                out[r * d + c] = v;
            }
        }
    }
    log_sum
}

/// Writes the lower triangle of `m` (log of the diagonal when `log_diag`).
pub fn write_tri(m: &[f64], d: usize, log_diag: bool, dst: &mut [f64]) {
    let mut i = 0;
    for r in 0..d {
        for c in 0..=r {
            dst[i] = if r == c && log_diag { m[r * d + c].ln() } else { m[r * d + c] };
            i += 1;
        }
    }
}

/// `b ← Σ⁻¹ b` given the lower Cholesky factor C of Σ.
fn solve_spd(c: &[f64], d: usize, b: &mut [f64]) {
    for r in 0..d {
        let mut s = b[r];
        for q in 0..r {
            s -= c[r * d + q] * b[q];
        }
        b[r] = s / c[r * d + r];
    }
    for r in (0..d).rev() {
        let mut s = b[r];
        for q in (r + 1)..d {
            s -= c[q * d + r] * b[q];
        }
        b[r] = s / c[r * d + r];
    }
}

/// The priors `πᵏ = softmax(w)ᵏ` of decoded components.
pub fn priors(comps: &[Component]) -> Vec<f64> {
    let top = comps.iter().map(|c| c.logit).fold(f64::NEG_INFINITY, f64::max);
    let sum: f64 = comps.iter().map(|c| (c.logit - top).exp()).sum();
    comps.iter().map(|c| (c.logit - top).exp() / sum).collect()
}

/// One component of `ξ̇ = Aξ` (residual covariance Q) as a Gaussian over `[ξ; ξ̇]`: mean
/// `[μ; Aμ]`, covariance `[Σ, ΣAᵀ; AΣ, AΣAᵀ + Q]` (made exactly symmetric), so that its
/// regression `Σ_ξ̇ξ Σ_ξξ⁻¹` is A and its offset is 0.
pub fn joint_gaussian(
    a: &DMatrix<f64>,
    sigma: &DMatrix<f64>,
    mu: &DVector<f64>,
    q: &DMatrix<f64>,
) -> (DVector<f64>, DMatrix<f64>) {
    let d = mu.len();
    let svx = a * sigma;
    let mut cov = DMatrix::zeros(2 * d, 2 * d);
    cov.view_mut((0, 0), (d, d)).copy_from(sigma);
    cov.view_mut((d, 0), (d, d)).copy_from(&svx);
    cov.view_mut((0, d), (d, d)).copy_from(&svx.transpose());
    cov.view_mut((d, d), (d, d)).copy_from(&(&svx * a.transpose() + q));
    let mean = DVector::from_iterator(2 * d, mu.iter().copied().chain((a * mu).iter().copied()));
    (mean, (&cov + cov.transpose()) * 0.5)
}

/// Decodes all components from `theta`.
pub fn decode(layout: &Layout, theta: &[f64], epsilon: f64) -> Vec<Component> {
    let d = layout.d;
    (0..layout.k)
        .map(|c| {
            let mut o = layout.offset(c);
            let logit = theta[o];
            o += 1;
            let mu = theta[o..o + d].to_vec();
            o += d;
            let mut l = vec![0.0; d * d];
            read_tri(&theta[o..], d, true, &mut l);
            let mut sigma = vec![0.0; d * d];
            for i in 0..d {
                for j in 0..d {
                    sigma[i * d + j] = (0..d).map(|q| l[i * d + q] * l[j * d + q]).sum::<f64>()
                        + if i == j { SIGMA_FLOOR } else { 0.0 };
                }
            }
            // LLᵀ + δI is positive definite for every finite θ; NaN θ gives NaN, caught by the cost.
            let sigma_chol = cholesky(&sigma, d).unwrap_or_else(|| vec![f64::NAN; d * d]);
            let log_diag_l: f64 = (0..d).map(|i| sigma_chol[i * d + i].ln()).sum();
            let mut sigma_inv = vec![0.0; d * d];
            for col in 0..d {
                let mut e = vec![0.0; d];
                e[col] = 1.0;
                solve_spd(&sigma_chol, d, &mut e);
                for r in 0..d {
                    sigma_inv[r * d + col] = e[r];
                }
            }
            o += layout.n_tri();
            let mut p = vec![0.0; d * d];
            read_tri(&theta[o..], d, false, &mut p);
            o += layout.n_tri();
            let mut a = vec![0.0; d * d];
            for i in 0..d {
                for j in 0..d {
                    let mut ppt = 0.0;
                    for q in 0..d {
                        ppt += p[i * d + q] * p[j * d + q];
                    }
                    a[i * d + j] = -ppt - if i == j { epsilon } else { 0.0 };
                }
            }
            for i in 0..d {
                for j in (i + 1)..d {
                    let s = theta[o];
                    o += 1;
                    a[i * d + j] += s;
                    a[j * d + i] -= s;
                }
            }
            let mut r = vec![0.0; d * d];
            let log_diag_r = if layout.with_q {
                read_tri(&theta[o..], d, true, &mut r)
            } else {
                (0..d).for_each(|i| r[i * d + i] = 1.0);
                0.0
            };
            Component { logit, mu, l, sigma, sigma_chol, sigma_inv, p, a, r, log_diag_l, log_diag_r }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    #[test]
    fn any_parameter_vector_gives_negative_definite_symmetric_part() {
        let layout = Layout { d: 3, k: 4, with_q: true };
        for seed in 0..20u64 {
            let theta: Vec<f64> =
                (0..layout.len()).map(|i| ((i as f64 + 1.3) * (seed as f64 + 0.7)).sin() * 3.0).collect();
            for comp in decode(&layout, &theta, 1e-3) {
                let a = DMatrix::from_row_slice(3, 3, &comp.a);
                let max = (&a + a.transpose()).symmetric_eigenvalues().max();
                assert!(max <= -2e-3 + 1e-12, "max eigenvalue {max}");
            }
        }
    }

    #[test]
    fn position_covariance_has_the_floor_and_a_consistent_factorisation() {
        let layout = Layout { d: 3, k: 2, with_q: false };
        // Very negative log-diagonals would collapse LLᵀ; the floor keeps Σ well conditioned.
        let theta: Vec<f64> =
            (0..layout.len()).map(|i| if i % 3 == 0 { -40.0 } else { ((i as f64) * 0.7).sin() }).collect();
        for comp in decode(&layout, &theta, 1e-3) {
            let s = DMatrix::from_row_slice(3, 3, &comp.sigma);
            assert!(s.clone().symmetric_eigenvalues().min() >= SIGMA_FLOOR * (1.0 - 1e-9));
            let c = DMatrix::from_row_slice(3, 3, &comp.sigma_chol);
            assert!((&c * c.transpose() - &s).amax() < 1e-12);
            let inv = DMatrix::from_row_slice(3, 3, &comp.sigma_inv);
            assert!((&inv * &s - DMatrix::identity(3, 3)).amax() < 1e-8);
            assert!((2.0 * comp.log_diag_l - s.determinant().ln()).abs() < 1e-9);
        }
    }

    #[test]
    fn tri_round_trip_with_log_diagonal() {
        let m = vec![2.0, 0.0, 0.5, 3.0];
        let mut packed = vec![0.0; 3];
        write_tri(&m, 2, true, &mut packed);
        let mut back = vec![0.0; 4];
        let log_sum = read_tri(&packed, 2, true, &mut back);
        assert!(back.iter().zip(&m).all(|(a, b)| (a - b).abs() < 1e-12));
        assert!((log_sum - 6f64.ln()).abs() < 1e-12);
    }
}
