//! Simulator errors, naming the file, field, joint or object at fault.

use std::path::PathBuf;

use thiserror::Error;

use super::divergence::Divergence;
use super::workspace::Workspace;

#[derive(Debug, Error)]
pub enum SimError {
    #[error("cannot read scene {file} (a path, or the name of a file in config/scenes/)")]
    SceneIo { file: PathBuf, source: std::io::Error },
    #[error("scene {file}: {reason}")]
    Scene { file: PathBuf, reason: String },
    #[error("URDF {file}: {reason}")]
    Urdf { file: PathBuf, reason: String },
    #[error("MuJoCo model: {0}")]
    Model(String),
    #[error("unknown joint `{0}`")]
    UnknownJoint(String),
    #[error("joint `{joint}`: command {value} is not a finite number")]
    NotFinite { joint: String, value: f64 },
    #[error("unknown object `{object}`; the scene has {known:?}")]
    UnknownObject { object: String, known: Vec<String> },
    #[error("`{object}` would move to ({:.3}, {:.3}, {:.3}) m, outside the workspace ({workspace})", to[0], to[1], to[2])]
    OutsideWorkspace { object: String, to: [f64; 3], workspace: Workspace },
    #[error("{0}")]
    Diverged(Divergence),
}

impl SimError {
    /// The kind of error, for logging each kind once.
    pub fn kind(&self) -> &'static str {
        match self {
            SimError::SceneIo { .. } => "scene_io",
            SimError::Scene { .. } => "scene",
            SimError::Urdf { .. } => "urdf",
            SimError::Model(_) => "model",
            SimError::UnknownJoint(_) => "unknown_joint",
            SimError::NotFinite { .. } => "not_finite",
            SimError::UnknownObject { .. } => "unknown_object",
            SimError::OutsideWorkspace { .. } => "outside_workspace",
            SimError::Diverged(_) => "diverged",
        }
    }
}
