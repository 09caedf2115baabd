//! Training pipelines: demonstrations → checked SEDS dynamics model, and
//! demonstrations of master and slave → EM coupling model (seed 002 §3.2.1).

use std::time::Instant;

use nalgebra::{DMatrix, DVector};

use crate::data::demonstration::trajectory::DemoSet;
use crate::ds::coupling::CouplingFn;
use crate::ds::dynamics::DynamicsModel;
use crate::ds::error::{CdsError, Result};
use crate::ds::gmm::Gmm;
use crate::ds::lyapunov::LyapunovMetric;
use crate::learn::gmm::em::{fit_em, EmConfig};
use crate::learn::lasa::warp::{fit_straightening, warp_demos, WarpSettings};
use crate::learn::seds::fit::{fit_seds_at, SedsConfig, SedsFit};
use crate::learn::seds::lyapunov::{estimate_metric, MetricConfig};
use crate::learn::seds::reproduction::{refine_on_reproduction, ReproductionSettings};

/// Which Lyapunov function the trained model is made stable under.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum LyapunovChoice {
    /// `V = |ξ|²`, SEDS as published.
    #[default]
    Euclidean,
    /// `V = ξᵀPξ` with P estimated from the demonstrations ([`crate::learn::seds::lyapunov`]).
    Estimated(MetricConfig),
}

/// Settings for [`train_dynamics`].
#[derive(Debug, Clone)]
pub struct DsTrainConfig {
    pub seds: SedsConfig,
    /// Keep every `stride`-th sample of each demo (SEDS users subsample; LASA: 10 → 100 points per demo).
    pub stride: usize,
    /// End points must lie within this fraction of the bounding-box diagonal of their mean.
    pub attractor_tolerance: f64,
    pub lyapunov: LyapunovChoice,
    /// Learn on the demonstrations straightened by a diffeomorphism fitted to them
    /// ([`crate::learn::lasa::warp`]; honoured by [`train_dynamics_selected`]).
    pub warp: Option<WarpSettings>,
}

impl Default for DsTrainConfig {
    fn default() -> Self {
        Self {
            seds: SedsConfig::default(),
            stride: 10,
            attractor_tolerance: 0.05,
            lyapunov: LyapunovChoice::Euclidean,
            warp: None,
        }
    }
}

/// A trained dynamics model with what is needed to describe it.
#[derive(Debug, Clone)]
pub struct TrainedDynamics {
    pub model: DynamicsModel,
    /// The SEDS fit, in the coordinates `z = Lᵀξ` of the model's Lyapunov function (ξ for
    /// P = I); `model` holds its mixture in ξ.
    pub fit: SedsFit,
    pub seconds: f64,
    pub n_train_points: usize,
    /// The L-BFGS iteration budget of the reproduction refinement ([`refine_dynamics`]) whose
    /// result `model` is (it may have converged sooner); None: SEDS's fit.
    pub refinement_iterations: Option<u64>,
}

/// Checks the demonstrations, shifts them to their common attractor and fits SEDS.
pub fn train_dynamics(demos: &DemoSet, cfg: &DsTrainConfig) -> Result<TrainedDynamics> {
    let mut one = train_dynamics_at(demos, cfg, &[cfg.seds.max_iter])?;
    one.pop().unwrap_or_else(|| Err(CdsError::Optimisation("no iteration budget".into())))
}

/// [`train_dynamics`] read at several iteration budgets of one optimisation
/// ([`fit_seds_at`]); `cfg.seds.max_iter` is ignored. The outer error is the data's, an
/// inner one a budget's model's.
pub fn train_dynamics_at(
    demos: &DemoSet,
    cfg: &DsTrainConfig,
    budgets: &[u64],
) -> Result<Vec<Result<TrainedDynamics>>> {
    let start = Instant::now();
    let attractor = demos.common_attractor(cfg.attractor_tolerance)?;
    let (x, v) = demos.training_data(&attractor, cfg.stride);
    let needed = cfg.seds.k * (2 * demos.dim + 1);
    if x.ncols() < needed {
        return Err(CdsError::TooFewPoints {
            what: demos.source.clone(),
            got: x.ncols(),
            needed,
            reason: format!("K·(2d+1) training points for K = {} after stride {}", cfg.seds.k, cfg.stride),
        });
    }
    let metric = match cfg.lyapunov {
        LyapunovChoice::Euclidean => LyapunovMetric::euclidean(demos.dim),
        LyapunovChoice::Estimated(m) => estimate_metric(&x, &v, &m).map_err(|e| e.in_file(&demos.source))?,
    };
    let (xz, vz) = (metric.to_metric_coordinates(&x), metric.to_metric_coordinates(&v));
    let fits = fit_seds_at(&xz, &vz, &cfg.seds, budgets).map_err(|e| e.in_file(&demos.source))?;
    let seconds = start.elapsed().as_secs_f64();
    Ok(fits
        .into_iter()
        .map(|fit| {
            let fit = fit.map_err(|e| e.in_file(&demos.source))?;
            let gmm = metric.mixture_from_metric_coordinates(&fit.gmm)?;
            let model = DynamicsModel::with_lyapunov(gmm, attractor.clone(), metric.clone(), "trained model")?;
            Ok(TrainedDynamics { model, fit, seconds, n_train_points: x.ncols(), refinement_iterations: None })
        })
        .collect())
}

/// SEDS candidates for [`train_dynamics_selected`]: each objective with each EM seed.
#[derive(Debug, Clone)]
pub struct CandidateGrid {
    pub objectives: Vec<crate::learn::seds::objective::Objective>,
    /// EM (k-means++) seeds of the starting fits.
    pub seeds: Vec<u64>,
    /// The chosen candidate refined on the reproduction error itself ([`refine_dynamics`]).
    pub refine: Option<Refinement>,
}

/// Early stopping holds out every n-th demonstration.
const HELD_OUT_EVERY: usize = 7;

/// Settings of [`refine_dynamics`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Refinement {
    /// L-BFGS iterations.
    pub iterations: u64,
    /// Weight of the velocity error beside the reproduction error
    /// ([`ReproductionSettings::velocity_weight`]).
    pub velocity_weight: f64,
    /// Stop early: refine first without every 7th demonstration (at least one), take the
    /// iteration count that reproduces those best, then refine on all for that many.
    pub early_stopping: bool,
}

/// A candidate of [`train_dynamics_selected`]: objective, EM seed, reproduction RMSE.
pub type Candidate = (crate::learn::seds::objective::Objective, u64, f64);

/// A SEDS model chosen among candidates (objective × starting fit) by the reproduction
/// RMSE of the training demonstrations, the measure of seed 002 §4.1: SEDS's objective is
/// non-convex and its two objectives (likelihood, MSE of the velocities) both differ from
/// the reproduction error, so one optimisation from one start lands in a basin that
/// reproduces some shapes 2–3× worse than another does. Returns the chosen model and
/// each candidate's (objective, seed, RMSE). With `cfg.warp` all of it happens on the
/// demonstrations straightened by a fitted diffeomorphism φ ([`crate::learn::lasa::warp`]), and
/// the model carries φ (the RMSEs are then those of the straightened demonstrations).
pub fn train_dynamics_selected(
    demos: &DemoSet,
    cfg: &DsTrainConfig,
    grid: &CandidateGrid,
) -> Result<(TrainedDynamics, Vec<Candidate>)> {
    let Some(warp) = &cfg.warp else { return select_and_refine(demos, cfg, grid) };
    let start = Instant::now();
    let attractor = demos.common_attractor(cfg.attractor_tolerance)?;
    let phi = fit_straightening(demos, &attractor, warp).map_err(|e| e.in_file(&demos.source))?;
    let straightened = warp_demos(demos, &attractor, &phi)?;
    let (mut chosen, tried) = select_and_refine(&straightened, &DsTrainConfig { warp: None, ..cfg.clone() }, grid)?;
    chosen.model = chosen.model.with_warp(phi)?;
    chosen.seconds = start.elapsed().as_secs_f64();
    Ok((chosen, tried))
}

fn select_and_refine(
    demos: &DemoSet,
    cfg: &DsTrainConfig,
    grid: &CandidateGrid,
) -> Result<(TrainedDynamics, Vec<Candidate>)> {
    let start = Instant::now();
    let mut best: Option<(f64, TrainedDynamics)> = None;
    let mut tried = Vec::new();
    for &objective in &grid.objectives {
        for &seed in &grid.seeds {
            let mut c = cfg.clone();
            c.seds.objective = objective;
            c.seds.em.seed = seed;
            let Ok(trained) = train_dynamics(demos, &c) else { continue };
            let rmse = crate::learn::evaluate::score_reproduction(&trained.model, demos, usize::MAX)?.rmse;
            tried.push((objective, seed, rmse));
            if best.as_ref().is_none_or(|(b, _)| rmse < *b) {
                best = Some((rmse, trained));
            }
        }
    }
    let (_, chosen) = best.ok_or_else(|| CdsError::Optimisation("no SEDS candidate could be trained".into()))?;
    // refining every candidate instead: within 1.5 % of this on the four hardest LASA shapes, at 6× the time
    let mut chosen = match &grid.refine {
        Some(refinement) => refine_dynamics(&chosen, demos, cfg, refinement)?,
        None => chosen,
    };
    chosen.seconds = start.elapsed().as_secs_f64();
    Ok((chosen, tried))
}

/// `trained` refined on the reproduction error of its training demonstrations by
/// L-BFGS ([`crate::learn::seds::reproduction`]): same Lyapunov function,
/// same stability margin. The refined model is returned only when it reproduces the demos
/// better (by [`crate::learn::evaluate::score_reproduction`]); `fit.gmm` is then the refined
/// mixture, the rest of `fit` the SEDS fit's.
pub fn refine_dynamics(
    trained: &TrainedDynamics,
    demos: &DemoSet,
    cfg: &DsTrainConfig,
    refinement: &Refinement,
) -> Result<TrainedDynamics> {
    let start = Instant::now();
    let attractor = demos.common_attractor(cfg.attractor_tolerance)?;
    let metric = trained.model.lyapunov().clone();
    let mut settings = ReproductionSettings {
        max_iter: refinement.iterations,
        stride: cfg.stride,
        epsilon: cfg.seds.epsilon,
        velocity_weight: refinement.velocity_weight,
    };
    let n = demos.demos.len();
    if refinement.early_stopping && n >= 3 {
        let held: Vec<usize> = (0..n)
            .filter(|i| i % HELD_OUT_EVERY == HELD_OUT_EVERY - 1 || (n < HELD_OUT_EVERY && *i == n - 1))
            .collect();
        let kept: Vec<usize> = (0..n).filter(|i| !held.contains(i)).collect();
        let trial = refine_on_reproduction(
            &trained.fit.gmm,
            &demos.subset(&kept),
            &attractor,
            &metric,
            &settings,
            Some(&demos.subset(&held)),
        )
        .map_err(|e| e.in_file(&demos.source))?;
        let best = trial.held_out_curve.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)).map_or(0, |(i, _)| i);
        if best == 0 {
            return Ok(TrainedDynamics { seconds: trained.seconds + start.elapsed().as_secs_f64(), ..trained.clone() });
        }
        settings.max_iter = best as u64;
    }
    let refined = refine_on_reproduction(&trained.fit.gmm, demos, &attractor, &metric, &settings, None)
        .map_err(|e| e.in_file(&demos.source))?;
    let gmm = metric.mixture_from_metric_coordinates(&refined.gmm)?;
    let model = DynamicsModel::with_lyapunov(gmm, attractor, metric, "trained model")?;
    let before = crate::learn::evaluate::score_reproduction(&trained.model, demos, usize::MAX)?.rmse;
    let after = crate::learn::evaluate::score_reproduction(&model, demos, usize::MAX)?.rmse;
    let seconds = trained.seconds + start.elapsed().as_secs_f64();
    if after < before {
        let fit = SedsFit { gmm: refined.gmm, ..trained.fit.clone() };
        Ok(TrainedDynamics {
            model,
            fit,
            seconds,
            n_train_points: trained.n_train_points,
            refinement_iterations: Some(settings.max_iter),
        })
    } else {
        Ok(TrainedDynamics { seconds, ..trained.clone() })
    }
}

/// Joint samples `[Ψ(ξ_master); ξ_slave]` from time-aligned master and slave demos
/// (same number of demos and samples per demo).
pub fn coupling_data(master: &DemoSet, slave: &DemoSet, psi: &CouplingFn, stride: usize) -> Result<DMatrix<f64>> {
    if master.demos.len() != slave.demos.len() {
        return Err(CdsError::Dimension {
            what: format!("{}: number of slave demos (master {})", slave.source, master.source),
            expected: master.demos.len(),
            got: slave.demos.len(),
        });
    }
    let p = psi.output_dim(master.dim)?;
    let rows = p + slave.dim;
    let mut cols = Vec::new();
    let mut buf = vec![0.0; p];
    for (n, (dm, ds)) in master.demos.iter().zip(&slave.demos).enumerate() {
        if dm.len() != ds.len() {
            return Err(CdsError::Dimension {
                what: format!("{}: samples of slave demo {n} (must match master {})", slave.source, master.source),
                expected: dm.len(),
                got: ds.len(),
            });
        }
        // every stride-th sample and always the last one: the pair (Ψ = 0, ξ = 0) at the
        // target is what makes the coupling pass through the origin
        let last = dm.len().saturating_sub(1);
        let keep_last = (last % stride.max(1) != 0).then_some(last);
        for i in (0..dm.len()).step_by(stride.max(1)).chain(keep_last) {
            psi.apply(dm.point(i, master.dim), &mut buf);
            cols.extend_from_slice(&buf);
            cols.extend_from_slice(ds.point(i, slave.dim));
        }
    }
    Ok(DMatrix::from_column_slice(rows, cols.len() / rows, &cols))
}

/// EM fit of a coupling model `P(Ψ(ξ_master), ξ_slave)`.
pub fn train_coupling(
    master: &DemoSet,
    slave: &DemoSet,
    psi: &CouplingFn,
    em: &EmConfig,
    stride: usize,
) -> Result<(Gmm, f64)> {
    let data = coupling_data(master, slave, psi, stride)?;
    let fit = fit_em(&data, em).map_err(|e| e.in_file(&slave.source))?;
    Ok((fit.gmm, fit.log_likelihood))
}

/// Slave state relative to its attractor (end point), as the CDS expects.
pub fn relative_to_end(demos: &DemoSet, tol: f64) -> Result<DemoSet> {
    let a: DVector<f64> = demos.common_attractor(tol)?;
    let mut out = demos.clone();
    for d in &mut out.demos {
        for p in d.x.chunks_mut(demos.dim) {
            for j in 0..demos.dim {
                p[j] -= a[j];
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::data::demonstration::trajectory::Demo;
    use crate::ds::cascade::test_models::stable_ds;
    use crate::ds::rollout::{rollout, RolloutConfig};
    use crate::learn::cv::grid_search;
    use crate::learn::evaluate::score_reproduction;
    use crate::learn::seds::objective::Objective;

    /// Demos integrated from a known stable DS, shifted to end at `offset`.
    pub(crate) fn synthetic_demos(offset: [f64; 2]) -> DemoSet {
        let truth = stable_ds(2, 1.0);
        let demos = [[10.0, 8.0], [12.0, 4.0], [8.0, 10.0], [11.0, 7.0]]
            .iter()
            .map(|s| {
                let tr = rollout(&truth, s, &RolloutConfig { dt: 0.02, max_steps: 400, tolerance: 0.0 }).unwrap();
                let x = tr.x.chunks(2).flat_map(|p| [p[0] + offset[0], p[1] + offset[1]]).collect();
                Demo { t: tr.t, x }
            })
            .collect();
        DemoSet::new(2, demos, "synthetic").unwrap()
    }

    #[test]
    fn trained_dynamics_reproduces_demos_around_a_shifted_attractor() {
        let demos = synthetic_demos([100.0, -50.0]);
        let cfg = DsTrainConfig {
            seds: SedsConfig { k: 3, max_iter: 200, ..Default::default() },
            stride: 4,
            ..Default::default()
        };
        let t = train_dynamics(&demos, &cfg).unwrap();
        assert!((t.model.attractor() - DVector::from_vec(vec![100.0, -50.0])).norm() < 0.05);
        let s = score_reproduction(&t.model, &demos, 5).unwrap();
        assert!(s.rmse < 1.0, "rmse {} (demo extent ~13)", s.rmse);
        assert!(s.dtw <= s.rmse * 1.5 + 1e-9);
    }

    #[test]
    fn the_selected_candidate_reproduces_the_demos_best_of_all_tried() {
        let demos = synthetic_demos([0.0, 0.0]);
        let cfg = DsTrainConfig {
            seds: SedsConfig { k: 2, max_iter: 50, ..Default::default() },
            stride: 8,
            ..Default::default()
        };
        let grid =
            CandidateGrid { objectives: vec![Objective::Mse, Objective::Likelihood], seeds: vec![1, 2], refine: None };
        let (chosen, tried) = train_dynamics_selected(&demos, &cfg, &grid).unwrap();
        assert_eq!(tried.len(), 4, "every objective with every seed");
        let rmse = score_reproduction(&chosen.model, &demos, usize::MAX).unwrap().rmse;
        assert!(tried.iter().all(|(_, _, r)| rmse <= *r + 1e-12), "{rmse} vs {tried:?}");
        assert!(tried.iter().any(|(_, _, r)| (r - rmse).abs() < 1e-12), "the chosen one is among them");
    }

    /// A fit stopped early leaves room: the refinement on the reproduction error takes it,
    /// and keeps every component inside the fit's stability margin.
    #[test]
    fn refining_on_the_reproduction_lowers_its_error_and_keeps_the_stability_margin() {
        let demos = synthetic_demos([3.0, -2.0]);
        let cfg = DsTrainConfig {
            seds: SedsConfig { k: 2, max_iter: 3, ..Default::default() },
            stride: 8,
            ..Default::default()
        };
        let fitted = train_dynamics(&demos, &cfg).unwrap();
        let refined = refine_dynamics(
            &fitted,
            &demos,
            &cfg,
            &Refinement { iterations: 40, velocity_weight: 0.0, early_stopping: false },
        )
        .unwrap();
        let before = score_reproduction(&fitted.model, &demos, usize::MAX).unwrap().rmse;
        let after = score_reproduction(&refined.model, &demos, usize::MAX).unwrap().rmse;
        assert!(after < 0.8 * before, "reproduction RMSE {before:.4} → {after:.4}");
        // the margin ε holds on A scaled by the positions' and velocities' RMS (V = |ξ|²)
        let (x, v) = demos.training_data(refined.model.attractor(), cfg.stride);
        let scale = (x.norm_squared() / v.norm_squared()).sqrt();
        for s in &refined.fit.gmm.covariances {
            let a = s.view((2, 0), (2, 2)) * s.view((0, 0), (2, 2)).into_owned().try_inverse().unwrap() * scale;
            let top = (&a + a.transpose()).symmetric_eigenvalues().max();
            assert!(top <= -2.0 * cfg.seds.epsilon * (1.0 - 1e-6), "A + Aᵀ has eigenvalue {top}");
        }
    }

    #[test]
    fn grid_search_scores_every_combination_best_first() {
        let demos = synthetic_demos([0.0, 0.0]);
        let cfg =
            DsTrainConfig { seds: SedsConfig { max_iter: 50, ..Default::default() }, stride: 8, ..Default::default() };
        let mut calls = 0;
        let scores =
            grid_search(&demos, &[1, 2], &[Objective::Mse, Objective::Likelihood], &[20, 50], 10, &cfg, || calls += 1)
                .unwrap();
        assert_eq!(scores.len(), 8, "K × objective × iteration budget");
        assert_eq!(calls, 8 * 4);
        assert!(scores.iter().any(|s| s.max_iter == Some(20)) && scores.iter().any(|s| s.max_iter == Some(50)));
        assert!(scores.windows(2).all(|w| w[0].score <= w[1].score));
    }

    #[test]
    fn too_few_points_for_k_is_refused() {
        let demos = synthetic_demos([0.0, 0.0]);
        let cfg = DsTrainConfig { seds: SedsConfig { k: 50, ..Default::default() }, stride: 100, ..Default::default() };
        assert!(matches!(train_dynamics(&demos, &cfg), Err(CdsError::TooFewPoints { .. })));
    }

    #[test]
    fn coupling_data_pairs_psi_of_master_with_slave_and_checks_lengths() {
        let master = synthetic_demos([0.0, 0.0]);
        let slave = synthetic_demos([1.0, 1.0]);
        let data = coupling_data(&master, &slave, &CouplingFn::Norm, 1).unwrap();
        assert_eq!(data.nrows(), 3);
        let p = master.demos[0].point(5, 2);
        assert!((data[(0, 5)] - (p[0] * p[0] + p[1] * p[1]).sqrt()).abs() < 1e-12);
        assert!((data[(1, 5)] - (p[0] + 1.0)).abs() < 1e-12);
        let mut short = slave.clone();
        short.demos.pop();
        assert!(coupling_data(&master, &short, &CouplingFn::Norm, 1).is_err());
        let (gmm, ll) =
            train_coupling(&master, &slave, &CouplingFn::Norm, &EmConfig { k: 2, ..Default::default() }, 2).unwrap();
        assert_eq!(gmm.dim(), 3);
        assert!(ll.is_finite());
    }
}
