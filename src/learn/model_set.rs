//! Every model of `config/models/` from one recording (seed 002 §3.2.1, §3.3, §4.1): the
//! gaze, arm and hand DS with SEDS, each chosen by a 10-fold cross-validated grid over K and
//! the optimiser's settings (criterion, iteration budget) on the reproduction RMSE; the
//! eye→arm and arm→hand couplings with EM, K by held-out likelihood, Ψ = ‖·‖ (eye→arm: any of
//! §4.1's four, [`ModelSetConfig::eye_arm_psi`], compared by [`compare_eye_arm_psi`]); the
//! rest-posture model P(x, q) with EM, K by BIC; and the hand configurations of passing and
//! grasping. Deterministic: the same recording and settings give the same files.

use std::time::Instant;

use crate::data::demonstration::extract::{self, CouplingDemos, Level};
use crate::data::demonstration::trajectory::DemoSet;
use crate::data::demonstration::Recording;
use crate::data::model_file::{
    dynamics_state, CouplingSpec, CvScore, FitObjective, GmmData, LyapunovRows, ModelFile, ModelKind, StateDefinition,
    StatePart, TrainingMetadata, WarpData, FORMAT, VERSION,
};
use crate::ds::coupling::CouplingFn;
use crate::ds::error::{CdsError, Result};
use crate::learn::cv::{coupling_grid_search, grid_search, CouplingData};
use crate::learn::evaluate::score_reproduction;
use crate::learn::gmm::em::{fit_em, EmConfig};
use crate::learn::seds::fit::SedsConfig;
use crate::learn::seds::lyapunov::MetricConfig;
use crate::learn::seds::objective::Objective;
use crate::learn::train::{coupling_data, refine_dynamics, train_dynamics, DsTrainConfig, LyapunovChoice, Refinement};

const TOOL: &str = concat!("cds_reach ", env!("CARGO_PKG_VERSION"), " (train models)");

/// The grids and settings of a training run.
#[derive(Debug, Clone)]
pub struct ModelSetConfig {
    pub ds_ks: Vec<usize>,
    pub objectives: Vec<Objective>,
    pub max_iters: Vec<u64>,
    pub folds: usize,
    /// Every n-th sample of a DS demonstration, gaze, arm, hand (100 Hz recordings: a
    /// saccade lasts 4–6 samples and keeps them all; a reach and the hand's preshape over
    /// 1–2 s keep 10 Hz: the hand DS at every 2nd sample fitted no better, 0.59 vs 0.57 rad,
    /// in 5× the time).
    pub strides: [usize; 3],
    pub coupling_ks: Vec<usize>,
    /// Every n-th pair of a coupling's demonstrations (25 Hz).
    pub coupling_stride: usize,
    pub posture_ks: Vec<usize>,
    pub seed: u64,
    /// The Lyapunov function the gaze, arm and hand DS are made stable under (default: P
    /// estimated; for demonstrations that never move away from their goal, as the
    /// synthesised reaches, the estimate is P = I, SEDS's own).
    pub lyapunov: LyapunovChoice,
    /// The chosen gaze, arm and hand DS refined on their demonstrations' reproduction
    /// ([`refine_dynamics`]); None: as SEDS fitted them.
    pub refine: [Option<Refinement>; 3],
    /// Ψe of the eye→arm coupling (seed 002 §4.1 and ARCHITECTURE.md: ‖·‖; the others of
    /// §4.1's comparison to try them). The arm→hand coupling's Ψa is always ‖·‖.
    pub eye_arm_psi: CouplingFn,
}

impl Default for ModelSetConfig {
    fn default() -> Self {
        ModelSetConfig {
            ds_ks: vec![2, 3, 4],
            objectives: vec![Objective::Mse, Objective::Likelihood],
            max_iters: vec![100, 300],
            folds: 10,
            strides: [1, 10, 10],
            coupling_ks: vec![2, 3, 4, 5],
            coupling_stride: 4,
            posture_ks: vec![1, 2, 3, 4, 5],
            seed: 1,
            lyapunov: LyapunovChoice::Estimated(MetricConfig::default()),
            refine: [None, None, None],
            eye_arm_psi: CouplingFn::Norm,
        }
    }
}

/// What was learned for one model, for the report.
#[derive(Debug, Clone)]
pub struct ModelReport {
    pub file: &'static str,
    pub n_demos: usize,
    pub n_points: usize,
    pub k: usize,
    /// The chosen setting (objective and budget for a DS, `em` otherwise).
    pub setting: String,
    /// Reproduction RMSE of the training demonstrations (DS), mean absolute error of the
    /// regression (couplings, posture), in the model's units.
    pub error: f64,
    pub seconds: f64,
}

/// The trained set.
#[derive(Debug, Clone)]
pub struct ModelSet {
    pub files: Vec<(&'static str, ModelFile)>,
    pub reports: Vec<ModelReport>,
    /// Mean hand at the end of the via segments (None: no trial passes an obstacle).
    pub hand_passing: Option<[f64; 9]>,
    pub hand_grasp: Option<[f64; 9]>,
}

/// What the training steps are, for a progress bar: one per cross-validation fit and one per
/// final fit.
pub fn n_steps(cfg: &ModelSetConfig, recording: &Recording) -> u64 {
    let folds = cfg.folds.min(recording.trials.len().max(2)) as u64;
    let ds = (cfg.ds_ks.len() * cfg.objectives.len() * cfg.max_iters.len().max(1)) as u64 * folds + 1;
    let coupling = cfg.coupling_ks.len() as u64 * folds + 1;
    3 * ds + 2 * coupling + 1
}

fn unit(level: Level) -> &'static str {
    match level {
        Level::Gaze => "px",
        Level::Arm => "m",
        Level::Hand => "rad",
    }
}

fn metadata(
    source: &DemoSet,
    n_points: usize,
    k: usize,
    objective: FitObjective,
    cv: Vec<CvScore>,
    seconds: f64,
) -> TrainingMetadata {
    TrainingMetadata {
        data_hash: source.data_hash(),
        data_source: source.source.clone(),
        n_demos: source.demos.len(),
        n_points,
        k,
        objective,
        cv_scores: cv,
        stability_margin: None,
        train_seconds: seconds,
        tool: TOOL.into(),
        refinement_iterations: None,
    }
}

fn train_level(
    recording: &Recording,
    level: Level,
    cfg: &ModelSetConfig,
    progress: &mut dyn FnMut(&str),
) -> Result<(ModelFile, ModelReport)> {
    let start = Instant::now();
    let demos = extract::ds_demos(recording, level)?;
    let base = DsTrainConfig {
        seds: SedsConfig { em: EmConfig { seed: cfg.seed, ..Default::default() }, ..Default::default() },
        stride: cfg.strides[level as usize],
        lyapunov: cfg.lyapunov,
        ..Default::default()
    };
    let label = format!("{} DS", level.as_str());
    let scores =
        grid_search(&demos, &cfg.ds_ks, &cfg.objectives, &cfg.max_iters, cfg.folds, &base, || progress(&label))?;
    // the best-ranked candidate that trains on all demonstrations (SEDS can drive a
    // covariance singular on one data set and not on its folds)
    let mut last_error = CdsError::Optimisation(format!("{label}: empty grid"));
    let mut found = None;
    for candidate in scores.iter().filter(|s| s.score.is_finite()) {
        let mut c = base.clone();
        c.seds.k = candidate.k;
        c.seds.objective = candidate.objective.seds().unwrap_or(Objective::Mse);
        c.seds.max_iter = candidate.max_iter.unwrap_or(c.seds.max_iter);
        match train_dynamics(&demos, &c) {
            Ok(t) => {
                found = Some((candidate.clone(), c, t));
                break;
            }
            Err(e) => last_error = e,
        }
    }
    let (best, chosen, trained) = found.ok_or(last_error)?;
    let trained = match &cfg.refine[level as usize] {
        Some(refinement) => refine_dynamics(&trained, &demos, &chosen, refinement)?,
        None => trained,
    };
    let best = &best;
    progress(&label);
    let error = score_reproduction(&trained.model, &demos, 10)?.rmse;
    let file_name = match level {
        Level::Gaze => "gaze_ds.yaml",
        Level::Arm => "arm_ds.yaml",
        Level::Hand => "hand_ds.yaml",
    };
    let seconds = start.elapsed().as_secs_f64();
    let mut training =
        metadata(&demos, trained.n_train_points, best.k, chosen.seds.objective.into(), scores.clone(), seconds);
    training.stability_margin = Some(trained.model.margin().0);
    training.refinement_iterations = trained.refinement_iterations;
    let file = ModelFile {
        format: FORMAT.into(),
        version: VERSION,
        kind: ModelKind::Dynamics,
        name: file_name.trim_end_matches(".yaml").into(),
        state: dynamics_state(
            level.dim(),
            unit(level),
            &format!("{} state relative to its goal (seed 002 §3.2.1)", level.as_str()),
        ),
        attractor: Some(trained.model.attractor().iter().copied().collect()),
        lyapunov: LyapunovRows::of(trained.model.lyapunov()),
        warp: WarpData::of(trained.model.warp()),
        coupling: None,
        gmm: GmmData::from_gmm(trained.model.gmm()),
        training,
    };
    let report = ModelReport {
        file: file_name,
        n_demos: demos.demos.len(),
        n_points: trained.n_train_points,
        k: best.k,
        setting: format!(
            "{} × {} iterations{}",
            chosen.seds.objective,
            chosen.seds.max_iter,
            trained.refinement_iterations.map_or(String::new(), |n| format!(", refined × {n}"))
        ),
        error,
        seconds,
    };
    Ok((file, report))
}

fn train_coupling(
    demos: &CouplingDemos,
    file_name: &'static str,
    units: (&str, &str),
    psi: CouplingFn,
    cfg: &ModelSetConfig,
    progress: &mut dyn FnMut(&str),
) -> Result<(ModelFile, ModelReport)> {
    let start = Instant::now();
    let psi_dim = psi.output_dim(demos.master.dim)?;
    let data = CouplingData { master: &demos.master, slave: &demos.slave, psi, stride: cfg.coupling_stride };
    let em = EmConfig { seed: cfg.seed, ..Default::default() };
    let label = file_name.trim_end_matches(".yaml").replace('_', " ");
    let scores = coupling_grid_search(&data, &cfg.coupling_ks, cfg.folds, &em, || progress(&label))?;
    let joint = coupling_data(&demos.master, &demos.slave, &psi, cfg.coupling_stride)?;
    let slave_dim = demos.slave.dim;
    // the best-ranked K whose fit passes through the origin (the check of every load)
    let mut last_error = CdsError::Optimisation(format!("{label}: empty grid"));
    let mut chosen = None;
    for k in scores.iter().map(|s| s.k) {
        let file = match fit_em(&joint, &EmConfig { k, ..em.clone() }) {
            Ok(fit) => coupling_file(&fit.gmm, k, file_name, units, slave_dim, demos, &joint, &scores, psi, start),
            Err(e) => {
                last_error = e;
                continue;
            }
        };
        match file.to_model() {
            Ok(_) => {
                chosen = Some((k, file));
                break;
            }
            Err(e) => last_error = e,
        }
    }
    let (k, file) = chosen.ok_or_else(|| last_error.in_file(file_name))?;
    progress(&label);
    let gmm = file.gmm.to_gmm()?;
    let error = regression_error(&gmm, &joint, psi_dim)?;
    let report = ModelReport {
        file: file_name,
        n_demos: demos.master.demos.len(),
        n_points: joint.ncols(),
        k,
        setting: "em".into(),
        error,
        seconds: start.elapsed().as_secs_f64(),
    };
    Ok((file, report))
}

#[allow(clippy::too_many_arguments)]
fn coupling_file(
    gmm: &crate::ds::gmm::Gmm,
    k: usize,
    file_name: &str,
    units: (&str, &str),
    slave_dim: usize,
    demos: &CouplingDemos,
    joint: &nalgebra::DMatrix<f64>,
    scores: &[CvScore],
    psi: CouplingFn,
    start: Instant,
) -> ModelFile {
    // the joint data's rows: Ψ's, then the slave's
    let psi_dim = joint.nrows() - slave_dim;
    let description = match psi {
        CouplingFn::Norm => "P(|master|, slave), both relative to their goals (seed 002 §3.2.1)".to_string(),
        other => format!("P(Ψ(master), slave), Ψ = {other}, both relative to their goals (seed 002 §3.2.1)"),
    };
    ModelFile {
        format: FORMAT.into(),
        version: VERSION,
        kind: ModelKind::Coupling,
        name: file_name.trim_end_matches(".yaml").into(),
        state: StateDefinition {
            description,
            input: StatePart { names: (1..=psi_dim).map(|i| format!("psi{i}")).collect(), unit: units.0.into() },
            output: StatePart { names: (1..=slave_dim).map(|i| format!("slave{i}")).collect(), unit: units.1.into() },
        },
        attractor: None,
        lyapunov: None,
        warp: None,
        coupling: Some(CouplingSpec { psi, master_dim: demos.master.dim }),
        gmm: GmmData::from_gmm(gmm),
        training: metadata(
            &demos.slave,
            joint.ncols(),
            k,
            FitObjective::Em,
            scores.to_vec(),
            start.elapsed().as_secs_f64(),
        ),
    }
}

/// Mean absolute difference between E[out | in] and the data's outputs (the first `n_in`
/// rows are inputs): the point-to-point measure of seed 002 §4.1.
pub fn regression_error(gmm: &crate::ds::gmm::Gmm, data: &nalgebra::DMatrix<f64>, n_in: usize) -> Result<f64> {
    let gmr = crate::ds::gmr::Gmr::new(gmm, &(0..n_in).collect::<Vec<_>>(), &(n_in..gmm.dim()).collect::<Vec<_>>())?;
    let n_out = gmm.dim() - n_in;
    let mut out = vec![0.0; n_out];
    let mut total = 0.0;
    for c in 0..data.ncols() {
        let col: Vec<f64> = data.column(c).iter().copied().collect();
        gmr.predict_into(&col[..n_in], &mut out);
        total += out.iter().zip(&col[n_in..]).map(|(p, d)| (p - d).abs()).sum::<f64>() / n_out as f64;
    }
    Ok(total / data.ncols().max(1) as f64)
}

fn train_posture(recording: &Recording, cfg: &ModelSetConfig) -> Result<(ModelFile, ModelReport)> {
    let start = Instant::now();
    let data = extract::posture_data(recording, 5)?;
    let mut best: Option<(f64, usize, crate::ds::gmm::Gmm)> = None;
    for &k in &cfg.posture_ks {
        let Ok(fit) = fit_em(&data, &EmConfig { k, seed: cfg.seed, ..Default::default() }) else { continue };
        let bic = fit.gmm.bic(&data)?;
        if best.as_ref().is_none_or(|(b, _, _)| bic < *b) {
            best = Some((bic, k, fit.gmm));
        }
    }
    let (_, k, gmm) = best.ok_or_else(|| CdsError::EmFailed("no posture model could be fitted".into()))?;
    let error = regression_error(&gmm, &data, 3)?;
    let seconds = start.elapsed().as_secs_f64();
    let source = DemoSet::new(
        7,
        vec![crate::data::demonstration::trajectory::Demo {
            t: (0..data.ncols()).map(|i| i as f64).collect(),
            x: data.as_slice().to_vec(),
        }],
        recording.source.clone(),
    )?;
    let file = ModelFile {
        format: FORMAT.into(),
        version: VERSION,
        kind: ModelKind::Posture,
        name: "rest_posture".into(),
        state: StateDefinition {
            description: "P(x, q): palm position, then torso pitch, torso yaw, shoulder abduction, shoulder flexion (seed 002 §3.3)".into(),
            input: StatePart { names: vec!["palm_x".into(), "palm_y".into(), "palm_z".into()], unit: "m".into() },
            output: StatePart {
                names: ["torso_pitch", "torso_yaw", "r_shoulder_roll", "r_shoulder_pitch"].map(String::from).to_vec(),
                unit: "rad".into(),
            },
        },
        attractor: None,
        lyapunov: None,
        warp: None,
        coupling: None,
        gmm: GmmData::from_gmm(&gmm),
        training: metadata(&source, data.ncols(), k, FitObjective::Em, Vec::new(), seconds),
    };
    let report = ModelReport {
        file: "rest_posture.yaml",
        n_demos: recording.trials.len(),
        n_points: data.ncols(),
        k,
        setting: "em, K by BIC".into(),
        error,
        seconds,
    };
    Ok((file, report))
}

/// Trains the whole set; `progress` is called after every fit with what is being trained.
pub fn train_model_set(
    recording: &Recording,
    cfg: &ModelSetConfig,
    progress: &mut dyn FnMut(&str),
) -> Result<ModelSet> {
    let mut files = Vec::new();
    let mut reports = Vec::new();
    for level in [Level::Gaze, Level::Arm, Level::Hand] {
        let (f, r) = train_level(recording, level, cfg, progress)?;
        files.push((r.file, f));
        reports.push(r);
    }
    let (f, r) = train_coupling(
        &extract::eye_arm_demos(recording)?,
        "eye_arm_coupling.yaml",
        ("px", "m"),
        cfg.eye_arm_psi,
        cfg,
        progress,
    )?;
    files.push((r.file, f));
    reports.push(r);
    let (f, r) = train_coupling(
        &extract::arm_hand_demos(recording)?,
        "arm_hand_coupling.yaml",
        ("m", "rad"),
        CouplingFn::Norm,
        cfg,
        progress,
    )?;
    files.push((r.file, f));
    reports.push(r);
    let (f, r) = train_posture(recording, cfg)?;
    progress("rest posture");
    files.push((r.file, f));
    reports.push(r);
    let (hand_passing, hand_grasp) = extract::hand_configurations(recording);
    Ok(ModelSet { files, reports, hand_passing, hand_grasp })
}

/// One eye→arm coupling function scored by seed 002 §4.1's measure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PsiScore {
    pub psi: CouplingFn,
    /// Fitted on every demonstration, measured on them.
    pub training: f64,
    /// Each fold's demonstrations measured with the fit on the others (the cross-validation of
    /// §4.1's grid search), over all their points.
    pub held_out: f64,
}

/// The four eye→arm coupling functions of seed 002 §4.1 scored by its measure: the mean
/// absolute point-to-point difference between the demonstrated arm states and those the
/// coupling retrieves along each demonstration's gaze states (all with the same K), on the
/// training demonstrations and held out in `folds` folds. `progress(done, all)` after each of
/// the EM fits.
pub fn compare_eye_arm_psi(
    recording: &Recording,
    k: usize,
    folds: usize,
    seed: u64,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Vec<PsiScore>> {
    let demos = extract::eye_arm_demos(recording)?;
    let em = EmConfig { k, seed, ..Default::default() };
    let fit = |psi: CouplingFn, d: &CouplingDemos| -> Result<crate::ds::coupling::Coupling> {
        let (gmm, _) = crate::learn::train::train_coupling(&d.master, &d.slave, &psi, &em, 2)?;
        crate::ds::coupling::Coupling::new(gmm, psi, d.master.dim, "eye→arm")
    };
    let n = demos.master.demos.len();
    let candidates = [CouplingFn::Component(1), CouplingFn::Component(0), CouplingFn::Identity, CouplingFn::Norm];
    let folds = crate::learn::cv::folds(n, folds);
    let all = candidates.len() * (1 + folds.len());
    let mut done = 0;
    let mut out = Vec::new();
    for psi in candidates {
        let training = retrieval_error(&fit(psi, &demos)?, &demos);
        done += 1;
        progress(done, all);
        let (mut total, mut points) = (0.0, 0usize);
        for held in &folds {
            let rest: Vec<usize> = (0..n).filter(|i| !held.contains(i)).collect();
            let subset =
                |idx: &[usize]| CouplingDemos { master: demos.master.subset(idx), slave: demos.slave.subset(idx) };
            let (sum, m) = retrieval_differences(&fit(psi, &subset(&rest))?, &subset(held));
            total += sum;
            points += m;
            done += 1;
            progress(done, all);
        }
        out.push(PsiScore { psi, training, held_out: total / points.max(1) as f64 });
    }
    Ok(out)
}

/// Mean absolute difference between the slave states of `demos` and the coupling's
/// `ξ̃_s(ξ_m)` along them (seed 002 §4.1's measure), in slave units.
pub fn retrieval_error(coupling: &crate::ds::coupling::Coupling, demos: &CouplingDemos) -> f64 {
    let (total, n) = retrieval_differences(coupling, demos);
    total / n.max(1) as f64
}

/// The sum over the points of `demos` of the mean absolute difference over the slave's
/// coordinates (see [`retrieval_error`]), and the number of points.
fn retrieval_differences(coupling: &crate::ds::coupling::Coupling, demos: &CouplingDemos) -> (f64, usize) {
    let (dm, ds) = (demos.master.dim, demos.slave.dim);
    let mut out = vec![0.0; ds];
    let (mut total, mut n) = (0.0, 0usize);
    for (m, s) in demos.master.demos.iter().zip(&demos.slave.demos) {
        for i in 0..m.len() {
            coupling.desired_into(m.point(i, dm), &mut out);
            total += out.iter().zip(s.point(i, ds)).map(|(a, b)| (a - b).abs()).sum::<f64>() / ds as f64;
            n += 1;
        }
    }
    (total, n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::demonstration::synthesis::{synthesise, SynthesisConfig};
    use crate::data::model_file::LoadedModel;

    #[test]
    fn a_small_set_trains_loads_and_its_couplings_pass_through_the_origin() {
        // the human study's scenes and people: on a third of them the eye→arm coupling
        // missed the origin (0.29–0.58 SD at K 2–3), see the note of the issue
        let rec = synthesise(&SynthesisConfig::human_study(), || {}).unwrap();
        let cfg = ModelSetConfig {
            ds_ks: vec![1, 2],
            objectives: vec![Objective::Mse],
            max_iters: vec![60],
            folds: 2,
            posture_ks: vec![1, 2],
            ..Default::default()
        };
        let mut calls = 0u64;
        let set = train_model_set(&rec, &cfg, &mut |_| calls += 1).unwrap();
        assert_eq!(calls, n_steps(&cfg, &rec), "the progress bar's length is the number of fits");
        let names: Vec<&str> = set.files.iter().map(|(f, _)| *f).collect();
        assert_eq!(
            names,
            [
                "gaze_ds.yaml",
                "arm_ds.yaml",
                "hand_ds.yaml",
                "eye_arm_coupling.yaml",
                "arm_hand_coupling.yaml",
                "rest_posture.yaml"
            ]
        );
        for (file, model) in &set.files {
            // to_model checks stability and, for a coupling, E[slave | Ψ = 0] ≈ 0
            model.to_model().unwrap_or_else(|e| panic!("{file}: {e}"));
        }
        let arm = set.reports.iter().find(|r| r.file == "arm_ds.yaml").unwrap();
        assert!(arm.error < 0.05, "arm reproduction RMSE {} m", arm.error);
        assert!(set.hand_passing.is_some() && set.hand_grasp.is_some());
    }

    #[test]
    fn a_refined_arm_ds_reproduces_its_demonstrations_better_and_stays_stable() {
        let rec = synthesise(&SynthesisConfig::human_study(), || {}).unwrap();
        let cfg = ModelSetConfig {
            ds_ks: vec![2],
            objectives: vec![Objective::Mse],
            max_iters: vec![60],
            folds: 2,
            ..Default::default()
        };
        let refined_cfg = ModelSetConfig {
            refine: [None, Some(Refinement { iterations: 30, velocity_weight: 0.0, early_stopping: false }), None],
            ..cfg.clone()
        };
        let (_, fitted) = train_level(&rec, Level::Arm, &cfg, &mut |_| {}).unwrap();
        let (file, refined) = train_level(&rec, Level::Arm, &refined_cfg, &mut |_| {}).unwrap();
        assert!(
            refined.error < 0.95 * fitted.error,
            "reproduction RMSE {:.4} m refined vs {:.4} m fitted",
            refined.error,
            fitted.error
        );
        // the written file loads, which checks every component's stability under its P
        let text = file.to_yaml().unwrap();
        assert!(ModelFile::parse(&text, false).unwrap().to_model().is_ok(), "the refined arm DS loads as stable");
    }

    #[test]
    fn an_eye_arm_coupling_of_both_gaze_coordinates_is_written_as_such_and_a_missing_one_refused() {
        let rec = synthesise(&SynthesisConfig::human_study(), || {}).unwrap();
        let demos = extract::eye_arm_demos(&rec).unwrap();
        let cfg = ModelSetConfig { coupling_ks: vec![2], folds: 2, ..Default::default() };
        let (file, report) =
            train_coupling(&demos, "eye_arm_coupling.yaml", ("px", "m"), CouplingFn::Identity, &cfg, &mut |_| {})
                .unwrap();
        assert_eq!(file.coupling.as_ref().map(|c| c.psi), Some(CouplingFn::Identity));
        assert_eq!(file.state.input.names, ["psi1", "psi2"]);
        let LoadedModel::Coupling(c) = file.to_model().unwrap() else { panic!("a coupling") };
        // the report's error is the retrieval's, in the slave's unit (m), both gaze coordinates in
        assert!((report.error - retrieval_error(&c, &demos)).abs() < 0.01, "{} m", report.error);
        let refused = train_coupling(&demos, "x.yaml", ("px", "m"), CouplingFn::Component(2), &cfg, &mut |_| {});
        assert!(refused.is_err_and(|e| e.to_string().contains("component 2")));
    }

    #[test]
    fn the_four_eye_arm_coupling_functions_are_scored_on_their_training_demonstrations_and_held_out() {
        let rec = synthesise(&SynthesisConfig::human_study(), || {}).unwrap();
        let mut calls = Vec::new();
        let scores = compare_eye_arm_psi(&rec, 2, 3, 1, &mut |done, all| calls.push((done, all))).unwrap();
        assert_eq!(calls, (1..=16).map(|d| (d, 16)).collect::<Vec<_>>(), "4 × (1 + 3 folds) fits, each reported");
        let psis: Vec<String> = scores.iter().map(|p| p.psi.to_string()).collect();
        assert_eq!(psis, ["component:1", "component:0", "identity", "norm"]);
        for p in &scores {
            assert!(p.training.is_finite() && p.held_out.is_finite() && p.training > 0.0, "{p:?}");
            // demonstrations not fitted are retrieved differently from the fitted ones
            assert!((p.held_out - p.training).abs() > 1e-6, "{p:?}");
        }
    }
}
