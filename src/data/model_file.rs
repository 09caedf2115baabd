//! Versioned model files (YAML or JSON) for `config/models/`; format described
//! in `docs/model_format.md`. Loading repeats every check a fitted model passed,
//! including the SEDS stability check for dynamics models.

use std::path::Path;

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::ds::coupling::{Coupling, CouplingFn};
use crate::ds::diffeomorphism::{LocalTranslation, LocalTranslations};
use crate::ds::dynamics::DynamicsModel;
use crate::ds::error::{CdsError, Result};
use crate::ds::gmm::Gmm;
use crate::ds::lyapunov::LyapunovMetric;
use crate::ds::posture::PostureModel;

pub const FORMAT: &str = "cds_reach.gmm_model";
pub const VERSION: u32 = 1;

/// Largest `‖E[ξ_slave | Ψ = 0]‖` of a coupling, in slave standard deviations.
pub const MAX_COUPLING_OFFSET: f64 = 0.25;

/// What the GMM encodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelKind {
    /// `P(ξ, ξ̇)` learned by SEDS; inputs ξ (relative to `attractor`), outputs ξ̇.
    Dynamics,
    /// `P(Ψ(ξ_master), ξ_slave)` learned by EM.
    Coupling,
    /// `P(x, q)` rest posture (seed 002 §3.3).
    Posture,
}

/// Names and unit of one side (input or output) of the regression.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StatePart {
    pub names: Vec<String>,
    pub unit: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StateDefinition {
    pub description: String,
    pub input: StatePart,
    pub output: StatePart,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CouplingSpec {
    /// Ψ as written in the file (`norm`, `identity`, `component:<i>`), parsed on read.
    #[serde(with = "psi_text")]
    pub psi: CouplingFn,
    pub master_dim: usize,
}

/// Ψ written as its text form (`norm`, `component:1`) rather than serde's tagged form.
mod psi_text {
    use serde::{de::Error, Deserialize, Deserializer, Serializer};

    use crate::ds::coupling::CouplingFn;

    pub fn serialize<S: Serializer>(psi: &CouplingFn, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(psi)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<CouplingFn, D::Error> {
        String::deserialize(d)?.parse().map_err(D::Error::custom)
    }
}

/// How a model was fitted; for a [`CvScore`] also what its score measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FitObjective {
    /// SEDS, likelihood objective; CV score: held-out reproduction RMSE.
    Likelihood,
    /// SEDS, MSE objective; CV score: held-out reproduction RMSE.
    #[default]
    Mse,
    /// EM (couplings, posture).
    Em,
    /// The CV score of an EM fit: negative mean held-out log-likelihood per point.
    EmHeldoutNll,
}

impl std::fmt::Display for FitObjective {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FitObjective::Likelihood => f.write_str("likelihood"),
            FitObjective::Mse => f.write_str("mse"),
            FitObjective::Em => f.write_str("em"),
            FitObjective::EmHeldoutNll => f.write_str("em_heldout_nll"),
        }
    }
}

/// Priors (K), means (K × D) and covariances (K × D × D, row-major), inputs first.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GmmData {
    pub priors: Vec<f64>,
    pub means: Vec<Vec<f64>>,
    pub covariances: Vec<Vec<Vec<f64>>>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CvScore {
    pub k: usize,
    pub objective: FitObjective,
    /// Lower is better. SEDS (`objective` mse/likelihood): mean reproduction RMSE
    /// over held-out demonstrations (state units); EM (`em_heldout_nll`): negative
    /// mean held-out log-likelihood per point.
    pub score: f64,
    /// SEDS's iteration budget of this candidate (the optimiser setting of the grid).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_iter: Option<u64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct TrainingMetadata {
    pub data_hash: String,
    pub data_source: String,
    pub n_demos: usize,
    pub n_points: usize,
    pub k: usize,
    /// `likelihood`, `mse` (SEDS) or `em`.
    pub objective: FitObjective,
    #[serde(default)]
    pub cv_scores: Vec<CvScore>,
    /// `min_k −λ_max(Aᵏ + Aᵏᵀ)` (dynamics only).
    #[serde(default)]
    pub stability_margin: Option<f64>,
    pub train_seconds: f64,
    pub tool: String,
    /// The L-BFGS iteration budget of the refinement on the demonstrations' reproduction
    /// (`src/learn/seds/reproduction.rs`) the model is the result of (it may have converged
    /// sooner); absent: SEDS's fit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub refinement_iterations: Option<u64>,
}

/// The whole file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelFile {
    pub format: String,
    pub version: u32,
    pub kind: ModelKind,
    pub name: String,
    pub state: StateDefinition,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub attractor: Option<Vec<f64>>,
    /// Dynamics only, optional: P of the model's Lyapunov function `V = ξᵀPξ`, d rows of d
    /// (absent: P = I, SEDS's own).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lyapunov: Option<Vec<Vec<f64>>>,
    /// Dynamics only, optional: the diffeomorphism φ the mixture was learned in, its locally
    /// weighted translations in order (absent: none, the mixture is over the states).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub warp: Option<Vec<WarpData>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coupling: Option<CouplingSpec>,
    pub gmm: GmmData,
    pub training: TrainingMetadata,
}

/// The `lyapunov` field of a dynamics model's file.
pub struct LyapunovRows;

impl LyapunovRows {
    /// P's rows; none for P = I (the field is then left out).
    pub fn of(metric: &LyapunovMetric) -> Option<Vec<Vec<f64>>> {
        let p = metric.matrix();
        (!metric.is_euclidean()).then(|| p.row_iter().map(|r| r.iter().copied().collect()).collect())
    }

    /// The metric of the rows (d of d), checked.
    pub fn parse(rows: &[Vec<f64>], d: usize) -> Result<LyapunovMetric> {
        if rows.len() != d {
            return Err(CdsError::Dimension { what: "lyapunov (rows of P)".into(), expected: d, got: rows.len() });
        }
        for (r, row) in rows.iter().enumerate() {
            if row.len() != d {
                return Err(CdsError::Dimension { what: format!("lyapunov[{r}]"), expected: d, got: row.len() });
            }
        }
        LyapunovMetric::from_matrix(&DMatrix::from_fn(d, d, |r, c| rows[r][c]), "lyapunov")
    }
}

/// One translation of the `warp` field: `ψ(y) = y + exp(−ρ²|y − c|²) v` over the state
/// relative to the attractor ([`crate::ds::diffeomorphism`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WarpData {
    pub center: Vec<f64>,
    pub vector: Vec<f64>,
    pub rho: f64,
}

impl WarpData {
    /// The field of φ; none for the identity (the field is then left out).
    pub fn of(warp: &LocalTranslations) -> Option<Vec<WarpData>> {
        (!warp.terms().is_empty()).then(|| {
            warp.terms()
                .iter()
                .map(|t| WarpData {
                    center: t.center.iter().copied().collect(),
                    vector: t.vector.iter().copied().collect(),
                    rho: t.rho,
                })
                .collect()
        })
    }

    /// φ of the field (d-dimensional), checked ([`LocalTranslations::new`]).
    pub fn parse(terms: &[WarpData], d: usize) -> Result<LocalTranslations> {
        let terms = terms
            .iter()
            .map(|t| LocalTranslation {
                center: DVector::from_column_slice(&t.center),
                vector: DVector::from_column_slice(&t.vector),
                rho: t.rho,
            })
            .collect();
        LocalTranslations::new(d, terms, "warp")
    }
}

/// A loaded and checked model.
#[derive(Debug, Clone)]
pub enum LoadedModel {
    Dynamics(DynamicsModel),
    Coupling(Coupling),
    Posture(PostureModel),
}

impl GmmData {
    pub fn from_gmm(g: &Gmm) -> Self {
        Self {
            priors: g.priors.clone(),
            means: g.means.iter().map(|m| m.iter().copied().collect()).collect(),
            covariances: g
                .covariances
                .iter()
                .map(|c| (0..c.nrows()).map(|r| (0..c.ncols()).map(|q| c[(r, q)]).collect()).collect())
                .collect(),
        }
    }

    /// Shape-checked conversion (errors name the part).
    pub fn to_gmm(&self) -> Result<Gmm> {
        let k = self.priors.len();
        let d = self.means.first().map_or(0, |m| m.len());
        for (c, m) in self.means.iter().enumerate() {
            if m.len() != d {
                return Err(CdsError::Dimension { what: format!("gmm.means[{c}]"), expected: d, got: m.len() });
            }
        }
        if self.covariances.len() != k {
            return Err(CdsError::Dimension {
                what: "gmm.covariances (number of components)".into(),
                expected: k,
                got: self.covariances.len(),
            });
        }
        let mut covs = Vec::with_capacity(k);
        for (c, s) in self.covariances.iter().enumerate() {
            if s.len() != d {
                return Err(CdsError::Dimension {
                    what: format!("gmm.covariances[{c}] rows"),
                    expected: d,
                    got: s.len(),
                });
            }
            for (r, row) in s.iter().enumerate() {
                if row.len() != d {
                    return Err(CdsError::Dimension {
                        what: format!("gmm.covariances[{c}][{r}]"),
                        expected: d,
                        got: row.len(),
                    });
                }
            }
            covs.push(DMatrix::from_fn(d, d, |r, q| s[r][q]));
        }
        Gmm::new(self.priors.clone(), self.means.iter().map(|m| DVector::from_column_slice(m)).collect(), covs, "gmm")
    }
}

impl ModelFile {
    /// Checks the header, shapes and semantics, and builds the runtime model.
    pub fn to_model(&self) -> Result<LoadedModel> {
        if self.format != FORMAT {
            return Err(CdsError::InvalidArgument {
                name: "format".into(),
                reason: format!("'{}' is not '{FORMAT}'", self.format),
            });
        }
        if self.version != VERSION {
            return Err(CdsError::InvalidArgument {
                name: "version".into(),
                reason: format!("{} is not supported (expected {VERSION})", self.version),
            });
        }
        let gmm = self.gmm.to_gmm()?;
        let (ni, no) = (self.state.input.names.len(), self.state.output.names.len());
        if ni + no != gmm.dim() {
            return Err(CdsError::Dimension {
                what: "state.input.names + state.output.names".into(),
                expected: gmm.dim(),
                got: ni + no,
            });
        }
        match self.kind {
            ModelKind::Dynamics => {
                let a = self.attractor.as_ref().ok_or_else(|| CdsError::InvalidArgument {
                    name: "attractor".into(),
                    reason: "missing for a dynamics model".into(),
                })?;
                if ni != no || a.len() != ni {
                    return Err(CdsError::Dimension {
                        what: "attractor / state of a dynamics model".into(),
                        expected: ni,
                        got: a.len(),
                    });
                }
                let lyapunov = match &self.lyapunov {
                    Some(rows) => LyapunovRows::parse(rows, ni)?,
                    None => LyapunovMetric::euclidean(ni),
                };
                let model = DynamicsModel::with_lyapunov(gmm, DVector::from_column_slice(a), lyapunov, "gmm")?;
                Ok(LoadedModel::Dynamics(match &self.warp {
                    Some(terms) => model.with_warp(WarpData::parse(terms, ni)?)?,
                    None => model,
                }))
            }
            ModelKind::Coupling => {
                let spec = self.coupling.as_ref().ok_or_else(|| CdsError::InvalidArgument {
                    name: "coupling".into(),
                    reason: "missing for a coupling model".into(),
                })?;
                let psi = spec.psi;
                let p = psi.output_dim(spec.master_dim)?;
                if p != ni {
                    return Err(CdsError::Dimension {
                        what: "state.input.names (Ψ dimension)".into(),
                        expected: p,
                        got: ni,
                    });
                }
                let coupling = Coupling::new(gmm, psi, spec.master_dim, "gmm")?;
                // Algorithm 1: the slave reaches its attractor only if ξ̃ = 0 when the master is there
                let offset = coupling.relative_offset_at_origin();
                if !(offset <= MAX_COUPLING_OFFSET) {
                    return Err(CdsError::InvalidArgument {
                        name: "coupling".into(),
                        reason: format!(
                            "E[slave | Psi = 0] is {offset:.3} slave standard deviations from 0 (at most \
                             {MAX_COUPLING_OFFSET}): the slave would never reach its attractor"
                        ),
                    });
                }
                Ok(LoadedModel::Coupling(coupling))
            }
            ModelKind::Posture => Ok(LoadedModel::Posture(PostureModel::new(&gmm, ni)?)),
        }
    }

    pub fn to_yaml(&self) -> Result<String> {
        serde_yaml::to_string(self).map_err(|e| CdsError::Parse { path: "<model>".into(), message: e.to_string() })
    }

    /// Writes YAML, or JSON when the extension is `.json`.
    /// Writes the file, only if it loads as a model (shapes, stability, a coupling through
    /// the origin: a file no node would accept is never written), and whole: into a temporary
    /// file beside it, then renamed over `path`, so that a failure leaves the old file as it was.
    pub fn save(&self, path: &Path) -> Result<()> {
        self.to_model().map_err(|e| e.in_file(path))?;
        let text = if is_json(path) {
            serde_json::to_string_pretty(self)
                .map_err(|e| CdsError::Parse { path: path.into(), message: e.to_string() })?
        } else {
            self.to_yaml()?
        };
        write_whole(path, &text)
    }

    /// Parses a file without building the model.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| CdsError::Io { path: path.into(), source })?;
        Self::parse(&text, is_json(path)).map_err(|e| match e {
            CdsError::Parse { message, .. } => CdsError::Parse { path: path.into(), message },
            other => other.in_file(path),
        })
    }

    pub fn parse(text: &str, json: bool) -> Result<Self> {
        if json {
            serde_json::from_str(text).map_err(|e| CdsError::Parse { path: "<model>".into(), message: e.to_string() })
        } else {
            serde_yaml::from_str(text).map_err(|e| CdsError::Parse { path: "<model>".into(), message: e.to_string() })
        }
    }
}

fn is_json(path: &Path) -> bool {
    path.extension().and_then(|e| e.to_str()).map(|e| e.eq_ignore_ascii_case("json")).unwrap_or(false)
}

/// Reads, checks and builds a model; every error names the file.
pub fn load_model(path: &Path) -> Result<(ModelFile, LoadedModel)> {
    let file = ModelFile::read(path)?;
    let model = file.to_model().map_err(|e| e.in_file(path))?;
    Ok((file, model))
}

/// Loads a file that must hold a dynamics model.
pub fn load_dynamics(path: &Path) -> Result<(ModelFile, DynamicsModel)> {
    match load_model(path)? {
        (f, LoadedModel::Dynamics(m)) => Ok((f, m)),
        (f, _) => Err(CdsError::InvalidArgument {
            name: "kind".into(),
            reason: format!("{:?} model, a dynamics model is needed", f.kind),
        }
        .in_file(path)),
    }
}

/// Loads a file that must hold a coupling model.
pub fn load_coupling(path: &Path) -> Result<(ModelFile, Coupling)> {
    match load_model(path)? {
        (f, LoadedModel::Coupling(m)) => Ok((f, m)),
        (f, _) => Err(CdsError::InvalidArgument {
            name: "kind".into(),
            reason: format!("{:?} model, a coupling model is needed", f.kind),
        }
        .in_file(path)),
    }
}

/// Default state definition for a d-dimensional dynamics model.
pub fn dynamics_state(d: usize, unit: &str, description: &str) -> StateDefinition {
    StateDefinition {
        description: description.into(),
        input: StatePart { names: (1..=d).map(|i| format!("xi{i}")).collect(), unit: unit.into() },
        output: StatePart { names: (1..=d).map(|i| format!("dxi{i}")).collect(), unit: format!("{unit}/s") },
    }
}

/// Writes `text` to `path` whole: into a temporary file beside it, then renamed over `path`,
/// so that a failure leaves the old file as it was.
pub fn write_whole(path: &Path, text: &str) -> Result<()> {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("file");
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    std::fs::write(&tmp, text).map_err(|source| CdsError::Io { path: tmp.clone(), source })?;
    std::fs::rename(&tmp, path).map_err(|source| {
        let _ = std::fs::remove_file(&tmp);
        CdsError::Io { path: path.into(), source }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ds::stability::tests_support::stable_linear_gmm;

    fn dynamics_file() -> ModelFile {
        let gmm = stable_linear_gmm();
        ModelFile {
            format: FORMAT.into(),
            version: VERSION,
            kind: ModelKind::Dynamics,
            name: "test".into(),
            state: dynamics_state(2, "mm", "test state"),
            attractor: Some(vec![0.5, -1.0]),
            lyapunov: None,
            warp: None,
            coupling: None,
            gmm: GmmData::from_gmm(&gmm),
            training: TrainingMetadata {
                data_hash: "fnv1a64:0".into(),
                k: 1,
                objective: FitObjective::Mse,
                stability_margin: Some(2.0),
                ..Default::default()
            },
        }
    }

    #[test]
    fn yaml_and_json_round_trip_exactly() {
        let f = dynamics_file();
        let dir = std::env::temp_dir().join(format!("cds_model_rt_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for name in ["m.yaml", "m.json"] {
            let p = dir.join(name);
            f.save(&p).unwrap();
            let (back, model) = load_model(&p).unwrap();
            assert_eq!(back, f, "{name}");
            let LoadedModel::Dynamics(m) = model else { panic!("kind") };
            let v = m.velocity(&[1.5, 0.0]).unwrap();
            let orig = DynamicsModel::new(f.gmm.to_gmm().unwrap(), DVector::from_vec(vec![0.5, -1.0]), "x").unwrap();
            assert_eq!(v, orig.velocity(&[1.5, 0.0]).unwrap());
        }
    }

    /// [`dynamics_file`] with A = [[−1, 5], [0, −1]]: eigenvalues −1, −1 but A + Aᵀ
    /// indefinite, so unstable under V = |ξ|² and stable under the P of AᵀP + PA = −I.
    fn sheared_file() -> ModelFile {
        let mut f = dynamics_file();
        let mut gmm = f.gmm.to_gmm().unwrap();
        let sxx = gmm.covariances[0].view((0, 0), (2, 2)).into_owned();
        let a = DMatrix::from_row_slice(2, 2, &[-1.0, 5.0, 0.0, -1.0]);
        let svx = &a * &sxx;
        gmm.covariances[0].view_mut((2, 0), (2, 2)).copy_from(&svx);
        gmm.covariances[0].view_mut((0, 2), (2, 2)).copy_from(&svx.transpose());
        let svv = &a * &sxx * a.transpose() + DMatrix::identity(2, 2) * 0.1;
        gmm.covariances[0].view_mut((2, 2), (2, 2)).copy_from(&svv);
        let mx = gmm.means[0].rows(0, 2).into_owned();
        gmm.means[0].rows_mut(2, 2).copy_from(&(&a * mx));
        f.gmm = GmmData::from_gmm(&gmm);
        f
    }

    #[test]
    fn unstable_model_file_is_refused_naming_file_and_component() {
        let f = sheared_file();
        let p = std::env::temp_dir().join(format!("cds_unstable_{}.yaml", std::process::id()));
        // written by hand (`save` refuses it), as a user could edit a file
        assert!(f.save(&p).is_err(), "save refuses an unstable model");
        std::fs::write(&p, f.to_yaml().unwrap()).unwrap();
        let err = load_model(&p).unwrap_err().to_string();
        assert!(err.contains("cds_unstable") && err.contains("component 0") && err.contains("unstable"), "{err}");
    }

    #[test]
    fn a_model_stable_under_its_lyapunov_matrix_loads_and_a_matrix_that_is_not_positive_definite_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("weighted.yaml");
        let mut f = sheared_file();
        f.lyapunov = Some(vec![vec![0.5, 1.25], vec![1.25, 6.75]]);
        f.save(&p).unwrap();
        let (back, model) = load_model(&p).unwrap();
        assert_eq!(back, f);
        let LoadedModel::Dynamics(m) = model else { panic!("kind") };
        assert!((m.margin().0 - 1.0).abs() < 1e-9, "AᵀP + PA = −I: margin 1, got {:?}", m.margin());
        f.lyapunov = Some(vec![vec![0.5, 1.25], vec![1.25, 1.0]]);
        std::fs::write(&p, f.to_yaml().unwrap()).unwrap();
        let err = load_model(&p).unwrap_err().to_string();
        assert!(
            err.contains("weighted.yaml") && err.contains("lyapunov") && err.contains("positive definite"),
            "{err}"
        );
    }

    #[test]
    fn a_warp_round_trips_through_the_file_and_one_that_is_not_a_diffeomorphism_is_refused_by_name() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("warped.yaml");
        let mut f = dynamics_file();
        let term = |rho: f64| WarpData { center: vec![0.2, -0.1], vector: vec![0.3, 0.4], rho };
        f.warp = Some(vec![term(1.5), term(0.5)]);
        f.save(&p).unwrap();
        let (back, model) = load_model(&p).unwrap();
        assert_eq!(back, f);
        let LoadedModel::Dynamics(m) = model else { panic!("kind") };
        assert_eq!(m.warp().terms().len(), 2);
        assert_eq!(WarpData::of(m.warp()), f.warp);
        // ρ|v| = 2.5 · 0.5 = 1.25 > e^½/√2: not invertible
        f.warp = Some(vec![term(2.5)]);
        std::fs::write(&p, f.to_yaml().unwrap()).unwrap();
        let err = load_model(&p).unwrap_err().to_string();
        assert!(err.contains("warped.yaml") && err.contains("warp") && err.contains("diffeomorphism"), "{err}");
        f.warp = Some(vec![WarpData { center: vec![0.2], ..term(0.5) }]);
        std::fs::write(&p, f.to_yaml().unwrap()).unwrap();
        let err = load_model(&p).unwrap_err().to_string();
        assert!(err.contains("warped.yaml") && err.contains("translation 0"), "{err}");
    }

    #[test]
    fn a_file_that_would_not_load_is_not_written_and_the_old_one_stays() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("eye_arm_coupling.yaml");
        let (_, good) = crate::data::starter_models::starter_set()
            .unwrap()
            .into_iter()
            .find(|(n, _)| *n == "eye_arm_coupling.yaml")
            .unwrap();
        good.save(&path).unwrap();
        let before = std::fs::read_to_string(&path).unwrap();
        // E[slave | Ψ = 0] = 1 m with a 5 cm deviation: the arm would never reach its attractor
        let mut bad = good.clone();
        bad.gmm.means[0][1] = 1.0;
        let e = bad.save(&path).unwrap_err();
        assert!(e.to_string().contains("would never reach its attractor"), "{e}");
        assert_eq!(std::fs::read_to_string(&path).unwrap(), before, "the old file is untouched");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names.len(), 1, "no temporary file left: {names:?}");
    }

    #[test]
    fn wrong_shapes_are_refused_with_the_part_named() {
        let mut f = dynamics_file();
        f.gmm.covariances[0][2].pop();
        let err = f.to_model().unwrap_err().to_string();
        assert!(err.contains("gmm.covariances[0][2]"), "{err}");
        let mut f = dynamics_file();
        f.attractor = Some(vec![0.0]);
        assert!(f.to_model().unwrap_err().to_string().contains("attractor"));
        let mut f = dynamics_file();
        f.version = 7;
        assert!(f.to_model().unwrap_err().to_string().contains("version"));
        assert!(ModelFile::parse("format: [", false).is_err());
    }
}
