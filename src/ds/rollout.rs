//! Reproduction of a single DS by explicit Euler integration (seed 002 §3.2.2:
//! `ξ ← ξ + ξ̇ Δt`), for any velocity field: a checked [`DynamicsModel`] or a bare
//! regression (an unconstrained GMR baseline, which may diverge).

use nalgebra::DVector;

use crate::ds::dynamics::DynamicsModel;
use crate::ds::error::{CdsError, Result};
use crate::ds::gmr::Gmr;

/// `ξ̇ = f(ξ)` in the coordinates of the data.
pub trait VelocityField {
    fn dim(&self) -> usize;
    /// `out ← f(x)`; slices of length [`VelocityField::dim`].
    fn velocity_into(&self, x: &[f64], out: &mut [f64]);
    /// The attractor ξ*.
    fn attractor(&self) -> DVector<f64>;
}

impl VelocityField for DynamicsModel {
    fn dim(&self) -> usize {
        DynamicsModel::dim(self)
    }
    fn velocity_into(&self, x: &[f64], out: &mut [f64]) {
        DynamicsModel::velocity_into(self, x, out)
    }
    fn attractor(&self) -> DVector<f64> {
        DynamicsModel::attractor(self).clone()
    }
}

/// A regression `ξ̇ = gmr(ξ − ξ*)` of states relative to `attractor`, unchecked.
pub struct ShiftedGmr<'a> {
    pub gmr: &'a Gmr,
    pub attractor: DVector<f64>,
    scratch: std::cell::RefCell<Vec<f64>>,
}

impl<'a> ShiftedGmr<'a> {
    pub fn new(gmr: &'a Gmr, attractor: DVector<f64>) -> Self {
        let d = attractor.len();
        Self { gmr, attractor, scratch: std::cell::RefCell::new(vec![0.0; d]) }
    }
}

impl VelocityField for ShiftedGmr<'_> {
    fn dim(&self) -> usize {
        self.attractor.len()
    }
    fn velocity_into(&self, x: &[f64], out: &mut [f64]) {
        let mut rel = self.scratch.borrow_mut();
        for ((r, a), b) in rel.iter_mut().zip(x).zip(self.attractor.iter()) {
            *r = a - b;
        }
        self.gmr.predict_into(&rel, out);
    }
    fn attractor(&self) -> DVector<f64> {
        self.attractor.clone()
    }
}

/// Integration settings.
#[derive(Debug, Clone, Copy)]
pub struct RolloutConfig {
    pub dt: f64,
    pub max_steps: usize,
    /// The attractor counts as reached when `|ξ − ξ*| < tolerance`.
    pub tolerance: f64,
}

/// States beyond this norm count as diverged.
const DIVERGED_NORM: f64 = 1e9;

/// A reproduced trajectory: states and velocities point-major.
#[derive(Debug, Clone)]
pub struct Trajectory {
    pub dim: usize,
    pub t: Vec<f64>,
    pub x: Vec<f64>,
    pub v: Vec<f64>,
    pub reached: bool,
    /// The state left the finite range (only an unchecked field can); the trajectory ends
    /// at the last finite state.
    pub diverged: bool,
}

impl Trajectory {
    pub fn len(&self) -> usize {
        self.t.len()
    }
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}

/// Integrates from `start` until the attractor is reached, the state diverges or
/// `max_steps` is used up. Errors only for bad arguments.
pub fn rollout(field: &impl VelocityField, start: &[f64], cfg: &RolloutConfig) -> Result<Trajectory> {
    let d = field.dim();
    if start.len() != d {
        return Err(CdsError::Dimension { what: "simulation start".into(), expected: d, got: start.len() });
    }
    if start.iter().any(|v| !v.is_finite()) {
        return Err(CdsError::NonFinite { what: "simulation start".into(), location: format!("{start:?}") });
    }
    if !(cfg.dt > 0.0 && cfg.dt.is_finite()) {
        return Err(CdsError::InvalidArgument {
            name: "dt".into(),
            reason: format!("must be positive, got {}", cfg.dt),
        });
    }
    let attractor = field.attractor();
    let mut x = start.to_vec();
    let mut v = vec![0.0; d];
    let mut traj = Trajectory { dim: d, t: Vec::new(), x: Vec::new(), v: Vec::new(), reached: false, diverged: false };
    for step in 0..=cfg.max_steps {
        field.velocity_into(&x, &mut v);
        traj.t.push(step as f64 * cfg.dt);
        traj.x.extend_from_slice(&x);
        traj.v.extend_from_slice(&v);
        let distance = x.iter().zip(attractor.iter()).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
        if distance < cfg.tolerance {
            traj.reached = true;
            break;
        }
        if step == cfg.max_steps {
            break;
        }
        for j in 0..d {
            x[j] += v[j] * cfg.dt;
        }
        if !x.iter().all(|a| a.is_finite() && a.abs() < DIVERGED_NORM) {
            traj.diverged = true;
            break;
        }
    }
    Ok(traj)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ds::cascade::test_models::stable_ds;

    #[test]
    fn reaches_the_attractor_and_records_every_step() {
        let m = stable_ds(2, 1.0);
        let tr = rollout(&m, &[20.0, -10.0], &RolloutConfig { dt: 0.01, max_steps: 5000, tolerance: 0.01 }).unwrap();
        assert!(tr.reached);
        assert_eq!(tr.x.len(), tr.len() * 2);
        let last = &tr.x[tr.x.len() - 2..];
        assert!((last[0].powi(2) + last[1].powi(2)).sqrt() < 0.01);
        // Euler consistency: x_{i+1} = x_i + v_i dt.
        assert!((tr.x[2] - (tr.x[0] + tr.v[0] * 0.01)).abs() < 1e-12);
        let short = rollout(&m, &[20.0, -10.0], &RolloutConfig { dt: 0.01, max_steps: 3, tolerance: 0.01 }).unwrap();
        assert!(!short.reached && short.len() == 4);
    }

    #[test]
    fn bad_arguments_are_refused() {
        let m = stable_ds(2, 1.0);
        let cfg = RolloutConfig { dt: 0.01, max_steps: 10, tolerance: 0.01 };
        assert!(rollout(&m, &[1.0], &cfg).is_err());
        assert!(rollout(&m, &[1.0, f64::NAN], &cfg).is_err());
        assert!(rollout(&m, &[1.0, 1.0], &RolloutConfig { dt: 0.0, ..cfg }).is_err());
    }

    #[test]
    fn an_unstable_field_is_reported_diverged_not_an_error() {
        // ξ̇ = +ξ: one component with A = I, b = 0
        let mut cov = nalgebra::DMatrix::identity(4, 4);
        for j in 0..2 {
            cov[(j + 2, j)] = 1.0;
            cov[(j, j + 2)] = 1.0;
            cov[(j + 2, j + 2)] = 1.01;
        }
        let gmm = crate::ds::gmm::Gmm::new(vec![1.0], vec![DVector::zeros(4)], vec![cov], "unstable").unwrap();
        let gmr = Gmr::new(&gmm, &[0, 1], &[2, 3]).unwrap();
        let field = ShiftedGmr::new(&gmr, DVector::zeros(2));
        let tr = rollout(&field, &[1.0, 1.0], &RolloutConfig { dt: 0.5, max_steps: 1000, tolerance: 0.01 }).unwrap();
        assert!(tr.diverged && !tr.reached && tr.len() < 1000);
    }
}
