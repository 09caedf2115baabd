//! SEDS objectives (Khansari-Zadeh & Billard 2011, eq. 17 and 19) and their
//! analytic gradients with respect to the parameters of [`crate::learn::seds::params`].

use std::cell::RefCell;
use std::rc::Rc;

use serde::{Deserialize, Serialize};

use crate::data::model_file::FitObjective;
use crate::ds::gaussian::LN_2PI;
use crate::learn::seds::params::{decode, Component, Layout};

/// Last evaluated point with its cost and gradient.
type EvalCache = RefCell<Option<(Vec<f64>, f64, Vec<f64>)>>;
/// Lowest cost seen and its parameters.
pub type BestPoint = Rc<RefCell<Option<(f64, Vec<f64>)>>>;

/// Weight of the size penalty on the free factors L and P (normalised units,
/// where typical entries are 0.1–1 and objectives 1e-2–1).
pub const SIZE_PENALTY: f64 = 1e-4;

/// Which SEDS criterion to minimise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Hash)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// `−(1/N) Σₙ ln P(ξₙ, ξ̇ₙ)`: the joint GMM likelihood.
    Likelihood,
    /// `(1/2N) Σₙ |f̂(ξₙ) − ξ̇ₙ|²` with f̂ the GMR of eq. 5.
    Mse,
}

impl std::str::FromStr for Objective {
    type Err = crate::types::UnknownName;
    fn from_str(s: &str) -> std::result::Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "likelihood" | "lik" => Ok(Objective::Likelihood),
            "mse" => Ok(Objective::Mse),
            other => Err(crate::types::UnknownName::new("objective", other, "likelihood, mse")),
        }
    }
}

impl std::fmt::Display for Objective {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Objective::Likelihood => "likelihood",
            Objective::Mse => "mse",
        })
    }
}

impl From<Objective> for FitObjective {
    fn from(o: Objective) -> Self {
        match o {
            Objective::Likelihood => FitObjective::Likelihood,
            Objective::Mse => FitObjective::Mse,
        }
    }
}

/// The SEDS objective a model file records (`data::model_file`, which knows no SEDS).
impl FitObjective {
    /// The SEDS objective, if this was a SEDS fit.
    pub fn seds(self) -> Option<Objective> {
        match self {
            FitObjective::Likelihood => Some(Objective::Likelihood),
            FitObjective::Mse => Some(Objective::Mse),
            FitObjective::Em | FitObjective::EmHeldoutNll => None,
        }
    }
}

/// Training data (already shifted so the attractor is the origin, and scaled)
/// together with the parameterisation: the argmin problem.
pub struct SedsProblem {
    pub layout: Layout,
    pub epsilon: f64,
    pub objective: Objective,
    /// Positions, point-major (n · d).
    pub x: Vec<f64>,
    /// Velocities, point-major (n · d).
    pub v: Vec<f64>,
    cache: EvalCache,
    /// Lowest finite cost evaluated so far and its parameters, shared with the
    /// caller so that the best point survives an optimiser that stops with an error.
    best: BestPoint,
    /// Evaluations so far and the cap. argmin runs its line search without an
    /// iteration limit, so a search that cannot satisfy its conditions would never
    /// return; past the cap (and on a non-finite cost) the cost function reports
    /// an error, which ends L-BFGS with the best point kept in `best`.
    evaluations: std::cell::Cell<u64>,
    pub max_evaluations: u64,
}

/// `z ← L⁻¹ z` for row-major lower-triangular L.
#[inline]
fn forward(l: &[f64], d: usize, z: &mut [f64]) {
    for r in 0..d {
        let mut s = z[r];
        for q in 0..r {
            s -= l[r * d + q] * z[q];
        }
        z[r] = s / l[r * d + r];
    }
}

/// `u ← L⁻ᵀ z`.
#[inline]
fn backward(l: &[f64], d: usize, z: &[f64], u: &mut [f64]) {
    for r in (0..d).rev() {
        let mut s = z[r];
        for q in (r + 1)..d {
            s -= l[q * d + r] * u[q];
        }
        u[r] = s / l[r * d + r];
    }
}

impl SedsProblem {
    pub fn new(layout: Layout, epsilon: f64, objective: Objective, x: Vec<f64>, v: Vec<f64>) -> Self {
        Self {
            layout,
            epsilon,
            objective,
            x,
            v,
            cache: RefCell::new(None),
            best: Rc::new(RefCell::new(None)),
            evaluations: std::cell::Cell::new(0),
            max_evaluations: u64::MAX,
        }
    }

    /// Handle on the best point seen (see the `best` field).
    pub fn best_handle(&self) -> BestPoint {
        Rc::clone(&self.best)
    }

    /// A problem over the same data and parameterisation, with fresh caches.
    pub fn fresh_copy(&self) -> Self {
        Self::new(self.layout, self.epsilon, self.objective, self.x.clone(), self.v.clone())
    }

    pub fn n_points(&self) -> usize {
        self.x.len() / self.layout.d
    }

    /// Cost and gradient at `theta` (cached for the last point asked).
    pub fn cost_grad(&self, theta: &[f64]) -> (f64, Vec<f64>) {
        if let Some((p, c, g)) = self.cache.borrow().as_ref() {
            if p.as_slice() == theta {
                return (*c, g.clone());
            }
        }
        let (c, g) = self.evaluate(theta);
        self.evaluations.set(self.evaluations.get() + 1);
        *self.cache.borrow_mut() = Some((theta.to_vec(), c, g.clone()));
        let better = c.is_finite() && self.best.borrow().as_ref().is_none_or(|(b, _)| c < *b);
        if better {
            *self.best.borrow_mut() = Some((c, theta.to_vec()));
        }
        (c, g)
    }

    fn evaluate(&self, theta: &[f64]) -> (f64, Vec<f64>) {
        let lay = self.layout;
        let (d, k) = (lay.d, lay.k);
        let comps = decode(&lay, theta, self.epsilon);
        let n = self.n_points();
        let inv_n = 1.0 / n as f64;
        let max_logit = comps.iter().map(|c| c.logit).fold(f64::NEG_INFINITY, f64::max);
        let lse_logit = max_logit + comps.iter().map(|c| (c.logit - max_logit).exp()).sum::<f64>().ln();
        let priors: Vec<f64> = comps.iter().map(|c| (c.logit - lse_logit).exp()).collect();

        let mut g_a = vec![0.0; k * d * d];
        let mut g_mu = vec![0.0; k * d];
        let mut g_l = vec![0.0; k * d * d];
        let mut g_r = vec![0.0; k * d * d];
        let mut g_c = vec![0.0; k];
        let mut gk = vec![0.0; k];
        let mut z = vec![0.0; k * d];
        let mut u = vec![0.0; k * d];
        let mut y = vec![0.0; k * d];
        let mut zq = vec![0.0; k * d];
        let mut uq = vec![0.0; k * d];
        let mut f = vec![0.0; d];
        let mut e = vec![0.0; d];
        let mut cost = 0.0;
        let const_lik = -(d as f64) * LN_2PI;

        for i in 0..n {
            let x = &self.x[i * d..(i + 1) * d];
            let v = &self.v[i * d..(i + 1) * d];
            for (c, comp) in comps.iter().enumerate() {
                let zc = &mut z[c * d..(c + 1) * d];
                for j in 0..d {
                    zc[j] = x[j] - comp.mu[j];
                }
                forward(&comp.sigma_chol, d, zc);
                backward(&comp.sigma_chol, d, zc, &mut u[c * d..(c + 1) * d]);
                let z2: f64 = zc.iter().map(|t| t * t).sum();
                let yc = &mut y[c * d..(c + 1) * d];
                for r in 0..d {
                    yc[r] = (0..d).map(|q| comp.a[r * d + q] * x[q]).sum();
                }
                gk[c] = match self.objective {
                    Objective::Mse => comp.logit - comp.log_diag_l - 0.5 * z2,
                    Objective::Likelihood => {
                        let zqc = &mut zq[c * d..(c + 1) * d];
                        for r in 0..d {
                            zqc[r] = v[r] - yc[r];
                        }
                        forward(&comp.r, d, zqc);
                        backward(&comp.r, d, zqc, &mut uq[c * d..(c + 1) * d]);
                        let q2: f64 = zqc.iter().map(|t| t * t).sum();
                        (comp.logit - lse_logit) + const_lik - comp.log_diag_l - comp.log_diag_r - 0.5 * (z2 + q2)
                    }
                };
            }
            let m = gk.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let s: f64 = gk.iter().map(|t| (t - m).exp()).sum();
            let lse = m + s.ln();
            // gk ← responsibilities h_k.
            gk.iter_mut().for_each(|t| *t = (*t - lse).exp());
            match self.objective {
                Objective::Mse => {
                    f.iter_mut().for_each(|t| *t = 0.0);
                    for c in 0..k {
                        for r in 0..d {
                            f[r] += gk[c] * y[c * d + r];
                        }
                    }
                    for r in 0..d {
                        e[r] = f[r] - v[r];
                    }
                    cost += 0.5 * inv_n * e.iter().map(|t| t * t).sum::<f64>();
                    for c in 0..k {
                        let h = gk[c];
                        let dot: f64 = (0..d).map(|r| (y[c * d + r] - f[r]) * e[r]).sum();
                        let cc = h * dot * inv_n;
                        self.accumulate_gaussian(c, cc, &z, &u, &mut g_mu, &mut g_l, &mut g_c);
                        let ga = &mut g_a[c * d * d..(c + 1) * d * d];
                        for r in 0..d {
                            for q in 0..d {
                                ga[r * d + q] += h * inv_n * e[r] * x[q];
                            }
                        }
                    }
                }
                Objective::Likelihood => {
                    cost -= inv_n * lse;
                    for c in 0..k {
                        let cc = -gk[c] * inv_n;
                        self.accumulate_gaussian(c, cc, &z, &u, &mut g_mu, &mut g_l, &mut g_c);
                        let ga = &mut g_a[c * d * d..(c + 1) * d * d];
                        let gr = &mut g_r[c * d * d..(c + 1) * d * d];
                        for r in 0..d {
                            for q in 0..d {
                                ga[r * d + q] += cc * uq[c * d + r] * x[q];
                            }
                            for q in 0..=r {
                                gr[r * d + q] += cc * uq[c * d + r] * zq[c * d + q];
                            }
                        }
                    }
                }
            }
        }
        let mut grad = pack_gradient(&self.layout, &comps, &priors, &g_a, &g_mu, &g_l, &g_r, &g_c);
        cost += self.add_size_penalty(&comps, &mut grad);
        (cost, grad)
    }

    /// The size penalty alone (included in [`SedsProblem::cost_grad`]).
    pub fn size_penalty(&self, theta: &[f64]) -> f64 {
        let comps = decode(&self.layout, theta, self.epsilon);
        let mut scratch = vec![0.0; theta.len()];
        self.add_size_penalty(&comps, &mut scratch)
    }

    /// `λ Σₖ (‖Lᵏ‖² + ‖Pᵏ‖²)` with λ = [`SIZE_PENALTY`]. Without it a component
    /// whose prior has gone to ~0 receives no gradient and may drift to huge
    /// Σ_ξξ (then `Σ_ξ̇ξ Σ_ξξ⁻¹` no longer reproduces Aᵏ in floating point) or a
    /// huge, stiff Aᵏ. Returns the penalty and adds its gradient.
    fn add_size_penalty(&self, comps: &[Component], grad: &mut [f64]) -> f64 {
        let lay = self.layout;
        let d = lay.d;
        let mut pen = 0.0;
        for (c, comp) in comps.iter().enumerate() {
            let mut o = lay.offset(c) + 1 + d;
            for m in [&comp.l, &comp.p] {
                for r in 0..d {
                    for q in 0..=r {
                        let v = m[r * d + q];
                        pen += SIZE_PENALTY * v * v;
                        // L's diagonal is exp(θ): ∂(v²)/∂θ = 2v².
                        let is_log = std::ptr::eq(m, &comp.l) && r == q;
                        grad[o] += SIZE_PENALTY * 2.0 * v * if is_log { v } else { 1.0 };
                        o += 1;
                    }
                }
            }
        }
        pen
    }

    /// Gradient contributions through `ln N(ξ; μᵏ, Σᵏ)` scaled by `cc = ∂J/∂gᵏ`:
    /// `∂/∂μ = Σ⁻¹(ξ−μ) = u`, `∂/∂Σ = ½(u uᵀ − Σ⁻¹)` (the Σ⁻¹ part is added once, via `g_c`).
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn accumulate_gaussian(
        &self,
        c: usize,
        cc: f64,
        _z: &[f64],
        u: &[f64],
        g_mu: &mut [f64],
        g_l: &mut [f64],
        g_c: &mut [f64],
    ) {
        let d = self.layout.d;
        g_c[c] += cc;
        for r in 0..d {
            g_mu[c * d + r] += cc * u[c * d + r];
            for q in 0..d {
                g_l[c * d * d + r * d + q] += cc * u[c * d + r] * u[c * d + q];
            }
        }
    }
}

/// The gradient in θ from the accumulated derivatives of one evaluation: per component
/// `g_a = ∂J/∂Aᵏ`, `g_mu = ∂J/∂μᵏ`, `g_l = Σ cc·u uᵀ` and `g_c = Σ cc` (cc = ∂J/∂ ln wᵏN(ξ; μᵏ, Σᵏ),
/// u = Σᵏ⁻¹(ξ − μᵏ)), `g_r` (likelihood only) for the factor of Qᵏ.
#[allow(clippy::too_many_arguments)]
pub(crate) fn pack_gradient(
    lay: &Layout,
    comps: &[Component],
    priors: &[f64],
    g_a: &[f64],
    g_mu: &[f64],
    g_l: &[f64],
    g_r: &[f64],
    g_c: &[f64],
) -> Vec<f64> {
    let d = lay.d;
    let mut grad = vec![0.0; lay.len()];
    let total_c: f64 = g_c.iter().sum();
    for (c, comp) in comps.iter().enumerate() {
        let mut o = lay.offset(c);
        grad[o] = g_c[c] - priors[c] * total_c;
        o += 1;
        grad[o..o + d].copy_from_slice(&g_mu[c * d..(c + 1) * d]);
        o += d;
        // Σ_ξξ = LLᵀ + δI:  G = ∂J/∂Σ = ½(Σ cc·u uᵀ − (Σ cc) Σ⁻¹),  ∂J/∂L = 2 G L;
        // the diagonal of L is parameterised by its logarithm.
        let g_sigma: Vec<f64> = (0..d * d).map(|i| 0.5 * (g_l[c * d * d + i] - g_c[c] * comp.sigma_inv[i])).collect();
        for r in 0..d {
            for q in 0..=r {
                let gl: f64 = 2.0 * (0..d).map(|t| g_sigma[r * d + t] * comp.l[t * d + q]).sum::<f64>();
                grad[o] = if r == q { gl * comp.l[r * d + r] } else { gl };
                o += 1;
            }
        }
        // A = −(PPᵀ + εI) + (S − Sᵀ):  ∂J/∂P = −(G + Gᵀ) P,  ∂J/∂S_ij = G_ij − G_ji.
        let ga = &g_a[c * d * d..(c + 1) * d * d];
        for r in 0..d {
            for q in 0..=r {
                let mut s = 0.0;
                for t in 0..d {
                    s -= (ga[r * d + t] + ga[t * d + r]) * comp.p[t * d + q];
                }
                grad[o] = s;
                o += 1;
            }
        }
        for i in 0..d {
            for j in (i + 1)..d {
                grad[o] = ga[i * d + j] - ga[j * d + i];
                o += 1;
            }
        }
        if lay.with_q {
            for r in 0..d {
                for q in 0..=r {
                    let gr = g_r[c * d * d + r * d + q];
                    grad[o] = if r == q { gr * comp.r[r * d + r] - g_c[c] } else { gr };
                    o += 1;
                }
            }
        }
    }
    grad
}

impl SedsProblem {
    /// Cost and gradient for argmin, refusing non-finite values and runs past the cap.
    fn checked(&self, p: &[f64]) -> Result<(f64, Vec<f64>), argmin::core::Error> {
        if self.evaluations.get() >= self.max_evaluations {
            return Err(argmin::core::Error::msg(format!("evaluation limit {} reached", self.max_evaluations)));
        }
        let (c, g) = self.cost_grad(p);
        if !c.is_finite() || g.iter().any(|v| !v.is_finite()) {
            return Err(argmin::core::Error::msg("objective or gradient not finite"));
        }
        Ok((c, g))
    }
}

impl argmin::core::CostFunction for SedsProblem {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, p: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        Ok(self.checked(p)?.0)
    }
}

impl argmin::core::Gradient for SedsProblem {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;
    fn gradient(&self, p: &Vec<f64>) -> Result<Vec<f64>, argmin::core::Error> {
        Ok(self.checked(p)?.1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn problem(objective: Objective, d: usize) -> (SedsProblem, Vec<f64>) {
        let layout = Layout { d, k: 3, with_q: objective == Objective::Likelihood };
        let n = 40;
        let x: Vec<f64> = (0..n * d).map(|i| ((i as f64) * 0.731).sin() * 2.0).collect();
        let v: Vec<f64> = (0..n * d).map(|i| -((i as f64) * 0.377).cos()).collect();
        let theta: Vec<f64> = (0..layout.len()).map(|i| ((i as f64 + 0.5) * 1.17).sin() * 0.6).collect();
        (SedsProblem::new(layout, 1e-3, objective, x, v), theta)
    }

    fn check_gradient(objective: Objective, d: usize) {
        let (p, theta) = problem(objective, d);
        let (_, g) = p.cost_grad(&theta);
        for i in 0..theta.len() {
            let h = 1e-6;
            let mut tp = theta.clone();
            tp[i] += h;
            let mut tm = theta.clone();
            tm[i] -= h;
            let fd = (p.evaluate(&tp).0 - p.evaluate(&tm).0) / (2.0 * h);
            assert!(
                (fd - g[i]).abs() < 1e-5 * (1.0 + fd.abs()),
                "{objective} d={d} param {i}: analytic {} vs fd {fd}",
                g[i]
            );
        }
    }

    #[test]
    fn mse_gradient_matches_finite_differences() {
        check_gradient(Objective::Mse, 2);
        check_gradient(Objective::Mse, 3);
    }

    #[test]
    fn likelihood_gradient_matches_finite_differences() {
        check_gradient(Objective::Likelihood, 2);
        check_gradient(Objective::Likelihood, 3);
    }

    #[test]
    fn argmin_interface_refuses_runs_past_the_cap_and_non_finite_points() {
        use argmin::core::CostFunction;
        let (mut p, theta) = problem(Objective::Mse, 2);
        p.max_evaluations = 2;
        assert!(p.cost(&theta).is_ok());
        let mut other = theta.clone();
        other[0] += 0.1;
        assert!(p.cost(&other).is_ok());
        other[0] += 0.1;
        assert!(p.cost(&other).is_err());
        let (p, mut theta) = problem(Objective::Mse, 2);
        theta[1] = f64::NAN;
        assert!(p.cost(&theta).is_err());
        assert!(p.best_handle().borrow().is_none(), "a NaN point must not become the best");
    }

    #[test]
    fn objective_parses_and_prints() {
        assert_eq!("MSE".parse::<Objective>().unwrap(), Objective::Mse);
        assert_eq!(Objective::Likelihood.to_string(), "likelihood");
        assert!("foo".parse::<Objective>().is_err());
    }
}
