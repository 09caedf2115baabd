//! Reproduction of a single DS by explicit Euler integration (seed 002 §3.2.2:
//! `ξ ← ξ + ξ̇ Δt`).

use nalgebra::DVector;

use super::dynamics::DynamicsModel;
use super::error::{CdsError, Result};

/// Integration settings.
#[derive(Debug, Clone, Copy)]
pub struct SimConfig {
    pub dt: f64,
    pub max_steps: usize,
    /// The attractor counts as reached when `|ξ − ξ*| < tolerance`.
    pub tolerance: f64,
}

/// A reproduced trajectory: states and velocities point-major.
#[derive(Debug, Clone)]
pub struct Trajectory {
    pub dim: usize,
    pub t: Vec<f64>,
    pub x: Vec<f64>,
    pub v: Vec<f64>,
    pub reached: bool,
}

impl Trajectory {
    pub fn len(&self) -> usize {
        self.t.len()
    }
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}

/// Integrates from `start` until the attractor is reached or `max_steps` is used up.
pub fn simulate(model: &DynamicsModel, start: &[f64], cfg: &SimConfig) -> Result<Trajectory> {
    let d = model.dim();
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
    let attractor = model.attractor().clone();
    let mut x = start.to_vec();
    let mut v = vec![0.0; d];
    let mut traj = Trajectory { dim: d, t: Vec::new(), x: Vec::new(), v: Vec::new(), reached: false };
    for step in 0..=cfg.max_steps {
        model.velocity_into(&x, &mut v);
        traj.t.push(step as f64 * cfg.dt);
        traj.x.extend_from_slice(&x);
        traj.v.extend_from_slice(&v);
        if (DVector::from_row_slice(&x) - &attractor).norm() < cfg.tolerance {
            traj.reached = true;
            break;
        }
        if step == cfg.max_steps {
            break;
        }
        for j in 0..d {
            x[j] += v[j] * cfg.dt;
        }
        if x.iter().any(|t| !t.is_finite()) {
            return Err(CdsError::NonFinite { what: "simulation".into(), location: format!("step {step}") });
        }
    }
    Ok(traj)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cds::chain::test_models::stable_ds;

    #[test]
    fn reaches_the_attractor_and_records_every_step() {
        let m = stable_ds(2, 1.0);
        let tr = simulate(&m, &[20.0, -10.0], &SimConfig { dt: 0.01, max_steps: 5000, tolerance: 0.01 }).unwrap();
        assert!(tr.reached);
        assert_eq!(tr.x.len(), tr.len() * 2);
        let last = &tr.x[tr.x.len() - 2..];
        assert!((last[0].powi(2) + last[1].powi(2)).sqrt() < 0.01);
        // Euler consistency: x_{i+1} = x_i + v_i dt.
        assert!((tr.x[2] - (tr.x[0] + tr.v[0] * 0.01)).abs() < 1e-12);
        let short = simulate(&m, &[20.0, -10.0], &SimConfig { dt: 0.01, max_steps: 3, tolerance: 0.01 }).unwrap();
        assert!(!short.reached && short.len() == 4);
    }

    #[test]
    fn bad_arguments_are_refused() {
        let m = stable_ds(2, 1.0);
        let cfg = SimConfig { dt: 0.01, max_steps: 10, tolerance: 0.01 };
        assert!(simulate(&m, &[1.0], &cfg).is_err());
        assert!(simulate(&m, &[1.0, f64::NAN], &cfg).is_err());
        assert!(simulate(&m, &[1.0, 1.0], &SimConfig { dt: 0.0, ..cfg }).is_err());
    }
}
