//! Simulator errors, naming the file, field, joint or object at fault.

use std::path::PathBuf;

use thiserror::Error;

#[derive(Debug, Error)]
pub enum SimError {
    #[error("cannot read scene {file}: {source}")]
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
}
