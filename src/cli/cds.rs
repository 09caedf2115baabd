//! Command-line entry points of the CDS core: `train ds|coupling` and
//! `ds simulate|eval|plot`. The multi-tool binary mounts these as
//! `cds_reach train …` and `cds_reach ds …`.

use std::io::Write;
use std::path::{Path, PathBuf};

use super::values;
use anyhow::{bail, Context};
use clap::{Args, Subcommand};
use indicatif::ProgressBar;

use crate::data::demonstration::trajectory::{Demo, DemoSet};
use crate::data::demonstration::trajectory_csv::read_demo_files;
use crate::data::model_file::{
    dynamics_state, load_dynamics, load_model, CouplingSpec, CvScore, FitObjective, GmmData, LoadedModel, LyapunovRows,
    ModelFile, ModelKind, StateDefinition, StatePart, TrainingMetadata, WarpData, FORMAT, VERSION,
};
use crate::ds::coupling::CouplingFn;
use crate::ds::rollout::{rollout, RolloutConfig};
use crate::learn::cv::{coupling_grid_search, folds, grid_search, CouplingData};
use crate::learn::evaluate::score_reproduction;
use crate::learn::gmm::em::{fit_em, EmConfig};
use crate::learn::lasa::warp::WarpSettings;
use crate::learn::seds::fit::SedsConfig;
use crate::learn::seds::lyapunov::MetricConfig;
use crate::learn::seds::objective::Objective;
use crate::learn::train::{
    coupling_data, train_dynamics, train_dynamics_selected, CandidateGrid, DsTrainConfig, LyapunovChoice, Refinement,
};
use crate::plot::dynamics::{plot_regression, plot_streamlines, RegressionSource};

const TOOL: &str = concat!("cds_reach ", env!("CARGO_PKG_VERSION"));

/// `train …`
#[derive(Debug, Subcommand)]
pub enum TrainCmd {
    /// Learn a stable dynamics model with SEDS.
    Ds(TrainDsArgs),
    /// Learn a master → slave coupling model with EM.
    Coupling(TrainCouplingArgs),
    /// Every model of config/models/ from eye–arm–hand demonstrations (synthesised when none are given).
    Models(super::train_models::TrainModelsArgs),
}

#[derive(Debug, Args)]
pub struct TrainDsArgs {
    /// Demonstration files (CSV: demo, t, x1 … xd).
    #[arg(long, num_args = 1.., required = true)]
    pub demos: Vec<PathBuf>,
    /// Output model file (.yaml or .json).
    #[arg(long)]
    pub out: PathBuf,
    #[arg(long, default_value_t = 7, value_parser = values::components)]
    pub k: usize,
    /// likelihood | mse
    #[arg(long, default_value = "mse")]
    pub objective: Objective,
    /// Grid search with cross-validation over --cv-k × --cv-objectives (seed 002 §4.1); the best is saved.
    #[arg(long)]
    pub cv: bool,
    #[arg(long, value_delimiter = ',', default_value = "3,5,7,9", value_parser = values::components)]
    pub cv_k: Vec<usize>,
    #[arg(long, value_delimiter = ',', default_value = "mse,likelihood")]
    pub cv_objectives: Vec<Objective>,
    /// SEDS iteration budgets of the grid (empty: --max-iter only).
    #[arg(long, value_delimiter = ',', value_parser = values::iterations)]
    pub cv_max_iter: Vec<u64>,
    #[arg(long, default_value_t = 10, value_parser = values::count)]
    pub folds: usize,
    /// Keep every n-th sample of each demonstration.
    #[arg(long, default_value_t = 10, value_parser = values::count)]
    pub stride: usize,
    #[arg(long, default_value_t = 500, value_parser = values::iterations)]
    pub max_iter: u64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Unit of the state (documentation in the model file).
    #[arg(long, default_value = "mm")]
    pub unit: String,
    #[arg(long, default_value = "dynamics")]
    pub name: String,
    /// Make SEDS stable under `V = ξᵀPξ` with P estimated from the demonstrations (default:
    /// SEDS's `V = |ξ|²`).
    #[arg(long)]
    pub weighted_lyapunov: bool,
    /// Choose among both objectives × this many EM starts by the demonstrations'
    /// reproduction RMSE (0: --objective, --seed only).
    #[arg(long, default_value_t = 0)]
    pub select_starts: u64,
    /// Refine the chosen model on the demonstrations' reproduction error by this many L-BFGS
    /// iterations (needs --select-starts).
    #[arg(long, default_value_t = 0)]
    pub refine_iterations: u64,
    /// Learn on the demonstrations straightened by a diffeomorphism of this many locally
    /// weighted translations, written into the model (src/learn/warp.rs; needs
    /// --select-starts; 0: none). The LASA benchmark's best: `--weighted-lyapunov
    /// --select-starts 3 --refine-iterations 300 --warp-translations 200`.
    #[arg(long, default_value_t = 0)]
    pub warp_translations: usize,
}

#[derive(Debug, Args)]
pub struct TrainCouplingArgs {
    /// Demonstration files holding master and slave columns side by side.
    #[arg(long, num_args = 1.., required = true)]
    pub demos: Vec<PathBuf>,
    /// Zero-based state columns of the master (after demo, t), e.g. 0,1.
    #[arg(long, value_delimiter = ',', required = true)]
    pub master: Vec<usize>,
    /// Zero-based state columns of the slave, e.g. 2,3,4.
    #[arg(long, value_delimiter = ',', required = true)]
    pub slave: Vec<usize>,
    /// norm | identity | component:<i>
    #[arg(long, default_value = "norm")]
    pub psi: CouplingFn,
    #[arg(long)]
    pub out: PathBuf,
    #[arg(long, default_value_t = 3, value_parser = values::components)]
    pub k: usize,
    /// Cross-validated choice of K (held-out log-likelihood) over --cv-k.
    #[arg(long)]
    pub cv: bool,
    #[arg(long, value_delimiter = ',', default_value = "1,2,3,4,5,6", value_parser = values::components)]
    pub cv_k: Vec<usize>,
    #[arg(long, default_value_t = 10, value_parser = values::count)]
    pub folds: usize,
    #[arg(long, default_value_t = 1, value_parser = values::count)]
    pub stride: usize,
    /// Use states as given instead of relative to each demo's end point.
    #[arg(long)]
    pub no_shift: bool,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[arg(long, default_value = "coupling")]
    pub name: String,
}

/// `ds …`
#[derive(Debug, Subcommand)]
pub enum DsCmd {
    /// Integrate a dynamics model from one or more starts.
    Simulate(SimulateArgs),
    /// Velocity field at given states.
    Eval(EvalArgs),
    /// PNG plots: streamlines with demonstrations, or a regression plot.
    Plot(PlotArgs),
}

#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[arg(long)]
    pub model: PathBuf,
    /// Start state, comma separated; repeat for several starts.
    #[arg(long = "start", required = true, allow_hyphen_values = true)]
    pub starts: Vec<String>,
    #[arg(long, default_value_t = 0.01, value_parser = values::small_positive)]
    pub dt: f64,
    #[arg(long, default_value_t = 10_000, value_parser = values::count)]
    pub max_steps: usize,
    /// Stop when closer than this to the attractor.
    #[arg(long, default_value_t = 1e-3, value_parser = values::small_positive)]
    pub tolerance: f64,
    /// CSV: start, t, x1 … xd, v1 … vd
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Debug, Args)]
pub struct EvalArgs {
    #[arg(long)]
    pub model: PathBuf,
    /// CSV with one state per row (x1 … xd), optional header.
    #[arg(long)]
    pub points: PathBuf,
    /// CSV: x1 … xd, v1 … vd
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PlotKind {
    Streamlines,
    Regression,
}

#[derive(Debug, Args)]
pub struct PlotArgs {
    #[arg(long)]
    pub model: PathBuf,
    #[arg(long, value_enum, default_value = "streamlines")]
    pub kind: PlotKind,
    /// Demonstrations to overlay (CSV). For a coupling model: the files it was trained on, with --master/--slave.
    #[arg(long, num_args = 1..)]
    pub demos: Vec<PathBuf>,
    #[arg(long, value_delimiter = ',')]
    pub master: Vec<usize>,
    #[arg(long, value_delimiter = ',')]
    pub slave: Vec<usize>,
    /// Which input coordinate (dynamics) to plot on the horizontal axis of a regression plot.
    #[arg(long, default_value_t = 0)]
    pub input: usize,
    /// Which output coordinate to plot on the vertical axis of a regression plot.
    #[arg(long, default_value_t = 0)]
    pub output: usize,
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `train …`.
pub fn run_train(cmd: &TrainCmd) -> anyhow::Result<()> {
    match cmd {
        TrainCmd::Ds(a) => train_ds(a),
        TrainCmd::Coupling(a) => train_coupling_cmd(a),
        TrainCmd::Models(a) => super::train_models::run(a),
    }
}

/// Runs `ds …`.
pub fn run_ds(cmd: &DsCmd) -> anyhow::Result<()> {
    match cmd {
        DsCmd::Simulate(a) => ds_rollout(a),
        DsCmd::Eval(a) => ds_eval(a),
        DsCmd::Plot(a) => ds_plot(a),
    }
}

fn progress(len: u64, msg: &str) -> ProgressBar {
    super::progress::bar(len, msg)
}

fn train_ds(a: &TrainDsArgs) -> anyhow::Result<()> {
    values::candidates_are_selected(a.select_starts, a.refine_iterations, a.warp_translations)?;
    let demos = read_demo_files(&a.demos)?;
    let mut cfg = DsTrainConfig {
        seds: SedsConfig {
            k: a.k,
            objective: a.objective,
            max_iter: a.max_iter,
            em: EmConfig { seed: a.seed, ..Default::default() },
            ..Default::default()
        },
        stride: a.stride,
        ..Default::default()
    };
    let mut cv_scores: Vec<CvScore> = Vec::new();
    if a.cv {
        let n = (a.cv_k.len()
            * a.cv_objectives.len()
            * a.cv_max_iter.len().max(1)
            * folds(demos.demos.len(), a.folds).len()) as u64;
        let pb = progress(n, "cross-validation");
        cv_scores = grid_search(&demos, &a.cv_k, &a.cv_objectives, &a.cv_max_iter, a.folds, &cfg, || pb.inc(1))?;
        pb.finish_and_clear();
        let best = cv_scores.first().context("empty cross-validation grid")?;
        cfg.seds.k = best.k;
        cfg.seds.objective = best.objective.seds().context("SEDS cross-validation returned a non-SEDS score")?;
        cfg.seds.max_iter = best.max_iter.unwrap_or(cfg.seds.max_iter);
    }
    if a.weighted_lyapunov {
        cfg.lyapunov = LyapunovChoice::Estimated(MetricConfig::default());
    }
    if a.warp_translations > 0 {
        cfg.warp = Some(WarpSettings { translations: a.warp_translations, ..Default::default() });
    }
    let pb = progress(1, "training");
    let t = if a.select_starts > 0 {
        let grid = CandidateGrid {
            objectives: vec![Objective::Mse, Objective::Likelihood],
            seeds: (1..=a.select_starts).collect(),
            refine: (a.refine_iterations > 0).then_some(Refinement {
                iterations: a.refine_iterations,
                velocity_weight: 0.0,
                early_stopping: false,
            }),
        };
        let (t, tried) = train_dynamics_selected(&demos, &cfg, &grid)?;
        // the chosen candidate's objective is the one written and printed
        if let Some(best) = tried.iter().min_by(|a, b| a.2.total_cmp(&b.2)) {
            cfg.seds.objective = best.0;
        }
        t
    } else {
        train_dynamics(&demos, &cfg)?
    };
    pb.finish_and_clear();
    let score = score_reproduction(&t.model, &demos, 10)?;
    let file = ModelFile {
        format: FORMAT.into(),
        version: VERSION,
        kind: ModelKind::Dynamics,
        name: a.name.clone(),
        state: dynamics_state(demos.dim, &a.unit, "state relative to the attractor; velocities per second"),
        attractor: Some(t.model.attractor().iter().copied().collect()),
        lyapunov: LyapunovRows::of(t.model.lyapunov()),
        warp: WarpData::of(t.model.warp()),
        coupling: None,
        gmm: GmmData::from_gmm(t.model.gmm()),
        training: TrainingMetadata {
            data_hash: demos.data_hash(),
            data_source: demos.source.clone(),
            n_demos: demos.demos.len(),
            n_points: t.n_train_points,
            k: cfg.seds.k,
            objective: cfg.seds.objective.into(),
            cv_scores: cv_scores.clone(),
            stability_margin: Some(t.model.margin().0),
            train_seconds: t.seconds,
            tool: TOOL.into(),
            refinement_iterations: t.refinement_iterations,
        },
    };
    file.save(&a.out)?;
    // Refuse to leave behind a file that would not load.
    load_dynamics(&a.out)?;
    println!(
        "\n| K | objective | CV RMSE | train RMSE | velocity RMS | DTW | stability margin | iterations | time [s] |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for s in &cv_scores {
        println!("| {} | {} | {:.3} | | | | | | |", s.k, s.objective, s.score);
    }
    println!(
        "| **{}** | **{}** | {} | {:.3} | {:.3} | {:.3} | {:.3e} | {} | {:.2} |",
        cfg.seds.k,
        cfg.seds.objective,
        cv_scores.first().map(|s| format!("{:.3}", s.score)).unwrap_or_else(|| "-".into()),
        score.rmse,
        score.velocity_rms,
        score.dtw,
        t.model.margin().0,
        t.fit.iterations,
        t.seconds
    );
    println!("\nwrote {}", a.out.display());
    Ok(())
}

/// Splits demos into the given state columns.
fn select_columns(set: &DemoSet, cols: &[usize], what: &str) -> anyhow::Result<DemoSet> {
    if cols.is_empty() {
        bail!("{what}: no columns given");
    }
    if let Some(c) = cols.iter().find(|&&c| c >= set.dim) {
        bail!("{what}: column {c} is outside the {} state columns of {}", set.dim, set.source);
    }
    let demos = set
        .demos
        .iter()
        .map(|d| Demo {
            t: d.t.clone(),
            x: d.x.chunks(set.dim).flat_map(|p| cols.iter().map(move |&c| p[c])).collect(),
        })
        .collect();
    Ok(DemoSet::new(cols.len(), demos, format!("{} ({what})", set.source))?)
}

/// Each demo minus its own end point (states relative to the target).
fn shift_to_end(set: &DemoSet) -> DemoSet {
    let mut out = set.clone();
    for d in &mut out.demos {
        let end: Vec<f64> = d.point(d.len() - 1, set.dim).to_vec();
        for p in d.x.chunks_mut(set.dim) {
            p.iter_mut().zip(&end).for_each(|(v, e)| *v -= e);
        }
    }
    out
}

fn train_coupling_cmd(a: &TrainCouplingArgs) -> anyhow::Result<()> {
    let start = std::time::Instant::now();
    let all = read_demo_files(&a.demos)?;
    let mut master = select_columns(&all, &a.master, "master")?;
    let mut slave = select_columns(&all, &a.slave, "slave")?;
    if !a.no_shift {
        master = shift_to_end(&master);
        slave = shift_to_end(&slave);
    }
    let em = |k| EmConfig { k, seed: a.seed, ..Default::default() };
    let mut k = a.k;
    let mut cv_scores = Vec::new();
    if a.cv {
        let pairs = CouplingData { master: &master, slave: &slave, psi: a.psi, stride: a.stride };
        let n_folds = folds(all.demos.len(), a.folds).len();
        let pb = progress((a.cv_k.len() * n_folds) as u64, "cross-validation");
        cv_scores = coupling_grid_search(&pairs, &a.cv_k, a.folds, &em(a.k), || pb.inc(1))?;
        pb.finish_and_clear();
        k = cv_scores.first().context("empty grid")?.k;
    }
    let data = coupling_data(&master, &slave, &a.psi, a.stride)?;
    let fit = fit_em(&data, &em(k))?;
    let p = a.psi.output_dim(master.dim)?;
    let file = ModelFile {
        format: FORMAT.into(),
        version: VERSION,
        kind: ModelKind::Coupling,
        name: a.name.clone(),
        state: StateDefinition {
            description: format!("P(Psi(master), slave), Psi = {}; states relative to each demo's end point", a.psi),
            input: StatePart { names: (1..=p).map(|i| format!("psi{i}")).collect(), unit: "master unit".into() },
            output: StatePart {
                names: a.slave.iter().map(|c| format!("slave_col{c}")).collect(),
                unit: "slave unit".into(),
            },
        },
        attractor: None,
        lyapunov: None,
        warp: None,
        coupling: Some(CouplingSpec { psi: a.psi, master_dim: master.dim }),
        gmm: GmmData::from_gmm(&fit.gmm),
        training: TrainingMetadata {
            data_hash: all.data_hash(),
            data_source: all.source.clone(),
            n_demos: all.demos.len(),
            n_points: data.ncols(),
            k,
            objective: FitObjective::Em,
            cv_scores: cv_scores.clone(),
            stability_margin: None,
            train_seconds: start.elapsed().as_secs_f64(),
            tool: TOOL.into(),
            refinement_iterations: None,
        },
    };
    file.save(&a.out)?;
    load_model(&a.out)?;
    println!("\n| K | held-out NLL/point | log-likelihood | BIC | EM iterations |");
    println!("|---|---|---|---|---|");
    for s in &cv_scores {
        println!("| {} | {:.4} | | | |", s.k, s.score);
    }
    println!(
        "| **{k}** | {} | {:.2} | {:.2} | {} |",
        cv_scores.first().map(|s| format!("{:.4}", s.score)).unwrap_or("-".into()),
        fit.log_likelihood,
        fit.gmm.bic(&data)?,
        fit.iterations
    );
    println!("\nwrote {}", a.out.display());
    Ok(())
}

fn parse_vector(s: &str, what: &str) -> anyhow::Result<Vec<f64>> {
    let v: Result<Vec<f64>, _> = s.split(',').map(|f| f.trim().parse::<f64>()).collect();
    let v = v.with_context(|| format!("{what} '{s}' is not a comma-separated list of numbers"))?;
    if v.iter().any(|x| !x.is_finite()) {
        bail!("{what} '{s}' contains NaN or Inf");
    }
    Ok(v)
}

fn create(path: &Path) -> anyhow::Result<std::io::BufWriter<std::fs::File>> {
    Ok(std::io::BufWriter::new(
        std::fs::File::create(path).with_context(|| format!("cannot create {}", path.display()))?,
    ))
}

fn ds_rollout(a: &SimulateArgs) -> anyhow::Result<()> {
    let (_, model) = load_dynamics(&a.model)?;
    let d = model.dim();
    let mut out = create(&a.out)?;
    let header: Vec<String> = (1..=d).map(|i| format!("x{i}")).chain((1..=d).map(|i| format!("v{i}"))).collect();
    writeln!(out, "start,t,{}", header.join(","))?;
    let cfg = RolloutConfig { dt: a.dt, max_steps: a.max_steps, tolerance: a.tolerance };
    for (si, s) in a.starts.iter().enumerate() {
        let start = parse_vector(s, "--start")?;
        if start.len() != d {
            bail!("--start '{s}' has {} values, the model {} has dimension {d}", start.len(), a.model.display());
        }
        let tr = rollout(&model, &start, &cfg)?;
        for i in 0..tr.len() {
            let row: Vec<String> =
                tr.x[i * d..(i + 1) * d].iter().chain(&tr.v[i * d..(i + 1) * d]).map(|v| format!("{v}")).collect();
            writeln!(out, "{si},{},{}", tr.t[i], row.join(","))?;
        }
        eprintln!("start {si}: {} steps, attractor {}", tr.len(), if tr.reached { "reached" } else { "NOT reached" });
    }
    Ok(())
}

fn ds_eval(a: &EvalArgs) -> anyhow::Result<()> {
    let (_, model) = load_dynamics(&a.model)?;
    let d = model.dim();
    let text = std::fs::read_to_string(&a.points).with_context(|| format!("cannot read {}", a.points.display()))?;
    let mut out = create(&a.out)?;
    let header: Vec<String> = (1..=d).map(|i| format!("x{i}")).chain((1..=d).map(|i| format!("v{i}"))).collect();
    writeln!(out, "{}", header.join(","))?;
    for (lineno, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let x = match parse_vector(line, "point") {
            Ok(x) => x,
            Err(_) if lineno == 0 => continue, // header
            Err(e) => bail!("{}: line {}: {e}", a.points.display(), lineno + 1),
        };
        if x.len() != d {
            bail!("{}: line {}: {} values, model dimension is {d}", a.points.display(), lineno + 1, x.len());
        }
        let v = model.velocity(&x)?;
        let row: Vec<String> = x.iter().chain(v.iter()).map(|v| format!("{v}")).collect();
        writeln!(out, "{}", row.join(","))?;
    }
    Ok(())
}

fn ds_plot(a: &PlotArgs) -> anyhow::Result<()> {
    let (_, model) = load_model(&a.model)?;
    let demos = if a.demos.is_empty() { None } else { Some(read_demo_files(&a.demos)?) };
    match (a.kind, &model) {
        (PlotKind::Streamlines, LoadedModel::Dynamics(m)) => plot_streamlines(m, demos.as_ref(), &a.out)?,
        (PlotKind::Streamlines, _) => bail!("{}: streamlines need a dynamics model", a.model.display()),
        (PlotKind::Regression, LoadedModel::Dynamics(m)) => {
            plot_regression(RegressionSource::Dynamics(m), demos.as_ref(), a.input, a.output, &a.out)?
        }
        (PlotKind::Regression, LoadedModel::Coupling(c)) => {
            let pairs = match &demos {
                Some(all) if !a.master.is_empty() && !a.slave.is_empty() => {
                    let m = shift_to_end(&select_columns(all, &a.master, "master")?);
                    let s = shift_to_end(&select_columns(all, &a.slave, "slave")?);
                    Some(coupling_data(&m, &s, &c.psi(), 1)?)
                }
                Some(_) => bail!("a coupling regression plot with --demos needs --master and --slave"),
                None => None,
            };
            plot_regression(RegressionSource::Coupling(c, pairs.as_ref()), None, 0, a.output, &a.out)?
        }
        (PlotKind::Regression, LoadedModel::Posture(_)) => {
            bail!("{}: regression plots of posture models are not implemented", a.model.display())
        }
    }
    eprintln!("wrote {}", a.out.display());
    Ok(())
}
