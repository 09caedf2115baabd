//! `cds_reach train models`: regenerates config/models/ from demonstrations.

use crate::types::HAND_DOF;
use std::path::PathBuf;

use anyhow::Context;
use clap::Args;

use super::values;
use crate::data::demonstration::synthesis::{synthesise, SynthesisConfig};
use crate::data::demonstration::{read_recordings, write_recording};
use crate::data::hand_configurations::HandConfigurations;
use crate::data::model_file::ModelFile;
use crate::data::starter_models::starter_set;
use crate::ds::coupling::CouplingFn;
use crate::learn::model_set::{n_steps, train_model_set, ModelSetConfig, PsiScore};
use crate::learn::seds::lyapunov::MetricConfig;
use crate::learn::train::{LyapunovChoice, Refinement};

#[derive(Debug, Args)]
pub struct TrainModelsArgs {
    /// Demonstration files or directories (docs/demonstration_format.md); none: the human
    /// study's scenes and the random-target scenes synthesised with --seed.
    #[arg(long, num_args = 1..)]
    pub demos: Vec<PathBuf>,
    #[arg(long, default_value = "config/models")]
    pub out: PathBuf,
    /// Also write the synthesised demonstrations here.
    #[arg(long)]
    pub save_demos: Option<PathBuf>,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Cross-validation folds of the grid searches (seed 002 §4.1: 10).
    #[arg(long, default_value_t = 10, value_parser = values::count)]
    pub folds: usize,
    /// K of the DS grid.
    #[arg(long, value_delimiter = ',', default_value = "2,3,4", value_parser = values::components)]
    pub k: Vec<usize>,
    /// SEDS iteration budgets of the DS grid.
    #[arg(long, value_delimiter = ',', default_value = "100,300", value_parser = values::iterations)]
    pub max_iter: Vec<u64>,
    /// Also write the validation report (report.md and regression plots) into this folder.
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Make the gaze, arm and hand DS stable under SEDS's `V = |ξ|²` (default: `V = ξᵀPξ`
    /// with P estimated from the demonstrations).
    #[arg(long)]
    pub euclidean_lyapunov: bool,
    /// Refine the chosen DS of --refine-levels on their demonstrations' reproduction error by
    /// this many L-BFGS iterations (src/learn/seds/reproduction.rs; 0: none).
    #[arg(long, default_value_t = 0)]
    pub refine_iterations: u64,
    /// The DS levels the refinement applies to.
    #[arg(long, value_delimiter = ',', default_value = "arm")]
    pub refine_levels: Vec<RefinedLevel>,
    /// The hand's two models (hand DS, arm→hand coupling) written: learned from the
    /// demonstrations (config/models/ holds those), or the starter's, tuned by hand on the
    /// simulated iCub (docs/results/seds_lasa.md, "The robot's six models").
    #[arg(long, value_enum, default_value = "learned")]
    pub hand: HandModels,
    /// Ψe of the eye→arm coupling: norm (seed 002 §4.1, ARCHITECTURE.md), identity,
    /// component:0 (horizontal), component:1 (vertical) — the report compares all four.
    #[arg(long, default_value = "norm")]
    pub eye_arm_psi: CouplingFn,
}

/// Where the hand's models of `train models` come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum HandModels {
    Learned,
    Starter,
}

/// The files of the hand's models.
const HAND_FILES: [&str; 2] = ["hand_ds.yaml", "arm_hand_coupling.yaml"];
/// The file of the hand configurations (`forward_planner`'s `hand_configurations`).
const HAND_CONFIGURATIONS_FILE: &str = "hand_configurations.yaml";

/// A DS level of `--refine-levels`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RefinedLevel {
    Gaze,
    Arm,
    Hand,
}

pub fn run(a: &TrainModelsArgs) -> anyhow::Result<()> {
    let recording = if a.demos.is_empty() {
        let cfg = SynthesisConfig { seed: a.seed, ..SynthesisConfig::human_study_and_random_targets() };
        let pb = super::progress::bar(cfg.n_trials() as u64, "synthesising demonstrations");
        let r = synthesise(&cfg, || pb.inc(1))?;
        pb.finish_and_clear();
        r
    } else {
        read_recordings(&a.demos)?
    };
    if let Some(path) = &a.save_demos {
        write_recording(&recording, path)?;
        println!("wrote {}", path.display());
    }
    let cfg = ModelSetConfig {
        ds_ks: a.k.clone(),
        max_iters: a.max_iter.clone(),
        folds: a.folds,
        seed: a.seed,
        lyapunov: if a.euclidean_lyapunov {
            LyapunovChoice::Euclidean
        } else {
            LyapunovChoice::Estimated(MetricConfig::default())
        },
        refine: [RefinedLevel::Gaze, RefinedLevel::Arm, RefinedLevel::Hand].map(|level| {
            (a.refine_iterations > 0 && a.refine_levels.contains(&level)).then_some(Refinement {
                iterations: a.refine_iterations,
                velocity_weight: 0.0,
                early_stopping: false,
            })
        }),
        eye_arm_psi: a.eye_arm_psi,
        ..Default::default()
    };
    let pb = super::progress::bar(n_steps(&cfg, &recording), "training");
    let set = train_model_set(&recording, &cfg, &mut |what| {
        pb.set_message(format!("training {what}"));
        pb.inc(1);
    })?;
    pb.finish_and_clear();
    // the files written: the learned set, the hand's two the starter's with --hand starter
    let starter = if a.hand == HandModels::Starter { starter_set()? } else { Vec::new() };
    let files: Vec<(&str, &ModelFile)> = set
        .files
        .iter()
        .map(|(file, model)| {
            let swapped = starter.iter().find(|(f, _)| f == file && HAND_FILES.contains(f));
            (*file, swapped.map_or(model, |(_, m)| m))
        })
        .collect();
    let grasp = set.hand_grasp.context("no demonstration ends in a grasp: no hand configuration of the grasp")?;
    let source = format!("{}, {} trials", recording.source, recording.trials.len());
    let hands = HandConfigurations::new(&source, set.hand_passing, grasp);
    // every file must load before any is written: a failed set leaves the old one whole
    for (file, model) in &files {
        model.to_model().with_context(|| format!("{file} would not load"))?;
    }
    hands.configurations().context("the hand configurations")?;
    std::fs::create_dir_all(&a.out).with_context(|| format!("cannot create {}", a.out.display()))?;
    for (file, model) in &files {
        model.save(&a.out.join(file))?;
    }
    hands.save(&a.out.join(HAND_CONFIGURATIONS_FILE))?;
    println!("{}: {} trials, {} samples\n", recording.source, recording.trials.len(), recording.n_samples());
    println!("| model | demonstrations | points | K | setting | error | time [s] |");
    println!("|---|---|---|---|---|---|---|");
    for r in &set.reports {
        println!(
            "| {} | {} | {} | {} | {} | {:.4} | {:.1} |",
            r.file, r.n_demos, r.n_points, r.k, r.setting, r.error, r.seconds
        );
    }
    let fmt = |h: &Option<[f64; HAND_DOF]>| h.map(|h| format!("{:.3?}", h)).unwrap_or_else(|| "none".into());
    println!(
        "\nhand configuration passing an obstacle: {}\nhand configuration of the grasp:        {}",
        fmt(&set.hand_passing),
        fmt(&set.hand_grasp)
    );
    if a.hand == HandModels::Starter {
        println!(
            "\n{} written as the starter's (--hand starter); their rows above are the learned ones",
            HAND_FILES.join(", ")
        );
    }
    println!("\nwrote {} models and {HAND_CONFIGURATIONS_FILE} to {}", set.files.len(), a.out.display());
    if let Some(dir) = &a.report {
        write_report(dir, &recording, &set, a.folds, a.eye_arm_psi, a.seed)?;
        println!("wrote {}", dir.join("report.md").display());
    }
    Ok(())
}

/// The coordinate along which a demonstration set spreads most (the projection plotted).
fn widest(set: &crate::data::demonstration::trajectory::DemoSet) -> usize {
    let (lo, hi) = set.bounding_box();
    (0..set.dim).max_by(|a, b| (hi[*a] - lo[*a]).total_cmp(&(hi[*b] - lo[*b]))).unwrap_or(0)
}

/// report.md: the models, their errors, the four eye→arm coupling functions of §4.1, and a
/// regression plot per model (Fig. 10), the 3-D and 9-D ones projected on their widest
/// coordinate.
fn write_report(
    dir: &std::path::Path,
    recording: &crate::data::demonstration::Recording,
    set: &crate::learn::model_set::ModelSet,
    folds: usize,
    eye_arm_psi: CouplingFn,
    seed: u64,
) -> anyhow::Result<()> {
    use crate::data::demonstration::extract::{self, Level};
    use crate::data::model_file::LoadedModel;
    use crate::learn::model_set::{compare_eye_arm_psi, retrieval_error};
    use crate::plot::dynamics::{plot_regression, RegressionSource};
    use std::fmt::Write as _;

    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mut md = String::new();
    writeln!(md, "# Learned CDS models: validation report\n")?;
    writeln!(
        md,
        "Demonstrations: {} ({} trials, {} samples). Regenerate: `cds_reach train models --report <dir>`.\n",
        recording.source,
        recording.trials.len(),
        recording.n_samples()
    )?;
    writeln!(md, "| model | demonstrations | points | K | setting | error | unit |\n|---|---|---|---|---|---|---|")?;
    for r in &set.reports {
        // a DS's error is in its state's unit, a regression's in its output's
        let unit = set
            .files
            .iter()
            .find(|(f, _)| *f == r.file)
            .map(|(_, m)| {
                if m.kind == crate::data::model_file::ModelKind::Dynamics {
                    m.state.input.unit.clone()
                } else {
                    m.state.output.unit.clone()
                }
            })
            .unwrap_or_default();
        writeln!(
            md,
            "| {} | {} | {} | {} | {} | {:.4} | {} |",
            r.file, r.n_demos, r.n_points, r.k, r.setting, r.error, unit
        )?;
    }
    writeln!(md, "\nError: DS, reproduction RMSE of the training demonstrations (roll-out from each start); couplings and posture, mean absolute difference between the regression and the data.\n")?;
    let eye_arm = set.files.iter().find(|(f, _)| *f == "eye_arm_coupling.yaml").map(|(_, m)| m.training.k).unwrap_or(3);
    let pb = super::progress::bar(0, "eye→arm coupling functions");
    let psis = compare_eye_arm_psi(recording, eye_arm, folds, seed, &mut |done, all| {
        pb.set_length(all as u64);
        pb.set_position(done as u64);
    })?;
    pb.finish_and_clear();
    writeln!(md, "## Eye→arm coupling function (seed 002 §4.1)\n\nMean absolute point-to-point difference between the demonstrated arm states and those retrieved along the demonstrations' gaze states, K = {eye_arm}: fitted on all demonstrations and measured on them, and each of {folds} folds measured with the fit on the others:\n")?;
    writeln!(md, "| Ψe | difference [m] | held out [m] |\n|---|---|---|")?;
    for p in &psis {
        writeln!(md, "| {} | {:.4} | {:.4} |", p.psi, p.training, p.held_out)?;
    }
    writeln!(md, "\n{}\n", psi_choice(&psis, eye_arm_psi))?;
    writeln!(md, "## Regression plots (Fig. 10)\n")?;
    for (file, model) in &set.files {
        let png = dir.join(file.replace(".yaml", ".png"));
        match model.to_model()? {
            LoadedModel::Dynamics(d) => {
                let level = match *file {
                    "gaze_ds.yaml" => Level::Gaze,
                    "arm_ds.yaml" => Level::Arm,
                    _ => Level::Hand,
                };
                let demos = extract::ds_demos(recording, level)?;
                let c = widest(&demos);
                plot_regression(RegressionSource::Dynamics(&d), Some(&demos), c, c, &png)?;
                writeln!(
                    md,
                    "![{file}]({}) {file}: ξ{} against ξ̇{}\n",
                    png.file_name().unwrap_or_default().to_string_lossy(),
                    c + 1,
                    c + 1
                )?;
            }
            LoadedModel::Coupling(cp) => {
                let demos = if *file == "eye_arm_coupling.yaml" {
                    extract::eye_arm_demos(recording)?
                } else {
                    extract::arm_hand_demos(recording)?
                };
                let joint = crate::learn::train::coupling_data(&demos.master, &demos.slave, &cp.psi(), 2)?;
                let c = widest(&demos.slave);
                plot_regression(RegressionSource::Coupling(&cp, Some(&joint)), None, 0, c, &png)?;
                writeln!(
                    md,
                    "![{file}]({}) {file}: Ψ against slave {} (retrieval difference {:.4})\n",
                    png.file_name().unwrap_or_default().to_string_lossy(),
                    c + 1,
                    retrieval_error(&cp, &demos)
                )?;
            }
            LoadedModel::Posture(_) => {}
        }
    }
    std::fs::write(dir.join("report.md"), md)
        .with_context(|| format!("cannot write {}", dir.join("report.md").display()))?;
    Ok(())
}

/// The report's line on the eye→arm coupling function: the lowest on the training
/// demonstrations and held out, and the one the models use (`--eye-arm-psi`).
fn psi_choice(scores: &[PsiScore], used: CouplingFn) -> String {
    let lowest = |f: fn(&PsiScore) -> f64| {
        scores.iter().min_by(|a, b| f(a).total_cmp(&f(b))).map_or("none".to_string(), |p| p.psi.to_string())
    };
    let why = if used == CouplingFn::Norm { " (seed 002 §4.1's choice, fixed by ARCHITECTURE.md)" } else { "" };
    format!(
        "Lowest on the training demonstrations: {}; held out: {}. The models use {used}{why}.",
        lowest(|p| p.training),
        lowest(|p| p.held_out)
    )
}
