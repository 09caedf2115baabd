//! Typed errors of the CDS math core. Every variant names the part at fault.

use std::path::PathBuf;

/// Everything that can go wrong when fitting, loading or running a CDS model.
#[derive(Debug, thiserror::Error)]
pub enum CdsError {
    #[error("{what}: expected dimension {expected}, got {got}")]
    Dimension { what: String, expected: usize, got: usize },

    #[error("{what}: non-finite value (NaN or Inf) at {location}")]
    NonFinite { what: String, location: String },

    #[error("{what}: {got} points, but at least {needed} are needed ({reason})")]
    TooFewPoints { what: String, got: usize, needed: usize, reason: String },

    #[error("demonstrations do not end at a common attractor: demo {demo} ends {distance:.4} from the mean end point (tolerance {tolerance:.4})")]
    NoCommonAttractor { demo: usize, distance: f64, tolerance: f64 },

    #[error("{what}: covariance of component {component} is not positive definite ({reason})")]
    SingularCovariance { what: String, component: usize, reason: String },

    #[error("{what}: invalid priors ({reason})")]
    InvalidPriors { what: String, reason: String },

    #[error(
        "{what}: component {component} is unstable: largest eigenvalue of A^T P + P A (P = I: A + A^T) is {max_eigenvalue:.3e} (must be < 0)"
    )]
    UnstableComponent { what: String, component: usize, max_eigenvalue: f64 },

    #[error("{what}: component {component} does not have its attractor at the origin: |b| = {b_norm:.3e} (tolerance {tolerance:.3e})")]
    AttractorOffset { what: String, component: usize, b_norm: f64, tolerance: f64 },

    #[error("invalid argument {name}: {reason}")]
    InvalidArgument { name: String, reason: String },

    #[error("EM failed: {0}")]
    EmFailed(String),

    #[error("optimisation failed: {0}")]
    Optimisation(String),

    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },

    #[error("{path}: {message}")]
    Parse { path: PathBuf, message: String },

    #[error("{path}: {source}")]
    InFile {
        path: PathBuf,
        #[source]
        source: Box<CdsError>,
    },
}

impl CdsError {
    /// Attach the file at fault to an error raised while validating its contents.
    pub fn in_file(self, path: impl Into<PathBuf>) -> CdsError {
        CdsError::InFile { path: path.into(), source: Box::new(self) }
    }
}

pub type Result<T> = std::result::Result<T, CdsError>;
