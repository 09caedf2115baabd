//! The LASA handwriting data set (30 shapes × 7 demos of 1000 points, 2-D, mm),
//! read from the CSV files written by `peers/lasa_to_csv.py` (the original
//! MATLAB v5 files hold cell arrays of structs, which the `matfile` crate
//! cannot read).

use std::path::{Path, PathBuf};

use crate::data::demonstration::trajectory::DemoSet;
use crate::data::demonstration::trajectory_csv::read_demo_csv;
use crate::ds::error::{CdsError, Result};

/// Shape names listed in `<dir>/shapes.txt`.
pub fn lasa_shapes(dir: &Path) -> Result<Vec<String>> {
    let path = dir.join("shapes.txt");
    let text = std::fs::read_to_string(&path).map_err(|source| CdsError::Io { path: path.clone(), source })?;
    let shapes: Vec<String> = text.lines().map(str::trim).filter(|l| !l.is_empty()).map(String::from).collect();
    if shapes.is_empty() {
        return Err(CdsError::Parse { path, message: "no shape names".into() });
    }
    Ok(shapes)
}

/// Path of one shape's CSV.
pub fn lasa_shape_path(dir: &Path, shape: &str) -> PathBuf {
    dir.join(format!("{shape}.csv"))
}

/// Demonstrations of one shape.
pub fn load_lasa_shape(dir: &Path, shape: &str) -> Result<DemoSet> {
    read_demo_csv(&lasa_shape_path(dir, shape))
}
