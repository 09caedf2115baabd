//! Stable Estimator of Dynamical Systems (Khansari-Zadeh & Billard 2011), used by
//! seed 002 §3.1 to learn the eye, arm and hand dynamics.
//!
//! The GMM over `[ξ; ξ̇]` is started from an EM fit (as in the original SEDS),
//! projected onto the stable set, and refined by L-BFGS (argmin) on the
//! likelihood or MSE objective with analytic gradients. The stability
//! conditions hold by construction ([`crate::learn::seds::params`]) and are checked
//! again on the result ([`crate::ds::stability`]).

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::rc::Rc;

use argmin::core::observers::{Observe, ObserverMode};
use argmin::core::{Executor, State, KV};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::quasinewton::LBFGS;
use nalgebra::{DMatrix, DVector};

use crate::ds::error::{CdsError, Result};
use crate::ds::gmm::{check_data, Gmm};
use crate::ds::lyapunov::LyapunovMetric;
use crate::ds::stability::{check_dynamics_stability, StabilityMargin};
use crate::learn::gmm::em::{fit_em, EmConfig};
use crate::learn::seds::objective::{BestPoint, Objective, SedsProblem};
use crate::learn::seds::params::{decode, joint_gaussian, priors, write_tri, Layout, SIGMA_FLOOR};

/// Settings of one SEDS fit.
#[derive(Debug, Clone)]
pub struct SedsConfig {
    pub k: usize,
    pub objective: Objective,
    pub max_iter: u64,
    /// Stability margin ε in the normalised coordinates (positions and velocities
    /// scaled to unit RMS): `A + Aᵀ ≼ −2εI`. Stability alone allows contraction
    /// so slow that starts far from the demonstrations take hundreds of demo
    /// durations to arrive; on LASA ε = 1e-3 left up to a third of random starts
    /// short of the attractor after 30 durations, ε = 0.03 none.
    pub epsilon: f64,
    pub em: EmConfig,
}

impl Default for SedsConfig {
    fn default() -> Self {
        Self { k: 7, objective: Objective::Mse, max_iter: 500, epsilon: 0.03, em: EmConfig::default() }
    }
}

/// Result of [`fit_seds`]: a stable GMM over `[ξ; ξ̇]`, attractor at ξ = 0.
#[derive(Debug, Clone)]
pub struct SedsFit {
    pub gmm: Gmm,
    pub margin: StabilityMargin,
    /// Objective value (normalised units, including the size penalty) before and after optimisation.
    pub initial_cost: f64,
    pub final_cost: f64,
    pub iterations: u64,
    /// What stopped the optimiser.
    pub termination: String,
}

/// Fits a SEDS model to positions `x` and velocities `v` (both d×N), expressed
/// relative to the attractor (the attractor is the origin).
pub fn fit_seds(x: &DMatrix<f64>, v: &DMatrix<f64>, cfg: &SedsConfig) -> Result<SedsFit> {
    let mut one = fit_seds_at(x, v, cfg, &[cfg.max_iter])?;
    one.pop().unwrap_or_else(|| Err(CdsError::Optimisation("no iteration budget".into())))
}

/// [`fit_seds`] read at several iteration budgets of one optimisation (`cfg.max_iter` is
/// ignored): the budgets of a grid search are nested, so the run to the largest passes
/// through every smaller one, and a budget's model is the best point seen by then. One
/// result per budget, in the order given (a budget the optimiser did not reach gets its
/// final point).
pub fn fit_seds_at(
    x: &DMatrix<f64>,
    v: &DMatrix<f64>,
    cfg: &SedsConfig,
    budgets: &[u64],
) -> Result<Vec<Result<SedsFit>>> {
    let d = x.nrows();
    check_data(x, d, "SEDS positions")?;
    check_data(v, d, "SEDS velocities")?;
    if v.ncols() != x.ncols() {
        return Err(CdsError::Dimension {
            what: "SEDS velocities: number of points".into(),
            expected: x.ncols(),
            got: v.ncols(),
        });
    }
    let n = x.ncols();
    let sx = (x.norm_squared() / n as f64).sqrt();
    let sv = (v.norm_squared() / n as f64).sqrt();
    if !(sx > 0.0 && sv > 0.0) {
        return Err(CdsError::InvalidArgument {
            name: "demonstrations".into(),
            reason: "all positions or all velocities are zero".into(),
        });
    }
    let xs = x / sx;
    let vs = v / sv;
    let mut joint = DMatrix::zeros(2 * d, n);
    joint.view_mut((0, 0), (d, n)).copy_from(&xs);
    joint.view_mut((d, 0), (d, n)).copy_from(&vs);
    let em = fit_em(&joint, &EmConfig { k: cfg.k, ..cfg.em.clone() })?;

    let layout = Layout { d, k: cfg.k, with_q: cfg.objective == Objective::Likelihood };
    // MSE starts from the b = 0 least-squares A; the likelihood from EM's own A
    // (the LS start reaches higher likelihoods with worse regressions).
    let a_init = match cfg.objective {
        Objective::Mse => Some(responsibility_weighted_a(&em.gmm, &xs, &vs)?),
        Objective::Likelihood => None,
    };
    let theta0 = initial_parameters(&em.gmm, a_init.as_deref(), &layout, cfg.epsilon)?;
    // Column-major d×N storage is already point-major.
    let point_major = |m: &DMatrix<f64>| -> Vec<f64> { m.as_slice().to_vec() };
    let mut problem = SedsProblem::new(layout, cfg.epsilon, cfg.objective, point_major(&xs), point_major(&vs));
    let max_iter = budgets.iter().copied().max().unwrap_or(cfg.max_iter);
    problem.max_evaluations = 20 * max_iter + 100;
    let initial_cost = problem.cost_grad(&theta0).0;
    if !initial_cost.is_finite() {
        return Err(CdsError::Optimisation("objective is not finite at the EM initial guess".into()));
    }
    let solver = LBFGS::new(MoreThuenteLineSearch::new(), 10)
        .with_tolerance_grad(1e-9)
        .and_then(|s| s.with_tolerance_cost(1e-12))
        .map_err(|e| CdsError::Optimisation(e.to_string()))?;
    let assembly = problem.fresh_copy();
    let best_seen = problem.best_handle();
    let snapshots = Rc::new(RefCell::new(BTreeMap::new()));
    let observer =
        BudgetSnapshots { budgets: budgets.to_vec(), best: problem.best_handle(), taken: Rc::clone(&snapshots) };
    let run = Executor::new(problem, solver)
        .configure(|s| s.param(theta0.clone()).max_iters(max_iter))
        .add_observer(observer, ObserverMode::Always)
        .run();
    let (iterations, termination) = match &run {
        Ok(res) => (res.state().get_iter(), format!("{:?}", res.state().get_termination_status())),
        // A line search that cannot progress ends the run with an error; keep the best point.
        Err(e) => (0, format!("stopped: {e}")),
    };
    let last = best_seen.borrow().clone().unwrap_or((initial_cost, theta0.clone()));
    let taken = snapshots.borrow();
    Ok(budgets
        .iter()
        .map(|budget| {
            let ((final_cost, theta), iterations) = match taken.get(budget) {
                Some(point) => (point.clone(), *budget),
                None => (last.clone(), iterations.min(*budget)),
            };
            if !(final_cost <= initial_cost) {
                return Err(CdsError::Optimisation(format!("cost increased from {initial_cost} to {final_cost}")));
            }
            let gmm = assemble_gmm(&assembly, &theta, sx, sv)?;
            let margin = check_dynamics_stability(&gmm, &LyapunovMetric::euclidean(d), "fitted SEDS model")?;
            Ok(SedsFit { gmm, margin, initial_cost, final_cost, iterations, termination: termination.clone() })
        })
        .collect())
}

/// Keeps the best point seen when the optimiser completes each budget's iteration.
struct BudgetSnapshots {
    budgets: Vec<u64>,
    best: BestPoint,
    taken: Rc<RefCell<BTreeMap<u64, (f64, Vec<f64>)>>>,
}

impl<I: State> Observe<I> for BudgetSnapshots {
    fn observe_iter(&mut self, state: &I, _kv: &KV) -> std::result::Result<(), argmin::core::Error> {
        // called before the iteration counter moves on: `get_iter() + 1` iterations are done
        let done = state.get_iter() + 1;
        if self.budgets.contains(&done) {
            if let Some(point) = self.best.borrow().clone() {
                self.taken.borrow_mut().insert(done, point);
            }
        }
        Ok(())
    }
}

/// Initial `Aᵏ` honouring `bᵏ = 0`: the least-squares fit of `ξ̇ ≈ Aᵏ ξ` with the
/// EM responsibilities of the position marginal as weights,
/// `Aᵏ = (Σₙ hᵏₙ ξ̇ₙ ξₙᵀ)(Σₙ hᵏₙ ξₙ ξₙᵀ + λI)⁻¹`. (EM's own `Σ_ξ̇ξ Σ_ξξ⁻¹` comes with an
/// offset `bᵏ ≠ 0` and is a poor start once the offset is removed.)
fn responsibility_weighted_a(em: &Gmm, x: &DMatrix<f64>, v: &DMatrix<f64>) -> Result<Vec<DMatrix<f64>>> {
    let d = x.nrows();
    let gmr = crate::ds::gmr::Gmr::new(em, &(0..d).collect::<Vec<_>>(), &(d..2 * d).collect::<Vec<_>>())?;
    let k = em.n_components();
    let mut vx = vec![DMatrix::<f64>::zeros(d, d); k];
    let mut xx = vec![DMatrix::<f64>::zeros(d, d); k];
    for i in 0..x.ncols() {
        let xi = x.column(i);
        let vi = v.column(i);
        let h = gmr.responsibilities(xi.as_slice());
        for c in 0..k {
            vx[c] += vi * xi.transpose() * h[c];
            xx[c] += xi * xi.transpose() * h[c];
        }
    }
    Ok((0..k)
        .map(|c| {
            let reg = &xx[c] + DMatrix::identity(d, d) * (1e-6 + 1e-3 * xx[c].trace() / d as f64);
            match reg.clone().cholesky() {
                Some(ch) => ch.solve(&vx[c].transpose()).transpose(),
                None => -DMatrix::identity(d, d),
            }
        })
        .collect())
}

/// Parameters from an EM fit of the joint (normalised) data with the initial
/// `Aᵏ` (`a_init`, or EM's `Σ_ξ̇ξ Σ_ξξ⁻¹` when `None`) projected onto the stable set: the eigenvalues of its symmetric part are
/// clipped to ≤ −2ε.
fn initial_parameters(em: &Gmm, a_init: Option<&[DMatrix<f64>]>, layout: &Layout, epsilon: f64) -> Result<Vec<f64>> {
    let d = layout.d;
    let mut theta = vec![0.0; layout.len()];
    for c in 0..layout.k {
        let mut o = layout.offset(c);
        theta[o] = em.priors[c].max(1e-12).ln();
        o += 1;
        let mu = &em.means[c];
        theta[o..o + d].copy_from_slice(mu.rows(0, d).as_slice());
        o += d;
        let s = &em.covariances[c];
        let sxx = s.view((0, 0), (d, d)).into_owned();
        let svx = s.view((d, 0), (d, d)).into_owned();
        let svv = s.view((d, d), (d, d)).into_owned();
        let chol_xx = sxx.clone().cholesky().ok_or_else(|| CdsError::SingularCovariance {
            what: "SEDS initial guess Σ_ξξ".into(),
            component: c,
            reason: "Cholesky failed".into(),
        })?;
        let a_em = chol_xx.solve(&svx.transpose()).transpose();
        let a0 = a_init.map_or(&a_em, |a| &a[c]);
        // L Lᵀ = Σ_ξξ − δI, eigenvalues clipped so that the factor exists.
        let eig = (&sxx - DMatrix::identity(d, d) * SIGMA_FLOOR).symmetric_eigen();
        let vals = DVector::from_iterator(d, eig.eigenvalues.iter().map(|l| l.max(0.1 * SIGMA_FLOOR)));
        let llt = &eig.eigenvectors * DMatrix::from_diagonal(&vals) * eig.eigenvectors.transpose();
        let lxx = ((&llt + llt.transpose()) * 0.5).cholesky().ok_or_else(|| CdsError::SingularCovariance {
            what: "SEDS initial guess Σ_ξξ − δI".into(),
            component: c,
            reason: "Cholesky failed".into(),
        })?;
        write_tri(lxx.l().transpose().as_slice(), d, true, &mut theta[o..]);
        o += layout.n_tri();
        let sym = (a0 + a0.transpose()) * 0.5;
        let eig = sym.clone().symmetric_eigen();
        let clipped = DVector::from_iterator(d, eig.eigenvalues.iter().map(|l| l.min(-2.0 * epsilon)));
        let neg_sym = -(&eig.eigenvectors * DMatrix::from_diagonal(&clipped) * eig.eigenvectors.transpose());
        let ppt = (&neg_sym + neg_sym.transpose()) * 0.5 - DMatrix::identity(d, d) * epsilon;
        let p = ppt
            .cholesky()
            .ok_or_else(|| CdsError::Optimisation(format!("projection of A for component {c} failed")))?;
        write_tri(p.l().transpose().as_slice(), d, false, &mut theta[o..]);
        o += layout.n_tri();
        for i in 0..d {
            for j in (i + 1)..d {
                theta[o] = 0.5 * (a0[(i, j)] - a0[(j, i)]);
                o += 1;
            }
        }
        if layout.with_q {
            let a = a_em; // Q from the EM fit with the unprojected A, regularised.
            let q = &svv - &a * &sxx * a.transpose();
            let q = (&q + q.transpose()) * 0.5;
            let eig = q.symmetric_eigen();
            let floor = 1e-3 * svv.trace() / d as f64;
            let vals = DVector::from_iterator(d, eig.eigenvalues.iter().map(|l| l.max(floor)));
            let q = &eig.eigenvectors * DMatrix::from_diagonal(&vals) * eig.eigenvectors.transpose();
            let rq = ((&q + q.transpose()) * 0.5).cholesky().ok_or_else(|| CdsError::SingularCovariance {
                what: "SEDS initial guess Q".into(),
                component: c,
                reason: "Cholesky failed".into(),
            })?;
            write_tri(rq.l().transpose().as_slice(), d, true, &mut theta[o..]);
        }
    }
    Ok(theta)
}

/// Joint GMM over `[ξ; ξ̇]` in the original units from the optimised parameters.
/// `Σ_ξ̇ξ = AΣ_ξξ`, `μ_ξ̇ = Aμ_ξ`, `Σ_ξ̇ξ̇ = AΣ_ξξAᵀ + Q`; for the MSE objective Q is
/// the responsibility-weighted residual covariance of the training data.
fn assemble_gmm(problem: &SedsProblem, theta: &[f64], sx: f64, sv: f64) -> Result<Gmm> {
    let lay = problem.layout;
    let d = lay.d;
    let comps = decode(&lay, theta, problem.epsilon);
    let priors = priors(&comps);
    let mse_q = if lay.with_q { None } else { Some(residual_covariances(problem, theta, &priors)?) };
    let mut means = Vec::new();
    let mut covs = Vec::new();
    for (c, comp) in comps.iter().enumerate() {
        let a_n = DMatrix::from_row_slice(d, d, &comp.a);
        let sxx = DMatrix::from_row_slice(d, d, &comp.sigma) * (sx * sx);
        let a = &a_n * (sv / sx);
        let mu_x = DVector::from_row_slice(&comp.mu) * sx;
        let q = match &mse_q {
            Some(qs) => qs[c].clone() * (sv * sv),
            None => {
                let r = DMatrix::from_row_slice(d, d, &comp.r);
                (&r * r.transpose() + DMatrix::identity(d, d) * 1e-6) * (sv * sv)
            }
        };
        let (mean, cov) = joint_gaussian(&a, &sxx, &mu_x, &q);
        means.push(mean);
        covs.push(cov);
    }
    Gmm::new(priors, means, covs, "fitted SEDS model")
}

/// `Qᵏ = Σₙ hᵏₙ rᵏₙ rᵏₙᵀ / Σₙ hᵏₙ + δI` with `rᵏₙ = ξ̇ₙ − Aᵏ ξₙ` (normalised units).
fn residual_covariances(problem: &SedsProblem, theta: &[f64], priors: &[f64]) -> Result<Vec<DMatrix<f64>>> {
    let lay = problem.layout;
    let d = lay.d;
    let comps = decode(&lay, theta, problem.epsilon);
    let gmm = Gmm::new(
        priors.to_vec(),
        comps.iter().map(|c| DVector::from_row_slice(&c.mu)).collect(),
        comps
            .iter()
            .map(|c| {
                // Σ_ξξ = L Lᵀ + δI with its floor: the MSE objective leaves L free to
                // collapse (it scores velocities only), and L Lᵀ alone was then singular
                let s = DMatrix::from_row_slice(d, d, &c.sigma);
                (&s + s.transpose()) * 0.5
            })
            .collect(),
        "SEDS position marginal",
    )?;
    let marg = crate::ds::gmr::Gmr::new(
        &Gmm::new(
            gmm.priors.clone(),
            gmm.means
                .iter()
                .map(|m| DVector::from_iterator(2 * d, m.iter().copied().chain(std::iter::repeat_n(0.0, d))))
                .collect(),
            gmm.covariances
                .iter()
                .map(|s| {
                    let mut c = DMatrix::identity(2 * d, 2 * d);
                    c.view_mut((0, 0), (d, d)).copy_from(s);
                    c
                })
                .collect(),
            "SEDS position marginal",
        )?,
        &(0..d).collect::<Vec<_>>(),
        &(d..2 * d).collect::<Vec<_>>(),
    )?;
    let n = problem.n_points();
    let mut acc = vec![DMatrix::<f64>::zeros(d, d); lay.k];
    let mut wsum = vec![0.0; lay.k];
    for i in 0..n {
        let x = &problem.x[i * d..(i + 1) * d];
        let v = DVector::from_row_slice(&problem.v[i * d..(i + 1) * d]);
        let h = marg.responsibilities(x);
        for (c, comp) in comps.iter().enumerate() {
            let a = DMatrix::from_row_slice(d, d, &comp.a);
            let r = &v - a * DVector::from_row_slice(x);
            acc[c] += &r * r.transpose() * h[c];
            wsum[c] += h[c];
        }
    }
    Ok(acc.into_iter().zip(wsum).map(|(s, w)| s / w.max(1e-12) + DMatrix::identity(d, d) * 1e-4).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ds::gmr::Gmr;

    /// Demonstrations of a curved 2-D motion converging to the origin.
    fn curved_demos() -> (DMatrix<f64>, DMatrix<f64>) {
        let mut xs = Vec::new();
        let mut vs = Vec::new();
        for demo in 0..4 {
            let mut p = [-10.0 + demo as f64, 6.0 - demo as f64 * 0.5];
            let dt = 0.02;
            for _ in 0..300 {
                // A spiralling, non-symmetric (but stable) linear field plus a bend.
                let v = [-0.8 * p[0] - 2.0 * p[1] + 0.3 * p[1].abs(), 2.0 * p[0] - 0.8 * p[1]];
                xs.extend_from_slice(&p);
                vs.extend_from_slice(&v);
                p[0] += v[0] * dt;
                p[1] += v[1] * dt;
            }
        }
        let n = xs.len() / 2;
        (DMatrix::from_column_slice(2, n, &xs), DMatrix::from_column_slice(2, n, &vs))
    }

    #[test]
    fn a_budget_read_off_a_longer_run_is_the_run_with_that_budget() {
        let (x, v) = curved_demos();
        for objective in [Objective::Mse, Objective::Likelihood] {
            let cfg = SedsConfig { k: 3, objective, ..Default::default() };
            let read: Vec<SedsFit> =
                fit_seds_at(&x, &v, &cfg, &[5, 20, 60]).unwrap().into_iter().map(|f| f.unwrap()).collect();
            assert!(read[0].final_cost > read[2].final_cost, "{objective}: more iterations, lower cost");
            for (fit, budget) in read.iter().zip([5, 20, 60]) {
                let alone = fit_seds(&x, &v, &SedsConfig { max_iter: budget, ..cfg.clone() }).unwrap();
                assert_eq!(fit.final_cost, alone.final_cost, "{objective}, {budget} iterations");
                assert_eq!(fit.gmm.means, alone.gmm.means, "{objective}, {budget} iterations");
            }
        }
    }

    #[test]
    fn fit_is_stable_and_reduces_the_objective() {
        let (x, v) = curved_demos();
        for objective in [Objective::Mse, Objective::Likelihood] {
            let fit = fit_seds(&x, &v, &SedsConfig { k: 3, objective, max_iter: 150, ..Default::default() }).unwrap();
            assert!(fit.final_cost < fit.initial_cost, "{objective}: {} !< {}", fit.final_cost, fit.initial_cost);
            assert!(fit.margin.0 > 0.0);
            let gmr = Gmr::new(&fit.gmm, &[0, 1], &[2, 3]).unwrap();
            // The learned field reproduces the demonstrated velocities reasonably.
            let mut err = 0.0;
            let mut norm = 0.0;
            for i in (0..x.ncols()).step_by(7) {
                let f = gmr.predict_checked(x.column(i).as_slice()).unwrap();
                err += (f - v.column(i)).norm_squared();
                norm += v.column(i).norm_squared();
            }
            assert!((err / norm).sqrt() < 0.3, "{objective}: relative velocity error {}", (err / norm).sqrt());
            // Lyapunov V = |ξ|² decreases everywhere: ξᵀ f(ξ) < 0 on a far grid.
            for (a, b) in [(50.0, 0.0), (-30.0, 40.0), (0.1, -0.1), (-1e4, 3e3)] {
                let f = gmr.predict_checked(&[a, b]).unwrap();
                assert!(a * f[0] + b * f[1] < 0.0, "{objective}: not descending at ({a},{b})");
            }
        }
    }

    #[test]
    fn refuses_mismatched_or_empty_motion() {
        let (x, v) = curved_demos();
        let short = v.columns(0, 10).into_owned();
        assert!(matches!(fit_seds(&x, &short, &SedsConfig::default()), Err(CdsError::Dimension { .. })));
        let zeros = DMatrix::zeros(2, x.ncols());
        assert!(matches!(fit_seds(&x, &zeros, &SedsConfig::default()), Err(CdsError::InvalidArgument { .. })));
    }
}
#[cfg(test)]
mod assembly_tests {
    use super::*;
    use crate::ds::gmr::Gmr;

    #[test]
    fn assembled_gmm_reproduces_the_objective() {
        let d = 2;
        let layout = Layout { d, k: 3, with_q: false };
        let n = 50;
        let x: Vec<f64> = (0..n * d).map(|i| ((i as f64) * 0.731).sin() * 2.0).collect();
        let v: Vec<f64> = (0..n * d).map(|i| -((i as f64) * 0.377).cos()).collect();
        let theta: Vec<f64> = (0..layout.len()).map(|i| ((i as f64 + 0.5) * 1.17).sin() * 0.6).collect();
        let p = SedsProblem::new(layout, 1e-3, Objective::Mse, x.clone(), v.clone());
        let cost = p.cost_grad(&theta).0 - p.size_penalty(&theta);
        for (sx, sv) in [(1.0, 1.0), (3.0, 0.5)] {
            let gmm = assemble_gmm(&p, &theta, sx, sv).unwrap();
            let gmr = Gmr::new(&gmm, &[0, 1], &[2, 3]).unwrap();
            let mut c = 0.0;
            for i in 0..n {
                let xi = [x[2 * i] * sx, x[2 * i + 1] * sx];
                let f = gmr.predict_checked(&xi).unwrap();
                c += 0.5 * ((f[0] / sv - v[2 * i]).powi(2) + (f[1] / sv - v[2 * i + 1]).powi(2)) / n as f64;
            }
            assert!((c - cost).abs() < 1e-9 * cost, "sx={sx}: gmr cost {c} vs objective {cost}");
        }
    }
}
