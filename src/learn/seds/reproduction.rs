//! A SEDS model refined on the reproduction error of its demonstrations.
//!
//! Both SEDS objectives (the likelihood, eq. 17, and the velocity MSE, eq. 19, of
//! Khansari-Zadeh & Billard 2011) are measured at the demonstrated points. Once a roll-out
//! leaves a demonstration it meets velocities neither objective asked for, and the
//! reproduction error, the measure seed 002 §4.1 scores its models by, can stay large while
//! the objective is small (docs/seds_accuracy.md §2, §5). This stage keeps SEDS's
//! parameterisation, stable for every θ ([`crate::learn::seds::params`]), and minimises from
//! a fitted model
//!
//! ```text
//!   J(θ) = (1/M) Σₘ (1/Nₘ) Σₙ |B (ẑₘₙ(θ) − zₘₙ)|²
//!   ẑₘ₀ = zₘ₀,   ẑₘ,ₙ₊₁ = ẑₘₙ + Δtₘ f̂_θ(ẑₘₙ),   f̂_θ(z) = Σₖ hᵏ(z) Aᵏ z
//! ```
//!
//! the time-aligned distance between each demonstration m and its roll-out from its first
//! point, by the explicit Euler steps of the score
//! ([`crate::learn::evaluate::score_reproduction`]), in the model's coordinates
//! `z = Lᵀ(ξ − ξ*)` of its Lyapunov function ([`crate::ds::lyapunov`]), with `B = L⁻ᵀ` so that
//! the distance is the state's; optionally plus `μ (1/M) Σₘ (1/Nₘ) Σₙ |B (f̂_θ(zₘₙ) − żₘₙ)|²`,
//! the velocity error at the demonstrated points (each term relative to its value at the
//! fit). The stability margin is the fit's: `Aᵏ + Aᵏᵀ ≼ −2εI` in the fit's normalised units.
//! The gradient is the roll-outs' adjoint (one backward pass per roll-out,
//! `ReproductionProblem::cost_grad`).

use std::sync::{Arc, Mutex};

use argmin::core::observers::{Observe, ObserverMode};
use argmin::core::{CostFunction, Executor, Gradient, KV};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::quasinewton::LBFGS;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

use crate::data::demonstration::trajectory::DemoSet;
use crate::ds::error::{CdsError, Result};
use crate::ds::gmm::Gmm;
use crate::ds::lyapunov::LyapunovMetric;
use crate::ds::stability::check_dynamics_stability;
use crate::learn::seds::objective::pack_gradient;
use crate::learn::seds::params::{cholesky, decode, joint_gaussian, priors, write_tri, Component, Layout, SIGMA_FLOOR};

/// Settings of [`refine_on_reproduction`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReproductionSettings {
    /// L-BFGS iterations.
    pub max_iter: u64,
    /// The fit's stride and margin ε: they fix the normalisation (positions and velocities
    /// of the stride's samples to unit RMS) in which the margin holds.
    pub stride: usize,
    pub epsilon: f64,
    /// Weight μ of the velocity error at the demonstrated points beside the reproduction
    /// error (each relative to its value at the fitted model): a field that only has to
    /// reproduce the training roll-outs is free to bend elsewhere, and reproduces a demo it
    /// has not seen worse (docs/seds_accuracy.md §5).
    pub velocity_weight: f64,
}

/// A refined mixture over `[z; ż]` (z: the metric coordinates, attractor at 0) with the
/// objective before (`1 + μ`) and after.
#[derive(Debug, Clone)]
pub struct Refined {
    pub gmm: Gmm,
    pub initial_cost: f64,
    pub final_cost: f64,
    pub evaluations: u64,
    /// The held-out demos' mean squared reproduction error (state units²) at the fitted model
    /// and after each iteration, when held-out demos were given.
    pub held_out_curve: Vec<f64>,
}

/// The lowest cost seen and its parameters, shared with the caller.
type SharedBest = Arc<Mutex<Option<(f64, Vec<f64>)>>>;

/// J (relative to the fitted model's) of parameters whose mixture degenerates.
const DEGENERATE_COST: f64 = 1e6;

/// One demonstration in normalised metric coordinates.
struct Track {
    dt: f64,
    /// Points, point-major; the first is the roll-out's start.
    z: Vec<f64>,
    /// The demonstrated velocities at the points (same units per second).
    v: Vec<f64>,
}

/// The objective J(θ) of the module doc.
struct ReproductionProblem {
    layout: Layout,
    /// The margin in these units: `Aᵏ + Aᵏᵀ ≼ −2·margin·I`.
    margin: f64,
    tracks: Vec<Track>,
    /// `B` scaled back to the state's units (row-major d×d).
    back: Vec<f64>,
    /// Weights of the reproduction term and of the velocity term: each relative to its
    /// value at the fitted model, so that the first L-BFGS step, the gradient itself, is of
    /// the parameters' size.
    scale: f64,
    velocity_scale: f64,
    /// Lowest finite cost seen and its parameters (kept when L-BFGS stops with an error).
    best: SharedBest,
    evaluations: Arc<Mutex<u64>>,
    max_evaluations: u64,
}

/// The mixture's velocity field at one point: `f = Σₖ hᵏ yᵏ`, `yᵏ = Aᵏz`,
/// `uᵏ = Σᵏ⁻¹(z − μᵏ)`, each component's `k·d` block side by side.
struct FieldAt {
    h: Vec<f64>,
    y: Vec<f64>,
    u: Vec<f64>,
    f: Vec<f64>,
}

impl FieldAt {
    fn new(d: usize, k: usize) -> Self {
        Self { h: vec![0.0; k], y: vec![0.0; k * d], u: vec![0.0; k * d], f: vec![0.0; d] }
    }

    /// Evaluates at `z`; `log_weight[k] = ln wᵏ − ½ ln|Σᵏ|` (hᵏ ∝ wᵏ N(z; μᵏ, Σᵏ), the shared
    /// constant cancels).
    fn eval(&mut self, comps: &[Component], log_weight: &[f64], z: &[f64]) {
        let d = z.len();
        for (k, c) in comps.iter().enumerate() {
            let u = &mut self.u[k * d..(k + 1) * d];
            let y = &mut self.y[k * d..(k + 1) * d];
            let mut m = 0.0;
            for r in 0..d {
                u[r] = (0..d).map(|q| c.sigma_inv[r * d + q] * (z[q] - c.mu[q])).sum();
                m += (z[r] - c.mu[r]) * u[r];
                y[r] = (0..d).map(|q| c.a[r * d + q] * z[q]).sum();
            }
            self.h[k] = log_weight[k] - 0.5 * m;
        }
        let top = self.h.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        self.h.iter_mut().for_each(|h| *h = (*h - top).exp());
        let norm: f64 = self.h.iter().sum();
        self.h.iter_mut().for_each(|h| *h /= norm);
        self.f.iter_mut().for_each(|v| *v = 0.0);
        for (k, h) in self.h.iter().enumerate() {
            for r in 0..d {
                self.f[r] += h * self.y[k * d + r];
            }
        }
    }
}

/// Derivatives of J accumulated over the points of a roll-out, in the form
/// [`pack_gradient`] takes.
struct Accumulated {
    g_a: Vec<f64>,
    g_mu: Vec<f64>,
    g_l: Vec<f64>,
    g_c: Vec<f64>,
}

impl Accumulated {
    fn new(d: usize, k: usize) -> Self {
        Self { g_a: vec![0.0; k * d * d], g_mu: vec![0.0; k * d], g_l: vec![0.0; k * d * d], g_c: vec![0.0; k] }
    }

    /// Adds the derivatives through `f̂(z)` given `w = ∂J/∂f̂(z)`: with `∂f̂/∂ ln(wᵏNᵏ) = hᵏ(yᵏ − f̂)`
    /// and `∂f̂/∂Aᵏ = hᵏ (·) zᵀ`.
    fn add(&mut self, at: &FieldAt, z: &[f64], w: &[f64]) {
        let d = z.len();
        for (k, h) in at.h.iter().enumerate() {
            let cc = h * (0..d).map(|r| (at.y[k * d + r] - at.f[r]) * w[r]).sum::<f64>();
            self.g_c[k] += cc;
            for r in 0..d {
                let ur = at.u[k * d + r];
                self.g_mu[k * d + r] += cc * ur;
                for q in 0..d {
                    self.g_l[k * d * d + r * d + q] += cc * ur * at.u[k * d + q];
                    self.g_a[k * d * d + r * d + q] += h * w[r] * z[q];
                }
            }
        }
    }
}

impl ReproductionProblem {
    /// J(θ) and, when `with_gradient`, ∂J/∂θ: each roll-out forward, then its adjoint
    /// backward, on every core:
    ///
    /// ```text
    ///   λ_{N−1} = ∂J/∂ẑ_{N−1},   λₙ = ∂J/∂ẑₙ + (I + Δt ∂f̂/∂z(ẑₙ))ᵀ λₙ₊₁,
    ///   ∂J/∂θ = Σₙ (Δt ∂f̂/∂θ(ẑₙ))ᵀ λₙ₊₁,
    ///   ∂f̂/∂z = Σₖ hᵏAᵏ − Σₖ hᵏ (yᵏ − f̂) uᵏᵀ.
    /// ```
    ///
    /// The cost is not finite when θ is not, or when its mixture degenerates.
    fn cost_grad(&self, theta: &[f64], with_gradient: bool) -> (f64, Vec<f64>) {
        let (d, k) = (self.layout.d, self.layout.k);
        let comps = decode(&self.layout, theta, self.margin);
        let log_weight: Vec<f64> = comps.iter().map(|c| c.logit - c.log_diag_l).collect();
        let priors = priors(&comps);
        let per_track = self.scale / self.tracks.len() as f64;
        let parts: Vec<(f64, Vec<f64>)> = self
            .tracks
            .par_iter()
            .map(|track| {
                let n = track.z.len() / d;
                let weight = per_track / n as f64;
                let mut at = FieldAt::new(d, k);
                let mut path = track.z[..d].to_vec();
                path.reserve((n - 1) * d);
                let mut cost = 0.0;
                for i in 1..n {
                    at.eval(&comps, &log_weight, &path[(i - 1) * d..i * d]);
                    for r in 0..d {
                        let next = path[(i - 1) * d + r] + track.dt * at.f[r];
                        path.push(next);
                    }
                    cost += weight * self.error(&path[i * d..(i + 1) * d], &track.z[i * d..(i + 1) * d]).1;
                }
                // the velocity term: f̂ at the demonstrated points against their velocities
                let mut acc = Accumulated::new(d, k);
                let velocity_weight = self.velocity_scale / (self.tracks.len() * n) as f64;
                let mut w = vec![0.0; d];
                if velocity_weight > 0.0 {
                    for i in 0..n {
                        let z = &track.z[i * d..(i + 1) * d];
                        at.eval(&comps, &log_weight, z);
                        let (direct, e2) = self.error(&at.f, &track.v[i * d..(i + 1) * d]);
                        cost += velocity_weight * e2;
                        if with_gradient {
                            w.iter_mut().zip(&direct).for_each(|(w, g)| *w = 2.0 * velocity_weight * g);
                            acc.add(&at, z, &w);
                        }
                    }
                }
                if !with_gradient {
                    return (cost, Vec::new());
                }
                let mut lambda = vec![0.0; d];
                for i in (1..n).rev() {
                    let (direct, _) = self.error(&path[i * d..(i + 1) * d], &track.z[i * d..(i + 1) * d]);
                    for r in 0..d {
                        lambda[r] += 2.0 * weight * direct[r];
                    }
                    // ẑᵢ = ẑᵢ₋₁ + Δt f̂(ẑᵢ₋₁): the step's parameters and its Jacobian
                    let z = &path[(i - 1) * d..i * d];
                    at.eval(&comps, &log_weight, z);
                    for r in 0..d {
                        w[r] = track.dt * lambda[r];
                    }
                    acc.add(&at, z, &w);
                    // λ ← λ + (∂f̂/∂z)ᵀ w
                    for (c, comp) in comps.iter().enumerate() {
                        let h = at.h[c];
                        let dot: f64 = (0..d).map(|r| (at.y[c * d + r] - at.f[r]) * w[r]).sum();
                        for q in 0..d {
                            lambda[q] +=
                                h * (0..d).map(|r| comp.a[r * d + q] * w[r]).sum::<f64>() - h * dot * at.u[c * d + q];
                        }
                    }
                }
                let grad = pack_gradient(&self.layout, &comps, &priors, &acc.g_a, &acc.g_mu, &acc.g_l, &[], &acc.g_c);
                (cost, grad)
            })
            .collect();
        let mut grad = vec![0.0; if with_gradient { self.layout.len() } else { 0 }];
        let mut cost = 0.0;
        for (c, g) in parts {
            cost += c;
            grad.iter_mut().zip(&g).for_each(|(a, b)| *a += b);
        }
        (cost, grad)
    }

    /// `BᵀB(ẑ − z)` and `|B(ẑ − z)|²`.
    fn error(&self, rolled: &[f64], demo: &[f64]) -> (Vec<f64>, f64) {
        let d = rolled.len();
        let e: Vec<f64> =
            (0..d).map(|r| (0..d).map(|q| self.back[r * d + q] * (rolled[q] - demo[q])).sum::<f64>()).collect();
        let bte = (0..d).map(|q| (0..d).map(|r| self.back[r * d + q] * e[r]).sum::<f64>()).collect();
        (bte, e.iter().map(|v| v * v).sum())
    }

    /// J and ∂J/∂θ, counted, remembered when best so far; an error past the evaluation cap
    /// (it ends L-BFGS, whose best point is kept). A step so long that the mixture
    /// degenerates (J not finite) costs [`DEGENERATE_COST`] so that the line search comes back.
    fn checked(&self, theta: &[f64], with_gradient: bool) -> std::result::Result<(f64, Vec<f64>), argmin::core::Error> {
        {
            let mut n = self.evaluations.lock().map_err(|_| argmin::core::Error::msg("poisoned counter"))?;
            *n += 1;
            if *n > self.max_evaluations {
                return Err(argmin::core::Error::msg("evaluation budget spent"));
            }
        }
        let (cost, grad) = self.cost_grad(theta, with_gradient);
        if !cost.is_finite() || grad.iter().any(|g| !g.is_finite()) {
            return Ok((DEGENERATE_COST, vec![0.0; grad.len()]));
        }
        if let Ok(mut best) = self.best.lock() {
            if best.as_ref().is_none_or(|(b, _)| cost < *b) {
                *best = Some((cost, theta.to_vec()));
            }
        }
        Ok((cost, grad))
    }
}

impl CostFunction for ReproductionProblem {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, p: &Vec<f64>) -> std::result::Result<f64, argmin::core::Error> {
        Ok(self.checked(p, false)?.0)
    }
}

impl Gradient for ReproductionProblem {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;
    fn gradient(&self, p: &Vec<f64>) -> std::result::Result<Vec<f64>, argmin::core::Error> {
        Ok(self.checked(p, true)?.1)
    }
}

/// Refines the SEDS mixture `fit` (over `[z; ż]`, attractor at the origin, as
/// [`crate::learn::seds::fit::SedsFit::gmm`]) on the reproduction error of `demos`, whose
/// attractor is `attractor`, in the coordinates of `metric`.
///
/// With `held_out`, the reproduction error of those demos (not trained on) is recorded for
/// the best point after every iteration ([`Refined::held_out_curve`]), for early stopping.
pub fn refine_on_reproduction(
    fit: &Gmm,
    demos: &DemoSet,
    attractor: &DVector<f64>,
    metric: &LyapunovMetric,
    settings: &ReproductionSettings,
    held_out: Option<&DemoSet>,
) -> Result<Refined> {
    let d = demos.dim;
    if fit.dim() != 2 * d || metric.dim() != d || attractor.len() != d {
        return Err(CdsError::Dimension { what: "SEDS mixture to refine".into(), expected: 2 * d, got: fit.dim() });
    }
    // the fit's normalisation: the stride's samples to unit RMS
    let (x, v) = demos.training_data(attractor, settings.stride);
    let (xz, vz) = (metric.to_metric_coordinates(&x), metric.to_metric_coordinates(&v));
    let n = xz.ncols().max(1) as f64;
    let (sx, sv) = ((xz.norm_squared() / n).sqrt(), (vz.norm_squared() / n).sqrt());
    if !(sx > 0.0 && sv > 0.0) {
        return Err(CdsError::InvalidArgument {
            name: "demonstrations".into(),
            reason: "all positions or all velocities are zero".into(),
        });
    }
    // the fit's margin ε was on A scaled by sx/sv; A itself has units 1/s
    let margin = settings.epsilon * sv / sx;
    let layout = Layout { d, k: fit.n_components(), with_q: false };
    let (theta0, residuals) = encode(fit, &layout, sx, margin)?;

    let back = metric.from_metric_coordinates()? * sx;
    let problem_of = |demos: &DemoSet| ReproductionProblem {
        layout,
        margin,
        tracks: tracks(demos, attractor, metric, sx),
        back: back.transpose().as_slice().to_vec(),
        scale: 1.0,
        velocity_scale: 0.0,
        best: Arc::new(Mutex::new(None)),
        evaluations: Arc::new(Mutex::new(0)),
        max_evaluations: 10 * settings.max_iter + 20,
    };
    let mut problem = problem_of(demos);
    let initial_cost = problem.cost_grad(&theta0, false).0;
    problem.scale = 0.0;
    problem.velocity_scale = 1.0;
    let initial_velocity_cost = problem.cost_grad(&theta0, false).0;
    if !(initial_cost.is_finite() && initial_cost > 0.0 && initial_velocity_cost.is_finite()) {
        return Err(CdsError::Optimisation(format!("reproduction error {initial_cost} at the fitted model")));
    }
    problem.scale = 1.0 / initial_cost;
    problem.velocity_scale = settings.velocity_weight / initial_velocity_cost.max(f64::MIN_POSITIVE);
    let solver = LBFGS::new(MoreThuenteLineSearch::new(), 7)
        .with_tolerance_grad(1e-10)
        .and_then(|s| s.with_tolerance_cost(1e-12))
        .map_err(|e| CdsError::Optimisation(e.to_string()))?;
    let (best, evaluations) = (Arc::clone(&problem.best), Arc::clone(&problem.evaluations));
    let curve = Arc::new(Mutex::new(Vec::new()));
    let observer = held_out.map(|held| {
        let problem = problem_of(held);
        let at_fit = problem.cost_grad(&theta0, false).0;
        if let Ok(mut c) = curve.lock() {
            c.push(at_fit);
        }
        HeldOutCurve { problem, best: Arc::clone(&best), curve: Arc::clone(&curve) }
    });
    let mut run = Executor::new(problem, solver).configure(|s| s.param(theta0.clone()).max_iters(settings.max_iter));
    if let Some(observer) = observer {
        run = run.add_observer(observer, ObserverMode::Always);
    }
    // a line search that cannot progress ends the run with an error: the best point stays
    let _ = run.run();
    let held_out_curve = curve.lock().map(|c| c.clone()).unwrap_or_default();
    let best = best.lock().ok().and_then(|b| b.clone());
    let evaluations = evaluations.lock().map(|n| *n).unwrap_or(0);
    let start_cost = 1.0 + settings.velocity_weight;
    let (final_cost, theta) = match best {
        Some((c, t)) if c < start_cost => (c, t),
        _ => (start_cost, theta0),
    };
    let gmm = decode_mixture(&layout, &theta, margin, sx, &residuals)?;
    check_dynamics_stability(&gmm, &LyapunovMetric::euclidean(d), "SEDS model refined on its reproduction")?;
    Ok(Refined { gmm, initial_cost: start_cost, final_cost, evaluations, held_out_curve })
}

/// Each demonstration relative to `attractor` in the normalised metric coordinates.
fn tracks(demos: &DemoSet, attractor: &DVector<f64>, metric: &LyapunovMetric, sx: f64) -> Vec<Track> {
    let d = demos.dim;
    demos
        .demos
        .iter()
        .enumerate()
        .map(|(m, demo)| {
            let len = demo.len();
            let rel = DMatrix::from_fn(d, len, |r, i| demo.x[i * d + r] - attractor[r]);
            let z = metric.to_metric_coordinates(&rel) / sx;
            let v =
                metric.to_metric_coordinates(&DMatrix::from_row_slice(len, d, &demos.velocities(m)).transpose()) / sx;
            Track {
                dt: (demo.t[len - 1] - demo.t[0]) / (len - 1) as f64,
                z: z.as_slice().to_vec(),
                v: v.as_slice().to_vec(),
            }
        })
        .collect()
}

/// Records the held-out reproduction error of the best point after every iteration.
struct HeldOutCurve {
    problem: ReproductionProblem,
    best: SharedBest,
    curve: Arc<Mutex<Vec<f64>>>,
}

impl<I: argmin::core::State> Observe<I> for HeldOutCurve {
    fn observe_iter(&mut self, _state: &I, _kv: &KV) -> std::result::Result<(), argmin::core::Error> {
        let theta = self.best.lock().ok().and_then(|b| b.as_ref().map(|(_, t)| t.clone()));
        if let (Some(theta), Ok(mut curve)) = (theta, self.curve.lock()) {
            curve.push(self.problem.cost_grad(&theta, false).0);
        }
        Ok(())
    }
}

/// Symmetric `m` with its eigenvalues raised to `floor`.
fn floored(m: &DMatrix<f64>, floor: f64) -> DMatrix<f64> {
    let sym = (m + m.transpose()) * 0.5;
    let eig = sym.symmetric_eigen();
    let vals = DVector::from_iterator(m.nrows(), eig.eigenvalues.iter().map(|l| l.max(floor)));
    let out = &eig.eigenvectors * DMatrix::from_diagonal(&vals) * eig.eigenvectors.transpose();
    (&out + out.transpose()) * 0.5
}

/// Row-major lower Cholesky factor of the SPD `m`.
fn lower_factor(m: &DMatrix<f64>, what: &str, component: usize) -> Result<Vec<f64>> {
    let d = m.nrows();
    let row_major: Vec<f64> = (0..d * d).map(|i| m[(i / d, i % d)]).collect();
    cholesky(&row_major, d).ok_or_else(|| CdsError::SingularCovariance {
        what: what.into(),
        component,
        reason: "Cholesky failed".into(),
    })
}

/// θ of the fitted mixture (positions scaled by `1/sx`) and each component's residual
/// covariance `Qᵏ = Σ_żż − AΣ_zzAᵀ` (kept as is: the regression does not depend on it).
fn encode(fit: &Gmm, layout: &Layout, sx: f64, margin: f64) -> Result<(Vec<f64>, Vec<DMatrix<f64>>)> {
    let d = layout.d;
    let mut theta = vec![0.0; layout.len()];
    let mut residuals = Vec::with_capacity(layout.k);
    for c in 0..layout.k {
        let s = &fit.covariances[c];
        let sxx = s.view((0, 0), (d, d)).into_owned();
        let svx = s.view((d, 0), (d, d)).into_owned();
        let svv = s.view((d, d), (d, d)).into_owned();
        let a = sxx
            .clone()
            .cholesky()
            .ok_or_else(|| CdsError::SingularCovariance {
                what: "SEDS mixture to refine: Σ_zz".into(),
                component: c,
                reason: "Cholesky failed".into(),
            })?
            .solve(&svx.transpose())
            .transpose();
        residuals.push(floored(&(&svv - &a * &sxx * a.transpose()), 1e-12 * svv.trace().max(f64::MIN_POSITIVE)));
        let mut o = layout.offset(c);
        theta[o] = fit.priors[c].max(1e-300).ln();
        o += 1;
        for j in 0..d {
            theta[o + j] = fit.means[c][j] / sx;
        }
        o += d;
        let llt = floored(&(&sxx / (sx * sx) - DMatrix::identity(d, d) * SIGMA_FLOOR), 0.1 * SIGMA_FLOOR);
        write_tri(&lower_factor(&llt, "SEDS mixture to refine: Σ_zz − δI", c)?, d, true, &mut theta[o..]);
        o += layout.n_tri();
        // A = −(PPᵀ + margin·I) + (S − Sᵀ)
        let ppt = floored(&(-(&a + a.transpose()) * 0.5 - DMatrix::identity(d, d) * margin), 1e-12);
        write_tri(&lower_factor(&ppt, "SEDS mixture to refine: −sym(A) − εI", c)?, d, false, &mut theta[o..]);
        o += layout.n_tri();
        for i in 0..d {
            for j in (i + 1)..d {
                theta[o] = 0.5 * (a[(i, j)] - a[(j, i)]);
                o += 1;
            }
        }
    }
    Ok((theta, residuals))
}

/// The mixture over `[z; ż]` of θ: `μ_ż = Aμ_z`, `Σ_żz = AΣ_zz`, `Σ_żż = AΣ_zzAᵀ + Q`.
fn decode_mixture(layout: &Layout, theta: &[f64], margin: f64, sx: f64, residuals: &[DMatrix<f64>]) -> Result<Gmm> {
    let d = layout.d;
    let comps = decode(layout, theta, margin);
    let (means, covariances) = comps
        .iter()
        .zip(residuals)
        .map(|(c, q)| {
            let a = DMatrix::from_row_slice(d, d, &c.a);
            let sxx = DMatrix::from_row_slice(d, d, &c.sigma) * (sx * sx);
            joint_gaussian(&a, &sxx, &(DVector::from_row_slice(&c.mu) * sx), q)
        })
        .unzip();
    Gmm::new(priors(&comps), means, covariances, "SEDS model refined on its reproduction")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ds::gmr::Gmr;

    /// A two-component mixture over `[z; ż]` with stable, rotating Aᵏ.
    fn mixture() -> Gmm {
        let comp = |mu: [f64; 2], a: [f64; 4], s: [f64; 3]| {
            let a = DMatrix::from_row_slice(2, 2, &a);
            let sxx = DMatrix::from_row_slice(2, 2, &[s[0], s[1], s[1], s[2]]);
            joint_gaussian(&a, &sxx, &DVector::from_row_slice(&mu), &(DMatrix::identity(2, 2) * 0.3))
        };
        let (m1, c1) = comp([3.0, 1.0], [-1.0, 2.0, -2.5, -0.8], [2.0, 0.3, 1.0]);
        let (m2, c2) = comp([-1.0, 2.0], [-0.6, -1.0, 0.7, -1.5], [1.5, -0.2, 0.8]);
        Gmm::new(vec![0.4, 0.6], vec![m1, m2], vec![c1, c2], "test mixture").unwrap()
    }

    /// Three spiralling demonstrations around the origin.
    fn demos() -> DemoSet {
        let demos = [[4.0, 1.0], [-2.0, 3.5], [1.0, -4.0]]
            .iter()
            .map(|s| {
                let (mut x, mut t) = (s.to_vec(), Vec::new());
                let mut pts = Vec::new();
                for i in 0..120 {
                    t.push(i as f64 * 0.02);
                    pts.extend_from_slice(&x);
                    let (a, b) = (x[0], x[1]);
                    x = vec![a + 0.02 * (-0.7 * a + 2.0 * b), b + 0.02 * (-2.0 * a - 0.7 * b + 0.3 * a * a / 4.0)];
                }
                crate::data::demonstration::trajectory::Demo { t, x: pts }
            })
            .collect();
        DemoSet::new(2, demos, "spirals").unwrap()
    }

    fn problem(metric: &LyapunovMetric) -> ReproductionProblem {
        let tracks = demos()
            .demos
            .iter()
            .map(|dm| {
                let rel = DMatrix::from_row_slice(dm.len(), 2, &dm.x).transpose();
                let z = metric.to_metric_coordinates(&rel) / 2.0;
                let v = z.as_slice().iter().enumerate().map(|(i, x)| -0.8 * x + 0.1 * (i as f64).sin()).collect();
                Track { dt: 0.02, z: z.as_slice().to_vec(), v }
            })
            .collect();
        ReproductionProblem {
            layout: Layout { d: 2, k: 2, with_q: false },
            margin: 0.05,
            tracks,
            back: vec![1.3, 0.0, -0.4, 0.8],
            scale: 0.7,
            velocity_scale: 0.4,
            best: Arc::new(Mutex::new(None)),
            evaluations: Arc::new(Mutex::new(0)),
            max_evaluations: u64::MAX,
        }
    }

    #[test]
    fn the_adjoint_gradient_is_the_finite_difference_one() {
        let p =
            problem(&LyapunovMetric::from_matrix(&DMatrix::from_row_slice(2, 2, &[2.0, 0.3, 0.3, 0.6]), "P").unwrap());
        let (_, theta0) = (0, encode(&mixture(), &p.layout, 2.0, p.margin).unwrap().0);
        // away from the encoded point too, where no term vanishes
        let theta: Vec<f64> = theta0.iter().enumerate().map(|(i, t)| t + 0.05 * ((i as f64) * 1.3).sin()).collect();
        let (cost, grad) = p.cost_grad(&theta, true);
        assert!(cost.is_finite() && cost > 0.0);
        assert_eq!(p.cost_grad(&theta, false).0, cost);
        for i in 0..theta.len() {
            let h = 1e-6 * theta[i].abs().max(1.0);
            let (mut up, mut down) = (theta.clone(), theta.clone());
            up[i] += h;
            down[i] -= h;
            let fd = (p.cost_grad(&up, false).0 - p.cost_grad(&down, false).0) / (2.0 * h);
            assert!((fd - grad[i]).abs() <= 1e-5 * fd.abs().max(1e-3), "θ[{i}]: adjoint {} vs {fd}", grad[i]);
        }
    }

    /// The early-stopping curve is the held-out demos' squared reproduction RMSE: at the
    /// fitted model first, at the refined model last.
    #[test]
    fn the_held_out_curve_runs_from_the_fitted_to_the_refined_models_reproduction() {
        use crate::ds::dynamics::DynamicsModel;
        use crate::learn::evaluate::score_reproduction;
        let all = demos();
        let (train, held) = (all.subset(&[0, 1]), all.subset(&[2]));
        let zero = DVector::zeros(2);
        let settings = ReproductionSettings { max_iter: 15, stride: 5, epsilon: 1e-6, velocity_weight: 0.0 };
        let fit = mixture();
        let metric = LyapunovMetric::euclidean(2);
        let refined = refine_on_reproduction(&fit, &train, &zero, &metric, &settings, Some(&held)).unwrap();
        let curve = &refined.held_out_curve;
        assert!(curve.len() >= 2 && curve.len() <= 16, "{} points", curve.len());
        let rmse = |gmm: &Gmm| {
            let model = DynamicsModel::new(gmm.clone(), zero.clone(), "test").unwrap();
            score_reproduction(&model, &held, usize::MAX).unwrap().rmse
        };
        let (first, last) = (rmse(&fit), rmse(&refined.gmm));
        assert!((curve[0] - first * first).abs() < 1e-9 * first * first, "{} vs {}", curve[0], first * first);
        let end = curve[curve.len() - 1];
        assert!((end - last * last).abs() < 1e-9 * last * last, "{end} vs {}", last * last);
        assert!(refined.final_cost < refined.initial_cost, "the training demos' error fell");
    }

    #[test]
    fn encoding_then_decoding_gives_the_same_regression() {
        let fit = mixture();
        let layout = Layout { d: 2, k: 2, with_q: false };
        let (sx, margin) = (1.7, 0.05);
        let (theta, residuals) = encode(&fit, &layout, sx, margin).unwrap();
        let back = decode_mixture(&layout, &theta, margin, sx, &residuals).unwrap();
        let (a, b) = (Gmr::new(&fit, &[0, 1], &[2, 3]).unwrap(), Gmr::new(&back, &[0, 1], &[2, 3]).unwrap());
        for p in [[0.5, -1.0], [3.0, 2.0], [-2.0, 0.1], [10.0, -4.0]] {
            let (va, vb) = (a.predict_checked(&p).unwrap(), b.predict_checked(&p).unwrap());
            assert!((&va - &vb).norm() < 1e-9 * va.norm().max(1.0), "{va} vs {vb} at {p:?}");
        }
        assert!(fit.covariances.iter().zip(&back.covariances).all(|(x, y)| (x - y).amax() < 1e-9));
    }
}
