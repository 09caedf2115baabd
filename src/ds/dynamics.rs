//! A learned, checked-stable dynamical system `ξ̇ = f̂(ξ − ξ*)` (eq. 1, 5–6 of seed 002).

use nalgebra::{DVector, SVector};

use crate::ds::diffeomorphism::LocalTranslations;
use crate::ds::error::{CdsError, Result};
use crate::ds::gmm::Gmm;
use crate::ds::gmr::{FixedGmr, Gmr};
use crate::ds::lyapunov::LyapunovMetric;
use crate::ds::stability::{check_dynamics_stability, StabilityMargin};

/// Largest state dimension of the allocation-free dynamic path.
pub const MAX_STATE_DIM: usize = 64;

/// A SEDS model over `[ξ; ξ̇]` with its attractor ξ* (in the coordinates of the
/// data; 0 when the state is already expressed relative to the target, as in
/// seed 002 §3.2.1) and its Lyapunov function `V = (ξ − ξ*)ᵀP(ξ − ξ*)`. Construction
/// refuses a model that is not stable under it. Optionally the mixture is learned in
/// coordinates `ξ* + φ(ξ − ξ*)` of a diffeomorphism φ ([`crate::ds::diffeomorphism`]), and
/// the system is `ξ̇ = J_φ⁻¹ f̂(φ(ξ − ξ*))`, stable under `V(φ(ξ − ξ*))`.
#[derive(Debug, Clone)]
pub struct DynamicsModel {
    gmm: Gmm,
    attractor: DVector<f64>,
    lyapunov: LyapunovMetric,
    gmr: Gmr,
    margin: StabilityMargin,
    warp: LocalTranslations,
}

impl DynamicsModel {
    /// A model stable under SEDS's `V = |ξ − ξ*|²`; `what` names the model (e.g. its
    /// file) in errors.
    pub fn new(gmm: Gmm, attractor: DVector<f64>, what: &str) -> Result<Self> {
        let d = attractor.len();
        Self::with_lyapunov(gmm, attractor, LyapunovMetric::euclidean(d), what)
    }

    /// A model stable under `V = (ξ − ξ*)ᵀP(ξ − ξ*)` of `lyapunov`.
    pub fn with_lyapunov(gmm: Gmm, attractor: DVector<f64>, lyapunov: LyapunovMetric, what: &str) -> Result<Self> {
        let d = attractor.len();
        if d == 0 || d > MAX_STATE_DIM {
            return Err(CdsError::Dimension { what: format!("{what}: attractor"), expected: gmm.dim() / 2, got: d });
        }
        if attractor.iter().any(|v| !v.is_finite()) {
            return Err(CdsError::NonFinite { what: what.into(), location: "attractor".into() });
        }
        if lyapunov.dim() != d {
            return Err(CdsError::Dimension {
                what: format!("{what}: Lyapunov matrix P"),
                expected: d,
                got: lyapunov.dim(),
            });
        }
        let margin = check_dynamics_stability(&gmm, &lyapunov, what)?;
        let inputs: Vec<usize> = (0..d).collect();
        let outputs: Vec<usize> = (d..2 * d).collect();
        let gmr = Gmr::new(&gmm, &inputs, &outputs)?;
        Ok(Self { gmm, attractor, lyapunov, gmr, margin, warp: LocalTranslations::identity(d) })
    }

    /// The same mixture, learned in the coordinates of `warp` (checked when it was built).
    pub fn with_warp(mut self, warp: LocalTranslations) -> Result<Self> {
        if warp.dim() != self.dim() {
            return Err(CdsError::Dimension {
                what: "warp of a DS model".into(),
                expected: self.dim(),
                got: warp.dim(),
            });
        }
        self.warp = warp;
        Ok(self)
    }

    /// φ (the identity for a model learned on the states themselves).
    pub fn warp(&self) -> &LocalTranslations {
        &self.warp
    }

    pub fn dim(&self) -> usize {
        self.attractor.len()
    }
    pub fn gmm(&self) -> &Gmm {
        &self.gmm
    }
    pub fn attractor(&self) -> &DVector<f64> {
        &self.attractor
    }
    pub fn lyapunov(&self) -> &LyapunovMetric {
        &self.lyapunov
    }
    pub fn margin(&self) -> StabilityMargin {
        self.margin
    }
    pub fn gmr(&self) -> &Gmr {
        &self.gmr
    }

    /// `out ← f̂(x − ξ*)` (with a warp: `J_φ⁻¹ f̂(φ(x − ξ*))`); no allocation without a warp.
    /// Slices must have length `dim()`.
    #[inline]
    pub fn velocity_into(&self, x: &[f64], out: &mut [f64]) {
        let d = self.dim();
        let mut rel = [0.0; MAX_STATE_DIM];
        for j in 0..d {
            rel[j] = x[j] - self.attractor[j];
        }
        if self.warp.terms().is_empty() {
            self.gmr.predict_into(&rel[..d], out);
        } else {
            let mut z = [0.0; MAX_STATE_DIM];
            let mut path = vec![0.0; self.warp.terms().len() * d];
            self.warp.apply_recording(&rel[..d], &mut z[..d], &mut path);
            self.gmr.predict_into(&z[..d], out);
            self.warp.solve_jacobian(out, &path);
        }
    }

    /// Checked velocity for user-supplied states.
    pub fn velocity(&self, x: &[f64]) -> Result<DVector<f64>> {
        if x.len() != self.dim() {
            return Err(CdsError::Dimension { what: "DS query state".into(), expected: self.dim(), got: x.len() });
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(CdsError::NonFinite { what: "DS query state".into(), location: format!("{x:?}") });
        }
        let mut out = DVector::zeros(self.dim());
        self.velocity_into(x, out.as_mut_slice());
        Ok(out)
    }

    /// Fixed-size copy for the control loop.
    pub fn to_fixed<const D: usize>(&self) -> Result<FixedDynamics<D>> {
        Ok(FixedDynamics {
            gmr: FixedGmr::from_gmr(&self.gmr)?,
            attractor: SVector::from_column_slice(self.attractor.as_slice()),
            warp: (!self.warp.terms().is_empty()).then(|| self.warp.clone()),
        })
    }
}

/// [`DynamicsModel`] with compile-time dimension.
#[derive(Debug, Clone)]
pub struct FixedDynamics<const D: usize> {
    gmr: FixedGmr<D, D>,
    attractor: SVector<f64, D>,
    warp: Option<LocalTranslations>,
}

impl<const D: usize> FixedDynamics<D> {
    #[inline]
    pub fn velocity(&self, x: &SVector<f64, D>) -> SVector<f64, D> {
        let rel = x - self.attractor;
        match &self.warp {
            None => self.gmr.predict(&rel),
            Some(warp) => {
                let (z, inverse_jacobian) = warp.apply_with_inverse_jacobian::<D>(&rel);
                inverse_jacobian * self.gmr.predict(&z)
            }
        }
    }
    pub fn attractor(&self) -> &SVector<f64, D> {
        &self.attractor
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ds::diffeomorphism::tests_support::translations;
    use crate::ds::stability::tests_support::stable_linear_gmm;
    use nalgebra::{DMatrix, Vector2};

    fn warped() -> DynamicsModel {
        let attractor = DVector::from_column_slice(&[1.0, -2.0]);
        DynamicsModel::new(stable_linear_gmm(), attractor, "test").unwrap().with_warp(translations()).unwrap()
    }

    #[test]
    fn a_warped_model_moves_phi_of_the_state_as_its_mixture_says_in_both_paths() {
        let model = warped();
        let x = [1.3, -1.7];
        let v = model.velocity(&x).unwrap();
        // J_φ ẏ = f̂(φ(y)), y = ξ − ξ*
        let y = [x[0] - 1.0, x[1] + 2.0];
        let phi = model.warp();
        let mut latent = [0.0; 2];
        model.gmr().predict_into(phi.apply(&y).as_slice(), &mut latent);
        let lhs = phi.jacobian(&y) * &v;
        assert!((lhs[0] - latent[0]).abs() < 1e-12 && (lhs[1] - latent[1]).abs() < 1e-12, "{lhs} vs {latent:?}");
        let fixed = model.to_fixed::<2>().unwrap().velocity(&Vector2::new(x[0], x[1]));
        assert!((fixed[0] - v[0]).abs() < 1e-12 && (fixed[1] - v[1]).abs() < 1e-12, "{fixed} vs {v}");
    }

    #[test]
    fn a_warped_model_reaches_its_attractor() {
        let model = warped();
        let mut s = DMatrix::from_column_slice(2, 1, &[1.6, -1.5]);
        let mut v = [0.0; 2];
        for _ in 0..20_000 {
            model.velocity_into(s.as_slice(), &mut v);
            s += DMatrix::from_column_slice(2, 1, &v) * 1e-3;
        }
        assert!((s[0] - 1.0).abs() < 1e-6 && (s[1] + 2.0).abs() < 1e-6, "{s}");
    }
}
