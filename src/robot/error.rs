//! Errors of the kinematics layer: each names the file, element or joint at fault.

use std::path::PathBuf;

/// Everything that can go wrong when loading the model or calling the kinematics
/// with user data.
#[derive(Debug, thiserror::Error)]
pub enum KinError {
    #[error("cannot read URDF file {file}: {reason}")]
    UrdfRead { file: PathBuf, reason: String },
    #[error("URDF file {file} is not valid URDF XML: {message}")]
    UrdfParse { file: PathBuf, message: String },
    #[error("URDF file {file}, {element}: {message}")]
    UrdfElement { file: PathBuf, element: String, message: String },
    #[error("unknown link \"{link}\" (not in the robot model)")]
    UnknownLink { link: String },
    #[error("unknown joint \"{joint}\" (known joints of this chain: {known})")]
    UnknownJoint { joint: String, known: String },
    #[error("link \"{base}\" is not an ancestor of link \"{tip}\": no serial chain between them")]
    NoChain { base: String, tip: String },
    #[error("chain {base} -> {tip}: mimic joint \"{joint}\" follows \"{leader}\", which is not in the chain")]
    MimicOutsideChain { base: String, tip: String, joint: String, leader: String },
    #[error("{what}: expected {expected} values, got {got}")]
    WrongLength { what: String, expected: usize, got: usize },
    #[error("{what} is not a finite number ({value})")]
    NotFinite { what: String, value: f64 },
    #[error("{what}: {message}")]
    BadInput { what: String, message: String },
    #[error("unknown chain \"{name}\" (known: {known})")]
    UnknownChain { name: String, known: String },
}

/// Refuses NaN and infinities in user data, naming the offending item.
pub fn ensure_finite(what: &str, value: f64) -> Result<f64, KinError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(KinError::NotFinite { what: what.to_string(), value })
    }
}
