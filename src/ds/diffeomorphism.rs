//! A diffeomorphism of the state space made of locally weighted translations, and the
//! dynamical system it carries over from a learned one (not from the seeds: Perrin &
//! Schlehuber-Caissier 2016, "Fast diffeomorphic matching to learn globally asymptotically
//! stable nonlinear dynamical systems"; the stability argument as in Neumann & Steil 2015,
//! τ-SEDS).
//!
//! One translation moves the space near its centre `c` by `v`, less with distance:
//!
//! `ψ(y) = y + k(y) v`,  `k(y) = exp(−ρ²|y − c|²)`,  `J_ψ(y) = I − 2ρ² k(y) v (y − c)ᵀ`.
//!
//! `|∇k| ≤ ρ√2 e^{−1/2}`, so the displacement `k(y)v` is a contraction when
//! `ρ|v| < e^{1/2}/√2 ≈ 1.166`; then ψ is a bijection of ℝᵈ (y = z − k(y)v has one fixed
//! point for every z) with `det J_ψ = 1 − 2ρ²k vᵀ(y − c) > 0`: a diffeomorphism. Their
//! composition, shifted to fix the origin (the attractor),
//!
//! `φ(y) = ψ_N ∘ … ∘ ψ_1(y) − ψ_N ∘ … ∘ ψ_1(0)`,
//!
//! is one too. A system `ż = f(z)` with a global attractor at 0 and Lyapunov function `V(z)`
//! becomes `ẏ = J_φ(y)⁻¹ f(φ(y))`: then `d/dt φ(y) = f(φ(y))`, so y follows φ⁻¹ of z's
//! trajectory, reaches 0 from everywhere, and `V(φ(y))` is its Lyapunov function. The
//! translations are fitted so that the demonstrations, mapped by φ, are easy for SEDS
//! (`crate::learn::lasa::warp`); [`crate::ds::dynamics::DynamicsModel::with_warp`] runs the result.

use nalgebra::{DMatrix, DVector, SMatrix, SVector};

use crate::ds::error::{CdsError, Result};

/// `ρ|v|` of a translation must stay below this for it to be a diffeomorphism.
pub fn largest_strength() -> f64 {
    (0.5f64).exp() / 2f64.sqrt()
}

/// `ψ(y) = y + exp(−ρ²|y − c|²) v`.
#[derive(Debug, Clone, PartialEq)]
pub struct LocalTranslation {
    pub center: DVector<f64>,
    pub vector: DVector<f64>,
    pub rho: f64,
}

impl LocalTranslation {
    /// `k(y)`.
    #[inline]
    fn weight(&self, y: &[f64]) -> f64 {
        let r2: f64 = y.iter().zip(self.center.iter()).map(|(a, b)| (a - b).powi(2)).sum();
        (-self.rho * self.rho * r2).exp()
    }

    /// `y ← ψ(y)`.
    #[inline]
    pub fn apply_in_place(&self, y: &mut [f64]) {
        let k = self.weight(y);
        for (a, v) in y.iter_mut().zip(self.vector.iter()) {
            *a += k * v;
        }
    }

    /// `J_ψ(y) = I − 2ρ²k(y) v (y − c)ᵀ`.
    pub fn jacobian(&self, y: &[f64]) -> DMatrix<f64> {
        let d = y.len();
        let s = -2.0 * self.rho * self.rho * self.weight(y);
        DMatrix::from_fn(d, d, |r, c| f64::from(u8::from(r == c)) + s * self.vector[r] * (y[c] - self.center[c]))
    }

    /// `b ← J_ψ(y)⁻¹ b`: `J_ψ = I + u wᵀ` with `u = v`, `w = −2ρ²k(y − c)`, inverted by
    /// Sherman–Morrison, `b − u (wᵀb)/(1 + wᵀu)`.
    #[inline]
    fn solve_jacobian_in_place(&self, y: &[f64], b: &mut [f64]) {
        let s = -2.0 * self.rho * self.rho * self.weight(y);
        let (mut wb, mut wu) = (0.0, 0.0);
        for ((yi, ci), (bi, ui)) in y.iter().zip(self.center.iter()).zip(b.iter().zip(self.vector.iter())) {
            wb += s * (yi - ci) * bi;
            wu += s * (yi - ci) * ui;
        }
        let scale = wb / (1.0 + wu);
        for (bi, ui) in b.iter_mut().zip(self.vector.iter()) {
            *bi -= scale * ui;
        }
    }
}

/// `φ = ψ_N ∘ … ∘ ψ_1 − (ψ_N ∘ … ∘ ψ_1)(0)`: a diffeomorphism of ℝᵈ with `φ(0) = 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct LocalTranslations {
    dim: usize,
    terms: Vec<LocalTranslation>,
    offset: DVector<f64>,
}

impl LocalTranslations {
    /// φ = identity.
    pub fn identity(dim: usize) -> Self {
        Self { dim, terms: Vec::new(), offset: DVector::zeros(dim) }
    }

    /// Checks every term (dimension, finite, `ρ > 0`, `ρ|v| <` [`largest_strength`]); `what`
    /// names the model in errors.
    pub fn new(dim: usize, terms: Vec<LocalTranslation>, what: &str) -> Result<Self> {
        for (j, t) in terms.iter().enumerate() {
            if t.center.len() != dim || t.vector.len() != dim {
                return Err(CdsError::Dimension {
                    what: format!("{what}: translation {j}"),
                    expected: dim,
                    got: if t.center.len() != dim { t.center.len() } else { t.vector.len() },
                });
            }
            if !t.rho.is_finite() || t.center.iter().chain(t.vector.iter()).any(|v| !v.is_finite()) {
                return Err(CdsError::NonFinite { what: what.into(), location: format!("translation {j}") });
            }
            let strength = t.rho * t.vector.norm();
            if !(t.rho > 0.0) || !(strength < largest_strength()) {
                return Err(CdsError::InvalidArgument {
                    name: format!("{what}: translation {j}"),
                    reason: format!(
                        "ρ = {} and ρ|v| = {strength:.4}: a diffeomorphism needs ρ > 0 and ρ|v| < {:.4}",
                        t.rho,
                        largest_strength()
                    ),
                });
            }
        }
        let mut origin = vec![0.0; dim];
        for t in &terms {
            t.apply_in_place(&mut origin);
        }
        Ok(Self { dim, terms, offset: DVector::from_vec(origin) })
    }

    pub fn dim(&self) -> usize {
        self.dim
    }
    pub fn terms(&self) -> &[LocalTranslation] {
        &self.terms
    }

    /// `φ(y)`.
    pub fn apply(&self, y: &[f64]) -> DVector<f64> {
        let mut z = y.to_vec();
        for t in &self.terms {
            t.apply_in_place(&mut z);
        }
        DVector::from_vec(z) - &self.offset
    }

    /// `z ← φ(y)`, keeping the intermediate points `ψ_j ∘ … ∘ ψ_1(y)` in `path` (at least
    /// `N·d` long) for [`LocalTranslations::solve_jacobian`].
    pub fn apply_recording(&self, y: &[f64], z: &mut [f64], path: &mut [f64]) {
        let d = self.dim;
        z.copy_from_slice(y);
        for (j, t) in self.terms.iter().enumerate() {
            path[j * d..(j + 1) * d].copy_from_slice(z);
            t.apply_in_place(z);
        }
        for (zi, o) in z.iter_mut().zip(self.offset.iter()) {
            *zi -= o;
        }
    }

    /// `b ← J_φ(y)⁻¹ b` at the y whose `path` [`LocalTranslations::apply_recording`] kept:
    /// `J_φ = J_N ⋯ J_1`, so `J_φ⁻¹ b = J_1⁻¹ ⋯ J_N⁻¹ b`, each at its own intermediate point.
    pub fn solve_jacobian(&self, b: &mut [f64], path: &[f64]) {
        let d = self.dim;
        for (j, t) in self.terms.iter().enumerate().rev() {
            t.solve_jacobian_in_place(&path[j * d..(j + 1) * d], b);
        }
    }

    /// `(φ(y), J_φ(y)⁻¹)` for a compile-time dimension D (= [`LocalTranslations::dim`]),
    /// without allocation: `J_φ⁻¹ = J_1⁻¹ ⋯ J_N⁻¹`, each `J_ψ = I + u wᵀ` (`u = v`,
    /// `w = −2ρ²k(y − c)` at its own intermediate point) inverted by Sherman–Morrison,
    /// `I − u wᵀ/(1 + wᵀu)`, and multiplied on from the right as the points are passed.
    pub fn apply_with_inverse_jacobian<const D: usize>(
        &self,
        y: &SVector<f64, D>,
    ) -> (SVector<f64, D>, SMatrix<f64, D, D>) {
        let mut p = *y;
        let mut inverse = SMatrix::<f64, D, D>::identity();
        for t in &self.terms {
            let k = t.weight(p.as_slice());
            let u = SVector::<f64, D>::from_column_slice(t.vector.as_slice());
            let w = (p - SVector::<f64, D>::from_column_slice(t.center.as_slice())) * (-2.0 * t.rho * t.rho * k);
            inverse -= (inverse * u) * (w.transpose() / (1.0 + w.dot(&u)));
            p += u * k;
        }
        (p - SVector::<f64, D>::from_column_slice(self.offset.as_slice()), inverse)
    }

    /// `J_φ(y)` (d×d) by the chain rule; for checks and tests.
    pub fn jacobian(&self, y: &[f64]) -> DMatrix<f64> {
        let d = self.dim;
        let mut total = DMatrix::identity(d, d);
        let mut p = y.to_vec();
        for t in &self.terms {
            total = t.jacobian(&p) * total;
            t.apply_in_place(&mut p);
        }
        total
    }
}

#[cfg(test)]
pub(crate) mod tests_support {
    use super::*;

    /// Three translations of the plane, one narrow.
    pub(crate) fn translations() -> LocalTranslations {
        let t = |c: [f64; 2], v: [f64; 2], rho: f64| LocalTranslation {
            center: DVector::from_column_slice(&c),
            vector: DVector::from_column_slice(&v),
            rho,
        };
        LocalTranslations::new(
            2,
            vec![t([0.3, 0.1], [0.2, -0.4], 2.0), t([-0.2, 0.5], [-0.3, 0.1], 3.0), t([0.1, 0.1], [0.05, 0.05], 10.0)],
            "test",
        )
        .unwrap()
    }
}

#[cfg(test)]
mod tests {
    use super::tests_support::translations;
    use super::*;

    #[test]
    fn the_origin_is_fixed_and_the_jacobian_matches_finite_differences() {
        let phi = translations();
        assert!(phi.apply(&[0.0, 0.0]).norm() < 1e-15);
        let y = [0.25, 0.2];
        let j = phi.jacobian(&y);
        let h = 1e-6;
        for c in 0..2 {
            let (mut a, mut b) = (y, y);
            a[c] += h;
            b[c] -= h;
            let column = (phi.apply(&a) - phi.apply(&b)) / (2.0 * h);
            assert!((column - j.column(c)).norm() < 1e-7, "column {c}");
        }
        // the recorded solve is J⁻¹
        let (mut z, mut path) = (vec![0.0; 2], vec![0.0; 2 * phi.terms().len()]);
        phi.apply_recording(&y, &mut z, &mut path);
        assert!((DVector::from_vec(z.clone()) - phi.apply(&y)).norm() < 1e-15);
        let mut b = vec![0.7, -1.3];
        phi.solve_jacobian(&mut b, &path);
        let back = &j * DVector::from_vec(b);
        assert!((back - DVector::from_vec(vec![0.7, -1.3])).norm() < 1e-12);
        // and so is the fixed-size inverse
        let (z_fixed, inverse) = phi.apply_with_inverse_jacobian::<2>(&nalgebra::Vector2::new(y[0], y[1]));
        assert!((z_fixed[0] - z[0]).abs() < 1e-15 && (z_fixed[1] - z[1]).abs() < 1e-15);
        let identity = DMatrix::from_column_slice(2, 2, inverse.as_slice()) * &j;
        assert!((identity - DMatrix::identity(2, 2)).norm() < 1e-12);
    }

    #[test]
    fn a_translation_too_strong_to_be_invertible_is_refused_by_name() {
        let t =
            LocalTranslation { center: DVector::zeros(2), vector: DVector::from_column_slice(&[0.5, 0.0]), rho: 2.4 };
        let e = LocalTranslations::new(2, vec![t], "shape.yaml").unwrap_err().to_string();
        assert!(e.contains("shape.yaml") && e.contains("diffeomorphism"), "{e}");
    }
}
