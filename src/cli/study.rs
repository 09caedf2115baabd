//! `cds_reach study`: the human study of seed 002 (§2) on the robot. Runs each trial — an
//! obstacle position's scene (and with `--vision-noise` vision's centroid noise) varied by
//! the trial's seed ([`crate::study::trial_scene`]) — as
//! its own `cds_reach demo` (the suite's eight nodes as separate processes), judges each
//! from its bag ([`crate::study::measures`]), and writes `study.md`, `study.json` and the
//! figures in the style of Fig. 3, 4 and 7 ([`crate::study::figures`]) beside the paper's numbers.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use anyhow::Context as _;
use clap::Args;

use super::values;
use crate::bag::BagReader;
use crate::robot::icub::Icub;
use crate::robot::solve::gaze::GazeKinematics;
use crate::sim::Scene;
use crate::study::measures::measure;
use crate::study::summary::{markdown, summarise, StudySummary, TrialResult};
use crate::study::trial_scene::{centroid_noise_px, trial_scene};

#[derive(Debug, Args)]
pub struct StudyArgs {
    /// Obstacle positions, e.g. `1-8` or `1,4,7`.
    #[arg(long, default_value = "1-8")]
    pub positions: String,
    /// Trials per position (the study's 8 subjects).
    #[arg(long, default_value_t = 8)]
    pub trials: u64,
    /// The first trial's seed; trial k has seed first_seed + k.
    #[arg(long, default_value_t = 1)]
    pub first_seed: u64,
    /// Also run every trial with avoidance off (seed 002 footnote 4: where the hand hits).
    #[arg(long)]
    pub without_avoidance: bool,
    /// Noise of 1–2 px (drawn by the trial's seed) on vision's blob centroids, as issue 27's
    /// subjects vary; off by default: with it the loop re-plans 70–590 times a reach and
    /// grasps 4 of 16 (docs/results/study.md).
    #[arg(long)]
    pub vision_noise: bool,
    /// Longest trial, sim ≈ wall seconds.
    #[arg(long, default_value_t = 16.0, value_parser = values::seconds)]
    pub timeout: f64,
    /// Folder of the five CDS model files (default: config/models/).
    #[arg(long)]
    pub models: Option<PathBuf>,
    /// Parent of the study's folder.
    #[arg(long, default_value = "out/study")]
    pub out: PathBuf,
    /// Judge the trials of an earlier study folder again (no runs) and rewrite its results.
    #[arg(long, value_name = "STUDY_DIR")]
    pub judge: Option<PathBuf>,
}

/// `1-8`, `3`, `1,4,7` → positions (each 1–8).
fn positions(text: &str) -> Result<usize, String> {
    let n: usize = text.trim().parse().map_err(|_| format!("not a position: {text}"))?;
    if (1..=8).contains(&n) {
        Ok(n)
    } else {
        Err(format!("position {n} is not one of 1–8"))
    }
}

/// The positions of `--positions`: comma-separated positions or ranges `a-b`.
fn spread_positions(raw: &str) -> anyhow::Result<Vec<usize>> {
    let mut out = Vec::new();
    for part in raw.split(',') {
        match part.split_once('-') {
            Some((a, b)) => {
                let (a, b) = (positions(a).map_err(anyhow::Error::msg)?, positions(b).map_err(anyhow::Error::msg)?);
                out.extend(a..=b);
            }
            None => out.push(positions(part).map_err(anyhow::Error::msg)?),
        }
    }
    out.sort_unstable();
    out.dedup();
    Ok(out)
}

/// One trial's folder name.
fn trial_name(position: usize, seed: u64, avoidance: bool) -> String {
    format!("obs{position}_t{seed}{}", if avoidance { "" } else { "_no_avoidance" })
}

fn json_f64(v: &serde_json::Value, key: &str) -> Option<f64> {
    v.get(key).and_then(serde_json::Value::as_f64)
}

fn json_bool(v: &serde_json::Value, key: &str) -> bool {
    v.get(key).and_then(serde_json::Value::as_bool).unwrap_or(false)
}

/// Judges the trial in `dir` (its `scene.yaml` and the demo's run folder in it).
fn judge_trial(dir: &Path, position: usize, seed: u64, avoidance: bool, gaze: &GazeKinematics) -> TrialResult {
    let mut result = TrialResult {
        position,
        seed,
        avoidance,
        success: false,
        obstacle_contact: false,
        target_held: false,
        time_to_grasp_s: None,
        min_arm_obstacle_m: None,
        measures: None,
        run_dir: String::new(),
        error: None,
    };
    let judged = (|| -> anyhow::Result<()> {
        let run = std::fs::read_dir(dir)?
            .filter_map(Result::ok)
            .map(|e| e.path())
            .find(|p| p.join("report.json").is_file())
            .with_context(|| format!("no run folder with a report.json in {} (see demo.log)", dir.display()))?;
        result.run_dir = run.display().to_string();
        let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(run.join("report.json"))?)?;
        result.success = json_bool(&report, "success");
        result.obstacle_contact = json_bool(&report, "obstacle_contact");
        result.target_held = json_bool(&report, "target_held");
        result.time_to_grasp_s = json_f64(&report, "time_to_grasp_s");
        result.min_arm_obstacle_m = json_f64(&report, "min_arm_obstacle_m");
        let scene = Scene::load(&dir.join("scene.yaml"))?;
        let messages = BagReader::open(&run.join("bag"))?.messages()?;
        result.measures = measure(&messages, &scene, gaze);
        Ok(())
    })();
    if let Err(e) = judged {
        result.error = Some(super::error_text(&e));
    }
    result
}

/// Runs one trial: its scene, then `cds_reach demo` on it as a child process.
fn run_trial(args: &StudyArgs, dir: &Path, position: usize, seed: u64, avoidance: bool) -> anyhow::Result<()> {
    let base = Scene::find(Path::new(&format!("human_obs{position}")));
    let text = std::fs::read_to_string(&base).with_context(|| format!("cannot read {}", base.display()))?;
    std::fs::create_dir_all(dir)?;
    let scene = dir.join("scene.yaml");
    std::fs::write(&scene, trial_scene(&text, &base, seed)?)?;
    let log = std::fs::File::create(dir.join("demo.log"))?;
    let mut cmd = Command::new(std::env::current_exe()?);
    cmd.arg("demo").arg("--scene").arg(&scene).arg("--headless").arg("--out").arg(dir);
    cmd.arg("--timeout").arg(args.timeout.to_string());
    if let Some(m) = &args.models {
        cmd.arg("--models").arg(m);
    }
    if args.vision_noise {
        cmd.arg("--vision-param").arg(format!("centroid_noise_px:={:.3}", centroid_noise_px(seed)));
        cmd.arg("--vision-param").arg(format!("noise_seed:={seed}"));
    }
    if !avoidance {
        cmd.arg("--planner-param").arg("avoid_obstacles:=false");
    }
    let status = cmd.stdout(log.try_clone()?).stderr(log).stdin(Stdio::null()).status()?;
    anyhow::ensure!(status.success(), "the demo of {} ended with {status} (see demo.log)", dir.display());
    Ok(())
}

/// The trials of a study folder, as (folder, position, seed, avoidance), from their names.
fn trials_in(dir: &Path) -> anyhow::Result<Vec<(PathBuf, usize, u64, bool)>> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir.join("trials")).with_context(|| format!("no trials/ in {}", dir.display()))? {
        let path = e?.path();
        let Some(name) = path.file_name().and_then(|n| n.to_str()) else { continue };
        let avoidance = !name.ends_with("_no_avoidance");
        let core = name.trim_end_matches("_no_avoidance");
        let parsed = core
            .strip_prefix("obs")
            .and_then(|r| r.split_once("_t"))
            .and_then(|(p, s)| Some((p.parse::<usize>().ok()?, s.parse::<u64>().ok()?)));
        if let Some((p, s)) = parsed {
            out.push((path, p, s, avoidance));
        }
    }
    out.sort_by_key(|t| (!t.3, t.1, t.2));
    Ok(out)
}

/// Writes `study.json`, `study.md` and the figures into `dir`.
fn write_results(dir: &Path, trials: &[TrialResult]) -> anyhow::Result<StudySummary> {
    let summary = summarise(trials);
    std::fs::write(
        dir.join("study.json"),
        serde_json::to_string_pretty(&serde_json::json!({ "summary": summary, "trials": trials }))?,
    )?;
    std::fs::write(dir.join("study.md"), markdown(&summary))?;
    crate::study::figures::plot_study(&summary, trials, dir).context("the study's figures")?;
    Ok(summary)
}

pub fn run(args: StudyArgs) -> anyhow::Result<()> {
    let gaze = GazeKinematics::new(&Icub::load_default()?)?;
    let dir = match &args.judge {
        Some(d) => d.clone(),
        None => {
            let stamp = chrono::Utc::now().format("%Y%m%d_%H%M%S");
            let dir = args.out.join(format!("study_{stamp}"));
            let conditions: &[bool] = if args.without_avoidance { &[true, false] } else { &[true] };
            let positions = spread_positions(&args.positions)?;
            let mut todo = Vec::new();
            for &avoidance in conditions {
                for &p in &positions {
                    for k in 0..args.trials {
                        todo.push((p, args.first_seed + k, avoidance));
                    }
                }
            }
            let bar = super::progress::bar(todo.len() as u64, "trials");
            for (p, seed, avoidance) in todo {
                let tdir = dir.join("trials").join(trial_name(p, seed, avoidance));
                bar.set_message(format!("obs{p} trial {seed}{}", if avoidance { "" } else { " without avoidance" }));
                if let Err(e) = run_trial(&args, &tdir, p, seed, avoidance) {
                    bar.println(format!("{}: {}", tdir.display(), super::error_text(&e)));
                }
                bar.inc(1);
            }
            bar.finish_and_clear();
            dir
        }
    };
    let trials: Vec<TrialResult> =
        trials_in(&dir)?.into_iter().map(|(d, p, s, a)| judge_trial(&d, p, s, a, &gaze)).collect();
    let summary = write_results(&dir, &trials)?;
    print!("{}", markdown(&summary));
    for t in trials.iter().filter(|t| t.error.is_some()) {
        println!("obs{} trial {}: {}", t.position, t.seed, t.error.as_deref().unwrap_or_default());
    }
    println!("study folder: {}", dir.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_are_ranges_or_lists_of_one_to_eight() {
        assert_eq!(spread_positions("1-3,7").unwrap(), vec![1, 2, 3, 7]);
        assert_eq!(spread_positions("2,8,2").unwrap(), vec![2, 8]);
        assert!(spread_positions("0-3").is_err() && spread_positions("9").is_err());
        assert_eq!(trial_name(4, 3, false), "obs4_t3_no_avoidance");
    }
}
