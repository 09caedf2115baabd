//! Gaussian mixture regression (eq. 5–6 of seed 002) for any split of the joint
//! space into input and output coordinates.

use nalgebra::{DMatrix, DVector, SMatrix, SVector};

use crate::ds::error::{CdsError, Result};
use crate::ds::gaussian::PreparedGaussian;
use crate::ds::gmm::Gmm;
use crate::ds::logsumexp::{log_sum_exp, StreamingLogWeights};

/// Eq. 5–6 of seed 002 (with the factors of `Aᵏ` in the standard order):
///
/// `E[y | x] = Σₖ hᵏ(x) (Aᵏ x + bᵏ)`,
/// `hᵏ(x) = πᵏ N(x; μᵏₓ, Σᵏₓₓ) / Σᵢ πⁱ N(x; μⁱₓ, Σⁱₓₓ)`,
/// `Aᵏ = Σᵏ_yx (Σᵏ_xx)⁻¹`, `bᵏ = μᵏ_y − Aᵏ μᵏₓ`.
///
/// The responsibilities are formed in log space with a streaming log-sum-exp, so
/// far from the data the nearest component (in Mahalanobis terms) takes over
/// instead of every weight underflowing to 0/0. Everything that does not depend
/// on `x` is precomputed; a query allocates nothing.
#[derive(Debug, Clone)]
pub struct Gmr {
    n_in: usize,
    n_out: usize,
    k: usize,
    /// `ln πᵏ − ½ n_in ln 2π − ½ ln|Σᵏₓₓ|`, per component.
    log_weight: Vec<f64>,
    /// μᵏₓ, k-major (k · n_in).
    mean_in: Vec<f64>,
    /// Lower-triangular inverse Cholesky factor of Σᵏₓₓ, row-major (k · n_in²).
    chol_inv: Vec<f64>,
    /// Aᵏ row-major (k · n_out · n_in).
    a: Vec<f64>,
    /// bᵏ (k · n_out).
    b: Vec<f64>,
}

impl Gmr {
    /// Conditions `gmm` on the coordinates `inputs` to predict the coordinates `outputs`.
    pub fn new(gmm: &Gmm, inputs: &[usize], outputs: &[usize]) -> Result<Self> {
        let d = gmm.dim();
        gmm.validate("GMR model")?;
        for (name, idx) in [("inputs", inputs), ("outputs", outputs)] {
            if idx.is_empty() {
                return Err(CdsError::InvalidArgument { name: name.into(), reason: "empty index set".into() });
            }
            if let Some(i) = idx.iter().find(|&&i| i >= d) {
                return Err(CdsError::InvalidArgument {
                    name: name.into(),
                    reason: format!("index {i} outside the model dimension {d}"),
                });
            }
        }
        if inputs.iter().any(|i| outputs.contains(i)) {
            return Err(CdsError::InvalidArgument { name: "outputs".into(), reason: "overlaps the inputs".into() });
        }
        let (ni, no, k) = (inputs.len(), outputs.len(), gmm.n_components());
        let mut g = Gmr {
            n_in: ni,
            n_out: no,
            k,
            log_weight: Vec::with_capacity(k),
            mean_in: Vec::with_capacity(k * ni),
            chol_inv: Vec::with_capacity(k * ni * ni),
            a: Vec::with_capacity(k * no * ni),
            b: Vec::with_capacity(k * no),
        };
        for c in 0..k {
            let mu = &gmm.means[c];
            let s = &gmm.covariances[c];
            let mu_i = DVector::from_iterator(ni, inputs.iter().map(|&i| mu[i]));
            let mu_o = DVector::from_iterator(no, outputs.iter().map(|&i| mu[i]));
            let s_ii = DMatrix::from_fn(ni, ni, |r, q| s[(inputs[r], inputs[q])]);
            let s_oi = DMatrix::from_fn(no, ni, |r, q| s[(outputs[r], inputs[q])]);
            let marginal = PreparedGaussian::new(&mu_i, &s_ii, "GMR input marginal", c)?;
            // Aᵏ = Σ_oi Σ_ii⁻¹ = ((Σ_ii)⁻¹ Σ_io)ᵀ, Σ_ii symmetric.
            let chol = s_ii.clone().cholesky().ok_or_else(|| CdsError::SingularCovariance {
                what: "GMR input marginal".into(),
                component: c,
                reason: "Cholesky factorisation failed".into(),
            })?;
            let a = chol.solve(&s_oi.transpose()).transpose();
            let b = &mu_o - &a * &mu_i;
            g.log_weight.push(gmm.priors[c].max(1e-300).ln() + marginal.log_norm);
            g.mean_in.extend(mu_i.iter());
            for r in 0..ni {
                for q in 0..ni {
                    g.chol_inv.push(marginal.chol_inv[(r, q)]);
                }
            }
            for r in 0..no {
                for q in 0..ni {
                    g.a.push(a[(r, q)]);
                }
            }
            g.b.extend(b.iter());
        }
        Ok(g)
    }

    pub fn n_in(&self) -> usize {
        self.n_in
    }
    pub fn n_out(&self) -> usize {
        self.n_out
    }
    pub fn n_components(&self) -> usize {
        self.k
    }

    /// Log of the unnormalised responsibility of component `c` at `x`.
    #[inline]
    fn log_h(&self, c: usize, x: &[f64]) -> f64 {
        let ni = self.n_in;
        let mu = &self.mean_in[c * ni..(c + 1) * ni];
        let li = &self.chol_inv[c * ni * ni..(c + 1) * ni * ni];
        let mut m2 = 0.0;
        for r in 0..ni {
            let mut z = 0.0;
            for q in 0..=r {
                z += li[r * ni + q] * (x[q] - mu[q]);
            }
            m2 += z * z;
        }
        self.log_weight[c] - 0.5 * m2
    }

    /// `out ← E[y | x]`. Panics only on slice-length mismatch (a programming error);
    /// use [`Gmr::predict_checked`] for user-supplied data.
    #[inline]
    pub fn predict_into(&self, x: &[f64], out: &mut [f64]) {
        debug_assert_eq!(x.len(), self.n_in);
        debug_assert_eq!(out.len(), self.n_out);
        let (ni, no) = (self.n_in, self.n_out);
        out.iter_mut().for_each(|o| *o = 0.0);
        let mut weights = StreamingLogWeights::new();
        for c in 0..self.k {
            let Some((rescale, w)) = weights.push(self.log_h(c, x)) else { continue };
            if rescale != 1.0 {
                out.iter_mut().for_each(|o| *o *= rescale);
            }
            let a = &self.a[c * no * ni..(c + 1) * no * ni];
            let b = &self.b[c * no..(c + 1) * no];
            for r in 0..no {
                let mut y = b[r];
                for q in 0..ni {
                    y += a[r * ni + q] * x[q];
                }
                out[r] += w * y;
            }
        }
        match weights.inverse_total() {
            Some(inv) => out.iter_mut().for_each(|o| *o *= inv),
            // Only for inputs so extreme that every Mahalanobis distance overflows.
            None => out.iter_mut().for_each(|o| *o = 0.0),
        }
    }

    /// Checked prediction for user data: dimension and finiteness.
    pub fn predict_checked(&self, x: &[f64]) -> Result<DVector<f64>> {
        if x.len() != self.n_in {
            return Err(CdsError::Dimension { what: "GMR query".into(), expected: self.n_in, got: x.len() });
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(CdsError::NonFinite { what: "GMR query".into(), location: format!("{x:?}") });
        }
        let mut out = DVector::zeros(self.n_out);
        self.predict_into(x, out.as_mut_slice());
        Ok(out)
    }

    /// The normalised responsibilities `hᵏ(x)` (allocates; for plots and tests).
    pub fn responsibilities(&self, x: &[f64]) -> Vec<f64> {
        let l: Vec<f64> = (0..self.k).map(|c| self.log_h(c, x)).collect();
        let lse = log_sum_exp(&l);
        l.iter().map(|v| (v - lse).exp()).collect()
    }

    /// `Aᵏ` as a matrix (n_out × n_in).
    pub fn a_matrix(&self, c: usize) -> DMatrix<f64> {
        let (ni, no) = (self.n_in, self.n_out);
        DMatrix::from_row_slice(no, ni, &self.a[c * no * ni..(c + 1) * no * ni])
    }

    /// `bᵏ`.
    pub fn b_vector(&self, c: usize) -> DVector<f64> {
        DVector::from_column_slice(&self.b[c * self.n_out..(c + 1) * self.n_out])
    }
}

/// One precomputed component of [`FixedGmr`].
#[derive(Debug, Clone, Copy)]
struct FixedComponent<const I: usize, const O: usize> {
    log_weight: f64,
    mean_in: SVector<f64, I>,
    chol_inv: SMatrix<f64, I, I>,
    a: SMatrix<f64, O, I>,
    b: SVector<f64, O>,
}

/// The same regression as [`Gmr`] with compile-time input/output sizes, for the
/// control loop (stack-only arithmetic, no allocation, no bounds checks).
#[derive(Debug, Clone)]
pub struct FixedGmr<const I: usize, const O: usize> {
    comps: Vec<FixedComponent<I, O>>,
}

impl<const I: usize, const O: usize> FixedGmr<I, O> {
    pub fn from_gmr(g: &Gmr) -> Result<Self> {
        if g.n_in != I {
            return Err(CdsError::Dimension { what: "fixed GMR input".into(), expected: I, got: g.n_in });
        }
        if g.n_out != O {
            return Err(CdsError::Dimension { what: "fixed GMR output".into(), expected: O, got: g.n_out });
        }
        let comps = (0..g.k)
            .map(|c| FixedComponent {
                log_weight: g.log_weight[c],
                mean_in: SVector::from_column_slice(&g.mean_in[c * I..(c + 1) * I]),
                chol_inv: SMatrix::from_row_slice(&g.chol_inv[c * I * I..(c + 1) * I * I]),
                a: SMatrix::from_row_slice(&g.a[c * O * I..(c + 1) * O * I]),
                b: SVector::from_column_slice(&g.b[c * O..(c + 1) * O]),
            })
            .collect();
        Ok(Self { comps })
    }

    /// `E[y | x]`, eq. 5–6 (see [`Gmr`]).
    #[inline]
    pub fn predict(&self, x: &SVector<f64, I>) -> SVector<f64, O> {
        let mut out = SVector::<f64, O>::zeros();
        let mut weights = StreamingLogWeights::new();
        for c in &self.comps {
            let z = c.chol_inv * (x - c.mean_in);
            let Some((rescale, w)) = weights.push(c.log_weight - 0.5 * z.norm_squared()) else { continue };
            if rescale != 1.0 {
                out *= rescale;
            }
            out += (c.a * x + c.b) * w;
        }
        weights.inverse_total().map_or_else(SVector::zeros, |inv| out * inv)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2-D → 2-D dynamics-like GMM (joint 4-D) with random-ish SPD covariances.
    pub(crate) fn example_gmm() -> Gmm {
        let mut priors = Vec::new();
        let mut means = Vec::new();
        let mut covs = Vec::new();
        for k in 0..3 {
            let f = k as f64;
            let m = DMatrix::from_fn(4, 4, |r, c| ((r * 4 + c) as f64 * 0.37 + f).sin());
            covs.push(&m * m.transpose() + DMatrix::identity(4, 4) * 0.3);
            means.push(DVector::from_vec(vec![f - 1.0, 0.5 * f, -f, 0.2]));
            priors.push(1.0 + f);
        }
        let s: f64 = priors.iter().sum();
        Gmm::new(priors.iter().map(|p| p / s).collect(), means, covs, "example").unwrap()
    }

    /// Eq. 5–6 written directly from densities and inverses, for comparison.
    fn naive_gmr(g: &Gmm, x: &[f64]) -> DVector<f64> {
        let xv = DVector::from_column_slice(x);
        let mut num = DVector::zeros(2);
        let mut den = 0.0;
        for c in 0..g.n_components() {
            let mu = &g.means[c];
            let s = &g.covariances[c];
            let s_ii = s.view((0, 0), (2, 2)).into_owned();
            let s_oi = s.view((2, 0), (2, 2)).into_owned();
            let inv = s_ii.clone().try_inverse().unwrap();
            let d = &xv - mu.rows(0, 2);
            let p = g.priors[c] * (-0.5 * (d.transpose() * &inv * &d)[(0, 0)]).exp()
                / ((2.0 * std::f64::consts::PI) * s_ii.determinant().sqrt());
            let y = mu.rows(2, 2) + &s_oi * &inv * &d;
            num += y * p;
            den += p;
        }
        num / den
    }

    #[test]
    fn matches_naive_formula() {
        let g = example_gmm();
        let gmr = Gmr::new(&g, &[0, 1], &[2, 3]).unwrap();
        for x in [[0.0, 0.0], [1.0, -0.5], [-2.0, 1.5]] {
            let y = gmr.predict_checked(&x).unwrap();
            let e = naive_gmr(&g, &x);
            assert!((y - &e).norm() < 1e-10 * e.norm().max(1.0), "{x:?}");
        }
    }

    #[test]
    fn fixed_path_equals_dynamic_path() {
        let g = example_gmm();
        let gmr = Gmr::new(&g, &[0, 1], &[2, 3]).unwrap();
        let fixed = FixedGmr::<2, 2>::from_gmr(&gmr).unwrap();
        for x in [[0.3, 0.1], [5.0, -7.0], [1e3, 1e3]] {
            let a = gmr.predict_checked(&x).unwrap();
            let b = fixed.predict(&SVector::from(x));
            assert!((a[0] - b[0]).abs() + (a[1] - b[1]).abs() < 1e-12 * a.norm().max(1.0));
        }
        assert!(FixedGmr::<3, 2>::from_gmr(&gmr).is_err());
    }

    #[test]
    fn any_split_of_inputs_and_outputs() {
        let g = example_gmm();
        let gmr = Gmr::new(&g, &[3, 1], &[0]).unwrap();
        let y = gmr.predict_checked(&[0.2, -0.4]).unwrap();
        assert_eq!(y.len(), 1);
        assert!(y[0].is_finite());
        assert!(Gmr::new(&g, &[0, 1], &[1, 2]).is_err());
        assert!(Gmr::new(&g, &[0, 9], &[2]).is_err());
    }

    #[test]
    fn far_from_data_stays_finite_and_follows_nearest_component() {
        let g = example_gmm();
        let gmr = Gmr::new(&g, &[0, 1], &[2, 3]).unwrap();
        let x = [1e6, -1e6];
        let y = gmr.predict_checked(&x).unwrap();
        assert!(y.iter().all(|v| v.is_finite()));
        let h = gmr.responsibilities(&x);
        let best = (0..3).max_by(|&a, &b| h[a].total_cmp(&h[b])).unwrap();
        let lin = gmr.a_matrix(best) * DVector::from_column_slice(&x) + gmr.b_vector(best);
        assert!((y - &lin).norm() < 1e-6 * lin.norm());
    }

    #[test]
    fn checked_query_refuses_bad_input() {
        let gmr = Gmr::new(&example_gmm(), &[0, 1], &[2, 3]).unwrap();
        assert!(matches!(gmr.predict_checked(&[1.0]), Err(CdsError::Dimension { .. })));
        assert!(matches!(gmr.predict_checked(&[1.0, f64::NAN]), Err(CdsError::NonFinite { .. })));
    }
}
