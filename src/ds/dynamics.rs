//! A learned, checked-stable dynamical system `ξ̇ = f̂(ξ − ξ*)` (eq. 1, 5–6 of seed 002).

use nalgebra::{DVector, SVector};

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
/// refuses a model that is not stable under it.
#[derive(Debug, Clone)]
pub struct DynamicsModel {
    gmm: Gmm,
    attractor: DVector<f64>,
    lyapunov: LyapunovMetric,
    gmr: Gmr,
    margin: StabilityMargin,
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
        Ok(Self { gmm, attractor, lyapunov, gmr, margin })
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

    /// `out ← f̂(x − ξ*)`; no allocation. Slices must have length `dim()`.
    #[inline]
    pub fn velocity_into(&self, x: &[f64], out: &mut [f64]) {
        let d = self.dim();
        let mut rel = [0.0; MAX_STATE_DIM];
        for j in 0..d {
            rel[j] = x[j] - self.attractor[j];
        }
        self.gmr.predict_into(&rel[..d], out);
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
        })
    }
}

/// [`DynamicsModel`] with compile-time dimension.
#[derive(Debug, Clone)]
pub struct FixedDynamics<const D: usize> {
    gmr: FixedGmr<D, D>,
    attractor: SVector<f64, D>,
}

impl<const D: usize> FixedDynamics<D> {
    #[inline]
    pub fn velocity(&self, x: &SVector<f64, D>) -> SVector<f64, D> {
        self.gmr.predict(&(x - self.attractor))
    }
    pub fn attractor(&self) -> &SVector<f64, D> {
        &self.attractor
    }
}
