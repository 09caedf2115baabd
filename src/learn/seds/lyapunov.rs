//! Estimation of the weighted quadratic Lyapunov function `V(ξ) = ξᵀPξ`
//! ([`crate::ds::lyapunov`]) from demonstrations, before SEDS is fitted in `z = Lᵀξ`.
//!
//! As LPV-DS does (Figueroa & Billard 2018), P comes first: the `L` (lower triangular,
//! `det L = 1`) whose z-space makes the fewest demonstrated velocities point away from the
//! attractor,
//!
//! `J(L) = 1/N Σᵢ max(0, cos∠(Lᵀξᵢ, Lᵀξ̇ᵢ) + m)² + λ|θ|²`,
//!
//! θ being L's free parameters (log-diagonal, off-diagonal), the margin m asking each
//! velocity to point clearly into V (a hinge at 0 leaves the nearly tangent ones climbing),
//! λ keeping L near the identity where the demonstrations do not ask for more.

use argmin::core::{CostFunction, Executor, Gradient};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::quasinewton::LBFGS;
use nalgebra::{DMatrix, DVector};

use crate::ds::error::{CdsError, Result};
use crate::ds::lyapunov::LyapunovMetric;

/// Settings of [`estimate_metric`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricConfig {
    /// λ of the estimation cost (per squared parameter).
    pub regularisation: f64,
    /// m of the estimation cost: a velocity counts as climbing V unless it points into
    /// it by more than this cosine.
    pub margin: f64,
    pub max_iter: u64,
}

impl Default for MetricConfig {
    fn default() -> Self {
        Self { regularisation: 1e-4, margin: 0.1, max_iter: 200 }
    }
}

/// Estimates P from positions `x` and velocities `v` (d×N, relative to the attractor) by
/// minimising J(L) of the module documentation (L-BFGS from the identity).
pub fn estimate_metric(x: &DMatrix<f64>, v: &DMatrix<f64>, cfg: &MetricConfig) -> Result<LyapunovMetric> {
    let d = x.nrows();
    if v.shape() != x.shape() || d == 0 {
        return Err(CdsError::Dimension {
            what: "Lyapunov estimation: velocities".into(),
            expected: x.ncols(),
            got: v.ncols(),
        });
    }
    let mut xs = Vec::new();
    let mut vs = Vec::new();
    for (xi, vi) in x.column_iter().zip(v.column_iter()) {
        if xi.iter().chain(vi.iter()).any(|a| !a.is_finite()) {
            return Err(CdsError::NonFinite { what: "Lyapunov estimation".into(), location: "a sample".into() });
        }
        if xi.norm() > 0.0 && vi.norm() > 0.0 {
            xs.push(xi.clone_owned());
            vs.push(vi.clone_owned());
        }
    }
    if xs.is_empty() {
        return Err(CdsError::TooFewPoints {
            what: "Lyapunov estimation".into(),
            got: 0,
            needed: 1,
            reason: "samples with non-zero position and velocity".into(),
        });
    }
    let problem = MetricProblem { d, x: xs, v: vs, lambda: cfg.regularisation, margin: cfg.margin };
    let theta0 = vec![0.0; d * (d + 1) / 2];
    let solver = LBFGS::new(MoreThuenteLineSearch::new(), 7)
        .with_tolerance_grad(1e-10)
        .and_then(|s| s.with_tolerance_cost(1e-14))
        .map_err(|e| CdsError::Optimisation(e.to_string()))?;
    let start_cost = problem.cost(&theta0).map_err(|e| CdsError::Optimisation(e.to_string()))?;
    let theta = match Executor::new(problem.clone(), solver)
        .configure(|s| s.param(theta0.clone()).max_iters(cfg.max_iter))
        .run()
    {
        Ok(res) => res.state.best_param.filter(|_| res.state.best_cost <= start_cost).unwrap_or(theta0),
        // a line search that cannot progress: keep the identity
        Err(_) => theta0,
    };
    Ok(LyapunovMetric::from_factor(factor_of(&theta, d)))
}

/// L from θ: diagonal `exp(θ_jj − mean θ_diag)` (so `det L = 1`), below it `θ_ij`,
/// column by column.
fn factor_of(theta: &[f64], d: usize) -> DMatrix<f64> {
    let mut l = DMatrix::zeros(d, d);
    let mut it = theta.iter();
    for c in 0..d {
        for r in c..d {
            l[(r, c)] = *it.next().unwrap_or(&0.0);
        }
    }
    let mean_log = (0..d).map(|j| l[(j, j)]).sum::<f64>() / d as f64;
    for j in 0..d {
        l[(j, j)] = (l[(j, j)] - mean_log).exp();
    }
    l
}

#[derive(Debug, Clone)]
struct MetricProblem {
    d: usize,
    x: Vec<DVector<f64>>,
    v: Vec<DVector<f64>>,
    lambda: f64,
    margin: f64,
}

impl MetricProblem {
    fn value(&self, theta: &[f64]) -> f64 {
        let lt = factor_of(theta, self.d).transpose();
        let violation: f64 = self
            .x
            .iter()
            .zip(&self.v)
            .map(|(x, v)| {
                let (z, w) = (&lt * x, &lt * v);
                let cos = z.dot(&w) / (z.norm() * w.norm()).max(f64::MIN_POSITIVE);
                (cos + self.margin).max(0.0).powi(2)
            })
            .sum();
        violation / self.x.len() as f64 + self.lambda * theta.iter().map(|t| t * t).sum::<f64>()
    }
}

impl CostFunction for MetricProblem {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, theta: &Vec<f64>) -> std::result::Result<f64, argmin::core::Error> {
        let c = self.value(theta);
        if c.is_finite() {
            Ok(c)
        } else {
            Err(argmin::core::Error::msg("Lyapunov estimation cost not finite"))
        }
    }
}

impl Gradient for MetricProblem {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;
    /// Central differences: θ has d(d+1)/2 entries (45 for the hand) and J is C¹.
    fn gradient(&self, theta: &Vec<f64>) -> std::result::Result<Vec<f64>, argmin::core::Error> {
        const H: f64 = 1e-6;
        let mut probe = theta.clone();
        let mut g = Vec::with_capacity(theta.len());
        for j in 0..theta.len() {
            probe[j] = theta[j] + H;
            let up = self.value(&probe);
            probe[j] = theta[j] - H;
            let down = self.value(&probe);
            probe[j] = theta[j];
            g.push((up - down) / (2.0 * H));
        }
        if g.iter().all(|v| v.is_finite()) {
            Ok(g)
        } else {
            Err(argmin::core::Error::msg("Lyapunov estimation gradient not finite"))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Samples of ξ̇ = Aξ from starts on the unit circle: A is stable (eigenvalues −1, −1)
    /// but A + Aᵀ is indefinite, so the Euclidean distance grows along part of each run.
    fn sheared_runs() -> (DMatrix<f64>, DMatrix<f64>) {
        let a = DMatrix::from_row_slice(2, 2, &[-1.0, 4.0, 0.0, -1.0]);
        let mut cols_x = Vec::new();
        let mut cols_v = Vec::new();
        for s in 0..8 {
            let phi = s as f64 * std::f64::consts::TAU / 8.0;
            let mut x = DVector::from_vec(vec![phi.cos(), phi.sin()]);
            for _ in 0..300 {
                let v = &a * &x;
                cols_x.push(x.clone());
                cols_v.push(v.clone());
                x += v * 0.01;
            }
        }
        (DMatrix::from_columns(&cols_x), DMatrix::from_columns(&cols_v))
    }

    #[test]
    fn the_estimated_metric_is_not_raised_by_runs_that_move_away_in_euclidean_distance() {
        let (x, v) = sheared_runs();
        let euclidean = LyapunovMetric::euclidean(2).rising_share(&x, &v);
        let fitted = estimate_metric(&x, &v, &MetricConfig::default()).unwrap();
        let share = fitted.rising_share(&x, &v);
        assert!(euclidean > 0.1, "the test data must climb |ξ|² ({euclidean})");
        assert!(
            share < 0.01,
            "fitted P still raised by {:.1} % of the samples (|ξ|²: {:.1} %)",
            share * 100.0,
            euclidean * 100.0
        );
        assert!((fitted.matrix().determinant() - 1.0).abs() < 1e-9);
    }
}
