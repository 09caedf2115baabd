//! Master → slave coupling models of seed 002 §3.2: `ξ̃_slave = E[ξ_slave | Ψ(ξ_master)]`
//! from an EM-fitted GMM over `[Ψ(ξ_master); ξ_slave]`.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::ds::dynamics::MAX_STATE_DIM;
use crate::ds::error::{CdsError, Result};
use crate::ds::gmm::Gmm;
use crate::ds::gmr::{FixedGmr, Gmr};

/// The coupling functions Ψ compared in seed 002 §4.1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind", content = "index")]
pub enum CouplingFn {
    /// `Ψ(ξ) = ‖ξ‖` (the paper's choice for both couplings).
    Norm,
    /// `Ψ(ξ) = ξ^i`, one coordinate (i = 0: horizontal, 1: vertical gaze coordinate).
    Component(usize),
    /// `Ψ(ξ) = ξ` (both gaze coordinates).
    Identity,
}

impl CouplingFn {
    /// Dimension of Ψ(ξ) for a master of dimension `master_dim`.
    pub fn output_dim(&self, master_dim: usize) -> Result<usize> {
        match self {
            CouplingFn::Norm => Ok(1),
            CouplingFn::Component(i) if *i < master_dim => Ok(1),
            CouplingFn::Component(i) => Err(CdsError::InvalidArgument {
                name: "coupling function".into(),
                reason: format!("component {i} outside the master dimension {master_dim}"),
            }),
            CouplingFn::Identity => Ok(master_dim),
        }
    }

    /// `out ← Ψ(master)`; `out.len()` must equal `output_dim`.
    #[inline]
    pub fn apply(&self, master: &[f64], out: &mut [f64]) {
        match self {
            CouplingFn::Norm => out[0] = master.iter().map(|v| v * v).sum::<f64>().sqrt(),
            CouplingFn::Component(i) => out[0] = master[*i],
            CouplingFn::Identity => out.copy_from_slice(master),
        }
    }
}

impl std::str::FromStr for CouplingFn {
    type Err = crate::types::UnknownName;
    fn from_str(s: &str) -> std::result::Result<Self, Self::Err> {
        match s {
            "norm" => Ok(CouplingFn::Norm),
            "identity" => Ok(CouplingFn::Identity),
            other => match other.strip_prefix("component:").map(str::parse::<usize>) {
                Some(Ok(i)) => Ok(CouplingFn::Component(i)),
                _ => Err(crate::types::UnknownName::new("coupling function", other, "norm, identity, component:<i>")),
            },
        }
    }
}

impl std::fmt::Display for CouplingFn {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CouplingFn::Norm => f.write_str("norm"),
            CouplingFn::Identity => f.write_str("identity"),
            CouplingFn::Component(i) => write!(f, "component:{i}"),
        }
    }
}

/// A coupling block: GMM over `[Ψ(ξ_m); ξ_s]` conditioned on Ψ (eq. 5–6 with
/// Ψ as input and ξ_s as output), anchored at the origin:
///
///   ξ̃_s = E[ξ_s | Ψ(ξ_m)] − E[ξ_s | Ψ = 0]
///
/// A learned GMR passes near the origin, not through it (model files more than 0.25 slave
/// standard deviations off are refused on load); the remainder, millimetres for the arm,
/// would hold the slave that far from its attractor for good once the master has arrived
/// (measured: the eye→arm coupling's 4–5 mm kept the arm, and through it the hand, short
/// of their goals, so the grasp never closed). Subtracting it makes ξ_m = 0 ask ξ_s = 0.
#[derive(Debug, Clone)]
pub struct Coupling {
    psi: CouplingFn,
    master_dim: usize,
    slave_dim: usize,
    gmm: Gmm,
    gmr: Gmr,
    /// `E[ξ_s | Ψ = 0]`.
    anchor: [f64; MAX_STATE_DIM],
}

impl Coupling {
    pub fn new(gmm: Gmm, psi: CouplingFn, master_dim: usize, what: &str) -> Result<Self> {
        let p = psi.output_dim(master_dim)?;
        if gmm.dim() <= p {
            return Err(CdsError::Dimension {
                what: format!("{what}: joint [Ψ; ξ_slave] dimension"),
                expected: p + 1,
                got: gmm.dim(),
            });
        }
        if master_dim > MAX_STATE_DIM || gmm.dim() - p > MAX_STATE_DIM {
            return Err(CdsError::Dimension {
                what: format!("{what}: state dimension"),
                expected: MAX_STATE_DIM,
                got: master_dim,
            });
        }
        let slave_dim = gmm.dim() - p;
        let gmr = Gmr::new(&gmm, &(0..p).collect::<Vec<_>>(), &(p..p + slave_dim).collect::<Vec<_>>())?;
        let mut anchor = [0.0; MAX_STATE_DIM];
        gmr.predict_into(&[0.0; MAX_STATE_DIM][..p], &mut anchor[..slave_dim]);
        if anchor.iter().any(|v| !v.is_finite()) {
            anchor = [0.0; MAX_STATE_DIM];
        }
        Ok(Self { psi, master_dim, slave_dim, gmm, gmr, anchor })
    }

    pub fn psi(&self) -> CouplingFn {
        self.psi
    }
    pub fn master_dim(&self) -> usize {
        self.master_dim
    }
    pub fn slave_dim(&self) -> usize {
        self.slave_dim
    }
    pub fn gmm(&self) -> &Gmm {
        &self.gmm
    }
    pub fn gmr(&self) -> &Gmr {
        &self.gmr
    }

    /// `out ← E[ξ_slave | Ψ(master)] − E[ξ_slave | Ψ = 0]`; no allocation.
    #[inline]
    pub fn desired_into(&self, master: &[f64], out: &mut [f64]) {
        let p = self.gmr.n_in();
        let mut psi = [0.0; MAX_STATE_DIM];
        self.psi.apply(master, &mut psi[..p]);
        self.gmr.predict_into(&psi[..p], out);
        out.iter_mut().zip(&self.anchor).for_each(|(o, a)| *o -= a);
    }

    /// `‖E[ξ_slave | Ψ = 0]‖` of the GMM (before anchoring) relative to the slave's spread in the model (RMS of the
    /// slave standard deviations over the components): 0 for a coupling through the origin.
    pub fn relative_offset_at_origin(&self) -> f64 {
        let p = self.gmr.n_in();
        let mut out = [0.0; MAX_STATE_DIM];
        self.gmr.predict_into(&[0.0; MAX_STATE_DIM][..p], &mut out[..self.slave_dim]);
        let offset = out[..self.slave_dim].iter().map(|v| v * v).sum::<f64>().sqrt();
        let mut variance = 0.0;
        for (w, cov) in self.gmm.priors.iter().zip(&self.gmm.covariances) {
            variance += w * (p..p + self.slave_dim).map(|r| cov[(r, r)]).sum::<f64>() / self.slave_dim as f64;
        }
        offset / variance.sqrt().max(1e-300)
    }

    /// Fixed-size copy: master M, Ψ dimension P, slave S.
    pub fn to_fixed<const M: usize, const P: usize, const S: usize>(&self) -> Result<FixedCoupling<M, P, S>> {
        if self.master_dim != M {
            return Err(CdsError::Dimension {
                what: "fixed coupling master".into(),
                expected: M,
                got: self.master_dim,
            });
        }
        if self.slave_dim != S {
            return Err(CdsError::Dimension { what: "fixed coupling slave".into(), expected: S, got: self.slave_dim });
        }
        let anchor = SVector::<f64, S>::from_fn(|i, _| self.anchor[i]);
        Ok(FixedCoupling { psi: self.psi, gmr: FixedGmr::from_gmr(&self.gmr)?, anchor })
    }
}

/// [`Coupling`] with compile-time sizes.
#[derive(Debug, Clone)]
pub struct FixedCoupling<const M: usize, const P: usize, const S: usize> {
    psi: CouplingFn,
    gmr: FixedGmr<P, S>,
    anchor: SVector<f64, S>,
}

impl<const M: usize, const P: usize, const S: usize> FixedCoupling<M, P, S> {
    #[inline]
    pub fn desired(&self, master: &SVector<f64, M>) -> SVector<f64, S> {
        let mut psi = SVector::<f64, P>::zeros();
        self.psi.apply(master.as_slice(), psi.as_mut_slice());
        self.gmr.predict(&psi) - self.anchor
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    /// Slave ≈ 2·Ψ + 1 in each of two coordinates, one-component GMM.
    fn linear_coupling() -> Gmm {
        let mut cov = DMatrix::identity(3, 3) * 0.01;
        cov[(0, 0)] = 1.0;
        cov[(1, 0)] = 2.0;
        cov[(0, 1)] = 2.0;
        cov[(1, 1)] = 4.01;
        cov[(2, 0)] = -1.0;
        cov[(0, 2)] = -1.0;
        cov[(2, 2)] = 1.01;
        cov[(1, 2)] = -2.0;
        cov[(2, 1)] = -2.0;
        Gmm::new(vec![1.0], vec![DVector::from_vec(vec![1.0, 3.0, 0.0])], vec![cov], "c").unwrap()
    }

    #[test]
    fn norm_coupling_conditions_on_the_master_distance() {
        let c = Coupling::new(linear_coupling(), CouplingFn::Norm, 2, "c").unwrap();
        let mut out = [0.0; 2];
        c.desired_into(&[3.0, 4.0], &mut out); // Ψ = 5: E = (11, −4), anchored at E[· | 0] = (1, 1)
        assert!((out[0] - 10.0).abs() < 1e-9 && (out[1] + 5.0).abs() < 1e-9, "{out:?}");
        let fixed = c.to_fixed::<2, 1, 2>().unwrap();
        let f = fixed.desired(&SVector::from([3.0, 4.0]));
        assert!((f[0] - out[0]).abs() < 1e-12 && (f[1] - out[1]).abs() < 1e-12);
        c.desired_into(&[0.0, 0.0], &mut out);
        assert!(out.iter().all(|v| v.abs() < 1e-12), "the master at its attractor asks the slave to be at its own");
        assert!(fixed.desired(&SVector::zeros()).norm() < 1e-12);
    }

    #[test]
    fn component_coupling_uses_one_coordinate() {
        let c = Coupling::new(linear_coupling(), CouplingFn::Component(1), 2, "c").unwrap();
        let mut out = [0.0; 2];
        c.desired_into(&[100.0, 2.0], &mut out);
        assert!((out[0] - 4.0).abs() < 1e-9, "2·Ψ + 1 − 1 at Ψ = 2: {out:?}");
        assert!(Coupling::new(linear_coupling(), CouplingFn::Component(2), 2, "c").is_err());
    }

    #[test]
    fn parse_and_print_round_trip() {
        for f in [CouplingFn::Norm, CouplingFn::Identity, CouplingFn::Component(1)] {
            assert_eq!(f.to_string().parse::<CouplingFn>().unwrap(), f);
        }
        assert!("max".parse::<CouplingFn>().is_err());
    }
}
