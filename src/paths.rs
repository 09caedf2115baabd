//! Where the checkout's files are: config, URDF, models, the venv.

use std::path::PathBuf;

/// The repository root: `CDS_REACH_ROOT` if set, else the folder this crate was built from.
pub fn repo_root() -> PathBuf {
    std::env::var_os("CDS_REACH_ROOT").map(PathBuf::from).unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")))
}

/// `config/` under the repository root.
pub fn config_dir() -> PathBuf {
    repo_root().join("config")
}

/// The venv's Python interpreter made by `launch_scripts/setup.sh`.
pub fn venv_python() -> PathBuf {
    repo_root().join(".venv").join("bin").join("python")
}

/// `path` as given if it is absolute or exists from here, else under the repository root
/// (so `config/…` works from any working directory).
pub fn resolve(path: &str) -> PathBuf {
    let p = PathBuf::from(path);
    if p.is_absolute() || p.exists() {
        p
    } else {
        repo_root().join(p)
    }
}
