//! The LASA handwriting benchmark of the SEDS learner, per shape: SEDS with a fixed K and
//! objective, optionally the cross-validated choice, and as baseline an unconstrained GMR
//! fitted by EM with the same K on the same data (the fit SEDS starts from). Each is scored
//! by its reproduction of the demonstrations and by the share of random starts (demo
//! bounding box enlarged ×1.5) that reach the attractor.

use std::time::Instant;

use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::data::demonstration::trajectory::DemoSet;
use crate::data::model_file::FitObjective;
use crate::ds::error::{CdsError, Result};
use crate::ds::gmm::Gmm;
use crate::ds::gmr::Gmr;
use crate::ds::lyapunov::LyapunovMetric;
use crate::ds::rollout::{RolloutConfig, ShiftedGmr, VelocityField};
use crate::learn::cv::grid_search;
use crate::learn::evaluate::{reach_fraction, score_reproduction, ReproductionScore};
use crate::learn::gmm::em::{fit_em, EmConfig};
use crate::learn::seds::objective::Objective;
use crate::learn::train::{train_dynamics, train_dynamics_selected, CandidateGrid, DsTrainConfig};

/// What to run on each shape.
#[derive(Debug, Clone)]
pub struct BenchmarkSettings {
    /// SEDS training (K, objective, stride, iterations).
    pub train: DsTrainConfig,
    /// Random starts per shape (seeded, the same for every learner).
    pub random_starts: usize,
    /// Cross-validation grid over K (× both objectives), if wanted.
    pub cv: Option<CvGrid>,
    /// SEDS chosen among candidates by the training demos' reproduction RMSE (None: the one
    /// objective of `train`, one start).
    pub select: Option<CandidateGrid>,
}

#[derive(Debug, Clone)]
pub struct CvGrid {
    pub ks: Vec<usize>,
    pub folds: usize,
}

/// Scores of one learner on one shape.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LearnerScores {
    pub reproduction: ReproductionScore,
    /// Share of the random starts that reach the attractor.
    pub reach: f64,
    pub train_seconds: f64,
}

/// The cross-validated choice and its scores.
#[derive(Debug, Clone)]
pub struct CvChoice {
    pub k: usize,
    pub objective: FitObjective,
    pub scores: LearnerScores,
}

/// Everything measured on one shape.
#[derive(Debug, Clone)]
pub struct ShapeScores {
    pub seds: LearnerScores,
    pub cv: Option<CvChoice>,
    pub baseline: LearnerScores,
    /// The SEDS model's GMM and the states it was queried on (relative to the attractor),
    /// for a comparison with a reference GMR.
    pub seds_gmm: Gmm,
    pub query_points: Vec<Vec<f64>>,
    /// The least reproduction RMSE any system with the SEDS model's Lyapunov function
    /// (`V = |ξ − ξ*|²`, or `(ξ − ξ*)ᵀP(ξ − ξ*)`) can have on these demonstrations: see
    /// [`quadratic_lyapunov_bound`].
    pub lyapunov_bound: f64,
}

/// Seed of the random starts.
const START_SEED: u64 = 17;
/// The attractor counts as reached within this share of the bounding-box diagonal.
const REACH_TOLERANCE: f64 = 0.01;
/// Random starts: Euler steps of this share of the longest demo's duration ...
const START_STEP_SHARE: f64 = 1.0 / 1000.0;
/// ... for up to this many steps (30 durations).
const START_MAX_STEPS: usize = 30_000;
/// Every n-th demo sample is a query point for the reference comparison.
const QUERY_STRIDE: usize = 20;
/// DTW on every n-th sample.
const DTW_STRIDE: usize = 10;

/// Runs the benchmark on one shape.
pub fn benchmark_shape(demos: &DemoSet, settings: &BenchmarkSettings) -> Result<ShapeScores> {
    let attractor = demos.common_attractor(0.05)?;
    let starts = random_starts(demos, settings.random_starts);
    let (lo, hi) = demos.bounding_box();
    let duration = demos.demos.iter().map(|x| x.t[x.len() - 1] - x.t[0]).fold(0.0, f64::max);
    let reach_cfg = RolloutConfig {
        dt: duration * START_STEP_SHARE,
        max_steps: START_MAX_STEPS,
        tolerance: REACH_TOLERANCE * (&hi - &lo).norm(),
    };
    let scores = |gmr: &Gmr, seconds: f64| {
        learner_scores(&ShiftedGmr::new(gmr, attractor.clone()), demos, &starts, &reach_cfg, seconds)
    };

    let trained = match &settings.select {
        None => train_dynamics(demos, &settings.train)?,
        Some(grid) => train_dynamics_selected(demos, &settings.train, grid)?.0,
    };
    let seds = learner_scores(&trained.model, demos, &starts, &reach_cfg, trained.seconds)?;

    let cv = match &settings.cv {
        None => None,
        Some(grid) => {
            let objectives = [Objective::Mse, Objective::Likelihood];
            let ranked = grid_search(demos, &grid.ks, &objectives, &[], grid.folds, &settings.train, || {})?;
            let best = ranked.first().ok_or_else(|| CdsError::InvalidArgument {
                name: "cross-validation grid".into(),
                reason: "empty".into(),
            })?;
            let mut cfg = settings.train.clone();
            cfg.seds.k = best.k;
            cfg.seds.objective = best.objective.seds().unwrap_or(cfg.seds.objective);
            let chosen = train_dynamics(demos, &cfg)?;
            let s = scores(chosen.model.gmr(), chosen.seconds)?;
            Some(CvChoice { k: best.k, objective: best.objective, scores: s })
        }
    };

    let started = Instant::now();
    let baseline_gmr = unconstrained_gmr(demos, &attractor, &settings.train)?;
    let baseline_seconds = started.elapsed().as_secs_f64();
    let baseline = scores(&baseline_gmr, baseline_seconds)?;

    let d = demos.dim;
    let query_points = demos
        .demos
        .iter()
        .flat_map(|dm| {
            dm.x.chunks(d)
                .step_by(QUERY_STRIDE)
                .map(|p| p.iter().zip(attractor.iter()).map(|(a, b)| a - b).collect::<Vec<f64>>())
                .collect::<Vec<_>>()
        })
        .collect();
    // the bound holds for V on the states themselves, not on φ of them
    let lyapunov_bound = if trained.model.warp().terms().is_empty() {
        quadratic_lyapunov_bound(demos, attractor.as_slice(), trained.model.lyapunov())
    } else {
        f64::NAN
    };
    Ok(ShapeScores { seds, cv, baseline, seds_gmm: trained.model.gmm().clone(), query_points, lyapunov_bound })
}

/// A lower bound on the reproduction RMSE of every dynamical system whose Lyapunov function
/// is `V(ξ) = (ξ − ξ*)ᵀP(ξ − ξ*)`, as SEDS's is with P = I (Khansari-Zadeh & Billard 2011,
/// eq. 9–10: `Aᵏ + Aᵏᵀ ≺ 0`, `bᵏ = −Aᵏξ*` make `V̇ = 2(ξ − ξ*)ᵀ ξ̇ < 0`; with P see
/// [`crate::ds::lyapunov`]): along any of its roll-outs the P-distance `r = |Lᵀ(ξ − ξ*)|`
/// to the attractor never grows, so at each time the gap between the demonstration's `r`
/// and a non-increasing one is at most `σ_max(L)` times the position error; the mean over
/// demonstrations of the RMS residual of the best non-increasing fit to the demo's `r`
/// (pool adjacent violators), divided by `σ_max(L)`, bounds the time-aligned RMSE from
/// below. A demo that moves away from the attractor for a while (LASA's BendedLine by 38 mm
/// in Euclidean distance) cannot be reproduced closer than this by any SEDS model under that
/// V (for the continuous system; an Euler step of the roll-out can add at most
/// `dt²|ξ̇|²/(2|ξ|)` to the distance).
pub fn quadratic_lyapunov_bound(demos: &DemoSet, attractor: &[f64], metric: &LyapunovMetric) -> f64 {
    let d = demos.dim;
    let goal = DMatrix::from_column_slice(d, 1, attractor);
    let gain = metric.to_metric_coordinates(&DMatrix::identity(d, d)).singular_values().max();
    let per_demo = demos.demos.iter().map(|demo| {
        let r: Vec<f64> = demo
            .x
            .chunks(d)
            .map(|p| metric.to_metric_coordinates(&(DMatrix::from_column_slice(d, 1, p) - &goal)).norm())
            .collect();
        crate::learn::metrics::non_increasing_residual_rms(&r) / gain
    });
    per_demo.sum::<f64>() / demos.demos.len().max(1) as f64
}

fn learner_scores(
    field: &impl VelocityField,
    demos: &DemoSet,
    starts: &[Vec<f64>],
    reach_cfg: &RolloutConfig,
    train_seconds: f64,
) -> Result<LearnerScores> {
    Ok(LearnerScores {
        reproduction: score_reproduction(field, demos, DTW_STRIDE)?,
        reach: reach_fraction(field, starts, reach_cfg)?,
        train_seconds,
    })
}

/// Seeded starts, uniform in the demos' bounding box enlarged ×1.5.
fn random_starts(demos: &DemoSet, n: usize) -> Vec<Vec<f64>> {
    let (lo, hi) = demos.bounding_box();
    let mut rng = ChaCha8Rng::seed_from_u64(START_SEED);
    (0..n)
        .map(|_| {
            (0..demos.dim)
                .map(|j| {
                    let c = 0.5 * (lo[j] + hi[j]);
                    let h = 0.75 * (hi[j] - lo[j]);
                    // a coordinate constant over the demos has no range to draw from
                    if h > 0.0 {
                        rng.random_range(c - h..c + h)
                    } else {
                        c
                    }
                })
                .collect()
        })
        .collect()
}

/// The baseline: EM on `[ξ − ξ*; ξ̇]` with the same K and data, plain GMR of ξ̇ on ξ − ξ*.
pub fn unconstrained_gmr(demos: &DemoSet, attractor: &DVector<f64>, train: &DsTrainConfig) -> Result<Gmr> {
    let d = demos.dim;
    let (x, v) = demos.training_data(attractor, train.stride);
    let mut joint = DMatrix::zeros(2 * d, x.ncols());
    joint.view_mut((0, 0), (d, x.ncols())).copy_from(&x);
    joint.view_mut((d, 0), (d, x.ncols())).copy_from(&v);
    let em = fit_em(&joint, &EmConfig { k: train.seds.k, ..Default::default() })?;
    Gmr::new(&em.gmm, &(0..d).collect::<Vec<_>>(), &(d..2 * d).collect::<Vec<_>>())
}
