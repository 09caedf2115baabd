//! LASA handwriting benchmark of the SEDS core (issue 3, item 7).
//!
//! The benchmark itself is [`crate::learn::lasa::benchmark`], its table [`crate::learn::lasa::table`];
//! this command runs it over the
//! shapes, adds the largest relative difference of our GMR to the `gmr` Python package on
//! the SEDS model, and prints and writes the markdown table.
//!
//! Reproduce (the SEDS and CV columns of docs/results/seds_lasa.md):
//! `.venv/bin/python tests/peers/lasa_to_csv.py --out data/lasa &&
//!  cargo run --release -- lasa --data data/lasa --cv` (the table in out/lasa_results.md)

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::Instant;

use anyhow::{bail, Context};
use clap::Args;
use nalgebra::DVector;

use super::values;
use crate::data::lasa::{lasa_shapes, load_lasa_shape};
use crate::ds::gmm::Gmm;
use crate::ds::gmr::Gmr;
use crate::learn::lasa::benchmark::{benchmark_shape, BenchmarkSettings, CvGrid, ShapeScores};
use crate::learn::lasa::table::{mean_line, shape_line, table_header, Totals};
use crate::learn::lasa::warp::WarpSettings;
use crate::learn::seds::fit::SedsConfig;
use crate::learn::seds::lyapunov::MetricConfig;
use crate::learn::seds::objective::Objective;
use crate::learn::train::{CandidateGrid, DsTrainConfig, LyapunovChoice, Refinement};

/// `cds_reach lasa`: arguments.
#[derive(Debug, Args)]
pub struct LasaArgs {
    /// Directory written by tests/peers/lasa_to_csv.py.
    #[arg(long, default_value = "data/lasa")]
    data: PathBuf,
    #[arg(long, default_value_t = 7, value_parser = values::components)]
    k: usize,
    #[arg(long, default_value = "mse")]
    objective: Objective,
    #[arg(long, default_value_t = 10, value_parser = values::count)]
    stride: usize,
    #[arg(long, default_value_t = 500, value_parser = values::iterations)]
    max_iter: u64,
    /// SEDS stability margin ε (normalised units).
    #[arg(long)]
    epsilon: Option<f64>,
    /// Also train the cross-validated choice (grid --cv-k × mse/likelihood, folds over demos).
    #[arg(long)]
    cv: bool,
    #[arg(long, value_delimiter = ',', default_value = "3,5,7", value_parser = values::components)]
    cv_k: Vec<usize>,
    #[arg(long, default_value_t = 10, value_parser = values::count)]
    folds: usize,
    /// Only these shapes (default: all 30).
    #[arg(long, value_delimiter = ',')]
    shapes: Vec<String>,
    #[arg(long, default_value_t = 100, value_parser = values::count)]
    random_starts: usize,
    /// Choose SEDS among both objectives × this many EM starts by the training demos'
    /// reproduction RMSE (0: one objective, one start).
    #[arg(long, default_value_t = 0)]
    select_starts: u64,
    /// Refine the chosen SEDS model on the training demos' reproduction error by this many
    /// L-BFGS iterations (src/learn/seds/reproduction.rs; needs --select-starts; 0: none).
    #[arg(long, default_value_t = 0)]
    refine_iterations: u64,
    /// Weight of the velocity error at the demonstrated points beside the reproduction error
    /// in that refinement (each relative to its value before).
    #[arg(long, default_value_t = 0.0)]
    refine_velocity_weight: f64,
    /// Stop that refinement early, at the iteration that best reproduces held-out demos
    /// (every 7th; src/learn/train.rs `refine_dynamics`).
    #[arg(long)]
    refine_early_stopping: bool,
    /// Make SEDS stable under `V = ξᵀPξ` with P estimated from the demonstrations
    /// (default: SEDS's `V = |ξ|²`).
    #[arg(long)]
    weighted_lyapunov: bool,
    /// λ of the P estimation (src/learn/seds/lyapunov.rs).
    #[arg(long, default_value_t = MetricConfig::default().regularisation)]
    lyapunov_regularisation: f64,
    /// Learn SEDS on the demonstrations straightened by this many locally weighted
    /// translations (a diffeomorphism, src/learn/warp.rs) and carry it back (needs
    /// --select-starts; 0: none).
    #[arg(long, default_value_t = 0)]
    warp_translations: usize,
    /// β of that matching: the share of the farthest point's gap one translation closes.
    #[arg(long, default_value_t = WarpSettings::default().step)]
    warp_step: f64,
    /// Narrowest Gaussian of a translation, as a share of the demonstrations' reach.
    #[arg(long, default_value_t = WarpSettings::default().min_width)]
    warp_min_width: f64,
    /// Largest ρ|v| of a translation as a share of the diffeomorphism's bound.
    #[arg(long, default_value_t = WarpSettings::default().strength_share)]
    warp_strength: f64,
    /// The singular values of the map's Jacobian stay within [1/this, this] (src/learn/warp.rs).
    #[arg(long, default_value_t = WarpSettings::default().max_stretch)]
    warp_max_stretch: f64,
    /// Python with the `gmr` package for the peer comparison; "none" skips it.
    #[arg(long)]
    python: Option<String>,
    #[arg(long, default_value = "out/lasa_results.md")]
    out: PathBuf,
}

/// Largest relative difference between our GMR and the `gmr` package on `points`.
fn peer_difference(python: &str, gmm: &Gmm, points: &[Vec<f64>]) -> anyhow::Result<f64> {
    let d = gmm.dim() / 2;
    let req = serde_json::json!({
        "priors": gmm.priors,
        "means": gmm.means.iter().map(|m| m.iter().copied().collect::<Vec<_>>()).collect::<Vec<_>>(),
        "covariances": gmm.covariances.iter().map(|c| (0..c.nrows()).map(|r| (0..c.ncols()).map(|q| c[(r, q)]).collect::<Vec<_>>()).collect::<Vec<_>>()).collect::<Vec<_>>(),
        "inputs": (0..d).collect::<Vec<_>>(),
        "points": points,
    });
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/peers/gmr_peer.py");
    let mut child = Command::new(python)
        .arg(script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .with_context(|| format!("running {python}"))?;
    child.stdin.take().context("stdin")?.write_all(req.to_string().as_bytes())?;
    let out = child.wait_with_output()?;
    if !out.status.success() {
        bail!("gmr peer failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    let v: serde_json::Value = serde_json::from_slice(&out.stdout)?;
    let preds = v["predictions"].as_array().context("predictions")?;
    let gmr = Gmr::new(gmm, &(0..d).collect::<Vec<_>>(), &(d..2 * d).collect::<Vec<_>>())?;
    let mut worst = 0.0f64;
    for (x, p) in points.iter().zip(preds) {
        let r: Vec<f64> = p.as_array().context("row")?.iter().filter_map(|x| x.as_f64()).collect();
        let ours = gmr.predict_checked(x)?;
        if r.len() != ours.len() {
            bail!("gmr peer: a prediction of {} numbers, expected {}", r.len(), ours.len());
        }
        let rv = DVector::from_vec(r);
        worst = worst.max((ours - &rv).norm() / rv.norm().max(1e-300));
    }
    Ok(worst)
}

fn settings(a: &LasaArgs) -> BenchmarkSettings {
    let mut seds = SedsConfig { k: a.k, objective: a.objective, max_iter: a.max_iter, ..Default::default() };
    if let Some(e) = a.epsilon {
        seds.epsilon = e;
    }
    BenchmarkSettings {
        train: DsTrainConfig {
            seds,
            stride: a.stride,
            lyapunov: if a.weighted_lyapunov {
                LyapunovChoice::Estimated(MetricConfig {
                    regularisation: a.lyapunov_regularisation,
                    ..Default::default()
                })
            } else {
                LyapunovChoice::Euclidean
            },
            warp: (a.warp_translations > 0).then(|| WarpSettings {
                translations: a.warp_translations,
                step: a.warp_step,
                min_width: a.warp_min_width,
                strength_share: a.warp_strength,
                max_stretch: a.warp_max_stretch,
                ..Default::default()
            }),
            ..Default::default()
        },
        random_starts: a.random_starts,
        cv: a.cv.then(|| CvGrid { ks: a.cv_k.clone(), folds: a.folds }),
        select: (a.select_starts > 0).then(|| CandidateGrid {
            objectives: vec![Objective::Mse, Objective::Likelihood],
            seeds: (1..=a.select_starts).collect(),
            refine: (a.refine_iterations > 0).then_some(Refinement {
                iterations: a.refine_iterations,
                velocity_weight: a.refine_velocity_weight,
                early_stopping: a.refine_early_stopping,
            }),
        }),
    }
}

pub fn run(a: LasaArgs) -> anyhow::Result<()> {
    values::candidates_are_selected(a.select_starts, a.refine_iterations, a.warp_translations)?;
    let python = a.python.clone().unwrap_or_else(|| crate::paths::venv_python().display().to_string());
    let shapes = if a.shapes.is_empty() { lasa_shapes(&a.data)? } else { a.shapes.clone() };
    let settings = settings(&a);
    let mut lines = vec![table_header(a.cv).to_string()];
    println!("{}", lines[0]);
    let (mut sum_s, mut sum_cv, mut sum_b) = (Totals::default(), Totals::default(), Totals::default());
    let mut worst_peer = 0.0f64;
    let mut min_reach = 1.0f64;
    let mut over_one_and_a_half: Vec<String> = Vec::new();
    let total = Instant::now();
    let mut failures = Vec::new();
    for shape in &shapes {
        let result = (|| -> anyhow::Result<(ShapeScores, f64)> {
            let demos = load_lasa_shape(&a.data, shape)?;
            let scores = benchmark_shape(&demos, &settings)?;
            let peer = if python == "none" {
                f64::NAN
            } else {
                peer_difference(&python, &scores.seds_gmm, &scores.query_points)?
            };
            Ok((scores, peer))
        })();
        let (scores, peer) = match result {
            Ok(r) => r,
            Err(e) => {
                let line = format!("| {shape} | failed: {e:#} |");
                println!("{line}");
                lines.push(line);
                failures.push(shape.clone());
                continue;
            }
        };
        if peer.is_finite() {
            worst_peer = worst_peer.max(peer);
        }
        min_reach = min_reach.min(scores.seds.reach);
        if let Some(c) = &scores.cv {
            min_reach = min_reach.min(c.scores.reach);
            sum_cv.add(&c.scores);
        }
        sum_s.add(&scores.seds);
        sum_s.bound += scores.lyapunov_bound;
        if scores.seds.reproduction.rmse > 1.5 * scores.baseline.reproduction.rmse {
            over_one_and_a_half.push(shape.clone());
        }
        sum_b.add(&scores.baseline);
        let line = shape_line(shape, &scores, peer);
        println!("{line}");
        lines.push(line);
    }
    let n = (shapes.len() - failures.len()).max(1) as f64;
    let (ms, mc, mb) = (sum_s.mean(n), sum_cv.mean(n), sum_b.mean(n));
    let mean = mean_line(a.cv, &ms, &mc, &mb, worst_peer);
    println!("{mean}");
    lines.push(mean);
    let summary = format!(
        "\nRatios SEDS / baseline (means): RMSE {:.2}, velocity error {:.2}, DTW {:.2}; shapes with SEDS RMSE over 1.5× the baseline's: {} {:?}; random starts reaching the attractor: SEDS {:.1} % (minimum over shapes {:.0} %), baseline {:.1} % ({:.1} % failed).\n\
         Settings: K = {}, objective {}, stride {} (every {}th sample, 100 of 1000 per demo), L-BFGS ≤ {} iterations; {} random starts per shape in the demos' bounding box ×1.5, tolerance 1 % of the box diagonal, Euler step = duration/1000, ≤ 30 durations; Lyapunov function of SEDS (and of the bound): {}{}{}. Units: mm, mm/s. Total wall time {:.0} s.",
        ms.rmse / mb.rmse, ms.vel / mb.vel, ms.dtw / mb.dtw, over_one_and_a_half.len(), over_one_and_a_half, 100.0 * ms.reach, 100.0 * min_reach, 100.0 * mb.reach, 100.0 * (1.0 - mb.reach),
        a.k, a.objective, a.stride, a.stride, a.max_iter, a.random_starts,
        if a.weighted_lyapunov { "V = ξᵀPξ, P estimated per shape from its demonstrations (--weighted-lyapunov)" } else { "V = |ξ|²" },
        if a.select_starts > 0 && a.refine_iterations > 0 {
            format!("; the chosen candidate refined on the training demos' reproduction error by ≤ {} L-BFGS iterations, velocity weight {}{} (--refine-iterations)", a.refine_iterations, a.refine_velocity_weight, if a.refine_early_stopping { ", stopped early at the iteration that best reproduces every 7th demo held out" } else { "" })
        } else {
            String::new()
        },
        if a.warp_translations > 0 {
            format!("; SEDS learned on the demonstrations straightened by a diffeomorphism of ≤ {} locally weighted translations (β = {}), carried back by it (--warp-translations; no Lyapunov bound: it holds for V of the states, not of φ of them)", a.warp_translations, a.warp_step)
        } else {
            String::new()
        },
        total.elapsed().as_secs_f64()
    );
    println!("{summary}");
    lines.push(summary);
    if let Some(p) = a.out.parent() {
        std::fs::create_dir_all(p)?;
    }
    std::fs::write(&a.out, lines.join("\n") + "\n").with_context(|| format!("writing {}", a.out.display()))?;
    if !failures.is_empty() {
        bail!("training failed for {failures:?}");
    }
    if min_reach < 1.0 {
        bail!("SEDS failed to reach the attractor from some random starts (minimum share {:.0} %)", 100.0 * min_reach);
    }
    Ok(())
}
