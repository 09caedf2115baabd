//! LASA handwriting benchmark of the SEDS core (issue 3, item 7).
//!
//! For every shape: SEDS with fixed K and objective, optionally the
//! cross-validated choice, and as baseline an unconstrained GMR from EM with the
//! same K (no stable SEDS/DS learner is installable here). Reports reproduction
//! RMSE, velocity error, DTW, share of 100 random starts (demo bounding box
//! enlarged ×1.5) reaching the attractor, training time, and the largest
//! relative difference of our GMR to the `gmr` Python package on the SEDS model.
//!
//! Reproduce: `.venv/bin/python tests/peers/lasa_to_csv.py --out data/lasa &&
//!             cargo run --release -- lasa --data data/lasa --cv --out docs/lasa_results.md`

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::Instant;

use anyhow::{bail, Context};
use clap::Args;
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::cds::cv::grid_search;
use crate::cds::demos::DemoSet;
use crate::cds::em::{fit_em, EmConfig};
use crate::cds::gmm::Gmm;
use crate::cds::gmr::Gmr;
use crate::cds::lasa::{lasa_shapes, load_lasa_shape};
use crate::cds::metrics::{dtw, rmse_resampled};
use crate::cds::seds::SedsConfig;
use crate::cds::seds_objective::Objective;
use crate::cds::train::{train_dynamics, DsTrainConfig};

/// `cds_reach lasa`: arguments.
#[derive(Debug, Args)]
pub struct LasaArgs {
    /// Directory written by tests/peers/lasa_to_csv.py.
    #[arg(long, default_value = "data/lasa")]
    data: PathBuf,
    #[arg(long, default_value_t = 7)]
    k: usize,
    #[arg(long, default_value = "mse")]
    objective: Objective,
    #[arg(long, default_value_t = 10)]
    stride: usize,
    #[arg(long, default_value_t = 500)]
    max_iter: u64,
    /// SEDS stability margin ε (normalised units).
    #[arg(long)]
    epsilon: Option<f64>,
    /// Also train the cross-validated choice (grid --cv-k × mse/likelihood, folds over demos).
    #[arg(long)]
    cv: bool,
    #[arg(long, value_delimiter = ',', default_value = "3,5,7")]
    cv_k: Vec<usize>,
    #[arg(long, default_value_t = 10)]
    folds: usize,
    /// Only these shapes (default: all 30).
    #[arg(long, value_delimiter = ',')]
    shapes: Vec<String>,
    #[arg(long, default_value_t = 100)]
    random_starts: usize,
    /// Python with the `gmr` package for the peer comparison; "none" skips it.
    #[arg(long)]
    python: Option<String>,
    #[arg(long, default_value = "out/lasa_results.md")]
    out: PathBuf,
}

/// Scores of one learner on one shape.
#[derive(Debug, Clone, Copy, Default)]
struct Row {
    rmse: f64,
    vel: f64,
    dtw: f64,
    reach: f64,
    seconds: f64,
}

/// SEDS fixed, CV choice (label, scores), baseline, peer difference.
type ShapeResult = (Row, Option<(String, Row)>, Row, f64);

fn add(acc: &mut Row, r: &Row) {
    acc.rmse += r.rmse;
    acc.vel += r.vel;
    acc.dtw += r.dtw;
    acc.reach += r.reach;
    acc.seconds += r.seconds;
}

/// Euler roll-out of `ξ̇ = gmr(ξ)` (state relative to the attractor).
fn rollout(gmr: &Gmr, start: &[f64], dt: f64, steps: usize, tol: Option<f64>) -> (Vec<f64>, bool) {
    let d = start.len();
    let mut x = start.to_vec();
    let mut v = vec![0.0; d];
    let mut path = Vec::with_capacity((steps + 1) * d);
    path.extend_from_slice(&x);
    for _ in 0..steps {
        if let Some(t) = tol {
            if x.iter().map(|a| a * a).sum::<f64>().sqrt() < t {
                return (path, true);
            }
        }
        gmr.predict_into(&x, &mut v);
        for j in 0..d {
            x[j] += v[j] * dt;
        }
        if !x.iter().all(|a| a.is_finite() && a.abs() < 1e9) {
            return (path, false);
        }
        path.extend_from_slice(&x);
    }
    let reached = tol.map(|t| x.iter().map(|a| a * a).sum::<f64>().sqrt() < t).unwrap_or(false);
    (path, reached)
}

/// Reproduction scores of a regression `gmr` (inputs ξ − ξ*, outputs ξ̇) on the demos.
fn score(
    gmr: &Gmr,
    demos: &DemoSet,
    attractor: &DVector<f64>,
    starts: &[Vec<f64>],
    horizon: (f64, usize),
    tol: f64,
) -> Row {
    let d = demos.dim;
    let (mut rmse, mut dtw_sum, mut vel, mut nv) = (0.0, 0.0, 0.0, 0usize);
    let rel = |p: &[f64]| -> Vec<f64> { p.iter().zip(attractor.iter()).map(|(a, b)| a - b).collect() };
    for (n, demo) in demos.demos.iter().enumerate() {
        let dt = (demo.t[demo.len() - 1] - demo.t[0]) / (demo.len() - 1) as f64;
        let demo_rel: Vec<f64> = demo.x.chunks(d).flat_map(rel).collect();
        let (path, _) = rollout(gmr, &demo_rel[..d], dt, demo.len() - 1, None);
        // A diverged roll-out is shorter; compare what exists, padding with its last point.
        let mut full = path.clone();
        while full.len() < demo_rel.len() {
            let last: Vec<f64> = full[full.len() - d..].to_vec();
            full.extend_from_slice(&last);
        }
        rmse += rmse_resampled(&demo_rel, &full, d);
        let thin = |v: &[f64]| -> Vec<f64> { v.chunks(d).step_by(10).flatten().copied().collect() };
        dtw_sum += dtw(&thin(&full), &thin(&demo_rel), d);
        let v = demos.velocities(n);
        let mut f = vec![0.0; d];
        for i in 0..demo.len() {
            gmr.predict_into(&demo_rel[i * d..(i + 1) * d], &mut f);
            vel += (0..d).map(|j| (f[j] - v[i * d + j]).powi(2)).sum::<f64>();
            nv += 1;
        }
    }
    let reached = starts.iter().filter(|s| rollout(gmr, &rel(s), horizon.0, horizon.1, Some(tol)).1).count();
    let m = demos.demos.len() as f64;
    Row {
        rmse: rmse / m,
        vel: (vel / nv as f64).sqrt(),
        dtw: dtw_sum / m,
        reach: reached as f64 / starts.len().max(1) as f64,
        seconds: 0.0,
    }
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
        let rv = DVector::from_vec(r);
        worst = worst.max((ours - &rv).norm() / rv.norm().max(1e-300));
    }
    Ok(worst)
}

pub fn run(a: LasaArgs) -> anyhow::Result<()> {
    let python = a.python.clone().unwrap_or_else(|| crate::paths::venv_python().display().to_string());
    let shapes = if a.shapes.is_empty() { lasa_shapes(&a.data)? } else { a.shapes.clone() };
    let mut seds = SedsConfig { k: a.k, objective: a.objective, max_iter: a.max_iter, ..Default::default() };
    if let Some(e) = a.epsilon {
        seds.epsilon = e;
    }
    let base = DsTrainConfig { seds, stride: a.stride, ..Default::default() };
    let mut lines = Vec::new();
    let header = if a.cv {
        "| shape | SEDS RMSE | vel. err | DTW | reach | train [s] | CV K/obj | CV-choice RMSE | CV-choice reach | baseline RMSE | baseline vel. | baseline DTW | baseline reach | GMR vs gmr (rel.) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    } else {
        "| shape | SEDS RMSE | vel. err | DTW | reach | train [s] | baseline RMSE | baseline vel. | baseline DTW | baseline reach | GMR vs gmr (rel.) |\n|---|---|---|---|---|---|---|---|---|---|---|"
    };
    lines.push(header.to_string());
    println!("{header}");
    let (mut sum_s, mut sum_cv, mut sum_b) = (Row::default(), Row::default(), Row::default());
    let mut worst_peer = 0.0f64;
    let mut min_reach = 1.0f64;
    let total = Instant::now();
    let mut failures = Vec::new();
    for shape in &shapes {
        let result = (|| -> anyhow::Result<ShapeResult> {
            let demos = load_lasa_shape(&a.data, shape)?;
            let d = demos.dim;
            let attractor = demos.common_attractor(0.05)?;
            let (lo, hi) = demos.bounding_box();
            let mut rng = ChaCha8Rng::seed_from_u64(17);
            let starts: Vec<Vec<f64>> = (0..a.random_starts)
                .map(|_| {
                    (0..d)
                        .map(|j| {
                            let c = 0.5 * (lo[j] + hi[j]);
                            let h = 0.75 * (hi[j] - lo[j]);
                            rng.random_range(c - h..c + h)
                        })
                        .collect()
                })
                .collect();
            let duration = demos.demos.iter().map(|x| x.t[x.len() - 1] - x.t[0]).fold(0.0, f64::max);
            let tol = 0.01 * (&hi - &lo).norm();
            // Random starts: Euler with 1/1000 of the longest demo duration, for up to 30 durations.
            let horizon = (duration / 1000.0, 30_000usize);

            let t = train_dynamics(&demos, &base)?;
            let mut s = score(t.model.gmr(), &demos, &attractor, &starts, horizon, tol);
            s.seconds = t.seconds;

            let cv_row = if a.cv {
                let scores =
                    grid_search(&demos, &a.cv_k, &[Objective::Mse, Objective::Likelihood], a.folds, &base, || {})?;
                let best = scores.first().context("empty grid")?;
                let mut cfg = base.clone();
                cfg.seds.k = best.k;
                cfg.seds.objective = best.objective.parse().map_err(anyhow::Error::msg)?;
                let tc = train_dynamics(&demos, &cfg)?;
                let mut r = score(tc.model.gmr(), &demos, &attractor, &starts, horizon, tol);
                r.seconds = tc.seconds;
                Some((format!("{}/{}", best.k, best.objective), r))
            } else {
                None
            };

            // Baseline: EM on [ξ − ξ*; ξ̇], same K and data, plain GMR (no stability constraints).
            let tb = Instant::now();
            let (x, v) = demos.training_data(&attractor, a.stride);
            let mut joint = DMatrix::zeros(2 * d, x.ncols());
            joint.view_mut((0, 0), (d, x.ncols())).copy_from(&x);
            joint.view_mut((d, 0), (d, x.ncols())).copy_from(&v);
            let em = fit_em(&joint, &EmConfig { k: a.k, ..Default::default() })?;
            let bgmr = Gmr::new(&em.gmm, &(0..d).collect::<Vec<_>>(), &(d..2 * d).collect::<Vec<_>>())?;
            let btime = tb.elapsed().as_secs_f64();
            let mut b = score(&bgmr, &demos, &attractor, &starts, horizon, tol);
            b.seconds = btime;

            let peer = if python == "none" {
                f64::NAN
            } else {
                let pts: Vec<Vec<f64>> = demos
                    .demos
                    .iter()
                    .flat_map(|dm| {
                        dm.x.chunks(d)
                            .step_by(20)
                            .map(|p| p.iter().zip(attractor.iter()).map(|(a, b)| a - b).collect::<Vec<f64>>())
                            .collect::<Vec<_>>()
                    })
                    .collect();
                peer_difference(&python, t.model.gmm(), &pts)?
            };
            Ok((s, cv_row, b, peer))
        })();
        let (s, cv_row, b, peer) = match result {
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
        min_reach = min_reach.min(s.reach);
        let line = match &cv_row {
            Some((choice, r)) => {
                min_reach = min_reach.min(r.reach);
                format!(
                    "| {shape} | {:.2} | {:.2} | {:.2} | {:.0} % | {:.2} | {choice} | {:.2} | {:.0} % | {:.2} | {:.2} | {:.2} | {:.0} % | {:.1e} |",
                    s.rmse, s.vel, s.dtw, 100.0 * s.reach, s.seconds, r.rmse, 100.0 * r.reach, b.rmse, b.vel, b.dtw, 100.0 * b.reach, peer
                )
            }
            None => format!(
                "| {shape} | {:.2} | {:.2} | {:.2} | {:.0} % | {:.2} | {:.2} | {:.2} | {:.2} | {:.0} % | {:.1e} |",
                s.rmse,
                s.vel,
                s.dtw,
                100.0 * s.reach,
                s.seconds,
                b.rmse,
                b.vel,
                b.dtw,
                100.0 * b.reach,
                peer
            ),
        };
        println!("{line}");
        lines.push(line);
        add(&mut sum_s, &s);
        add(&mut sum_b, &b);
        if let Some((_, r)) = &cv_row {
            add(&mut sum_cv, r);
        }
    }
    let n = (shapes.len() - failures.len()).max(1) as f64;
    let mean =
        |r: &Row| Row { rmse: r.rmse / n, vel: r.vel / n, dtw: r.dtw / n, reach: r.reach / n, seconds: r.seconds / n };
    let (ms, mb, mc) = (mean(&sum_s), mean(&sum_b), mean(&sum_cv));
    let mean_line = if a.cv {
        format!(
            "| **mean** | {:.2} | {:.2} | {:.2} | {:.1} % | {:.2} | | {:.2} | {:.1} % | {:.2} | {:.2} | {:.2} | {:.1} % | {:.1e} (max) |",
            ms.rmse, ms.vel, ms.dtw, 100.0 * ms.reach, ms.seconds, mc.rmse, 100.0 * mc.reach, mb.rmse, mb.vel, mb.dtw, 100.0 * mb.reach, worst_peer
        )
    } else {
        format!(
            "| **mean** | {:.2} | {:.2} | {:.2} | {:.1} % | {:.2} | {:.2} | {:.2} | {:.2} | {:.1} % | {:.1e} (max) |",
            ms.rmse,
            ms.vel,
            ms.dtw,
            100.0 * ms.reach,
            ms.seconds,
            mb.rmse,
            mb.vel,
            mb.dtw,
            100.0 * mb.reach,
            worst_peer
        )
    };
    println!("{mean_line}");
    lines.push(mean_line);
    let summary = format!(
        "\nRatios SEDS / baseline (means): RMSE {:.2}, velocity error {:.2}, DTW {:.2}; random starts reaching the attractor: SEDS {:.1} % (minimum over shapes {:.0} %), baseline {:.1} % ({:.1} % failed).\n\
         Settings: K = {}, objective {}, stride {} (every {}th sample, 100 of 1000 per demo), L-BFGS ≤ {} iterations; {} random starts per shape in the demos' bounding box ×1.5, tolerance 1 % of the box diagonal, Euler step = duration/1000, ≤ 30 durations. Units: mm, mm/s. Total wall time {:.0} s.",
        ms.rmse / mb.rmse, ms.vel / mb.vel, ms.dtw / mb.dtw, 100.0 * ms.reach, 100.0 * min_reach, 100.0 * mb.reach, 100.0 * (1.0 - mb.reach),
        a.k, a.objective, a.stride, a.stride, a.max_iter, a.random_starts, total.elapsed().as_secs_f64()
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
