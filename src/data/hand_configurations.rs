//! The hand configurations of a learned set (seed 002 §3.3, Algorithm 1): the hand DS's
//! attractor while the palm passes an obstacle and at the grasp, each the mean of the
//! demonstrations' hands at the end of those segments (`extract::hand_configurations`).
//! `train models` writes them beside the models (`config/models/hand_configurations.yaml`);
//! `forward_planner` puts them in the segments it sends (parameter `hand_configurations`).
//!
//! ```yaml
//! format: cds_reach_hand_configurations
//! version: 1
//! source: synthesised (seed 1), 104 trials
//! joints: [r_hand_finger, r_thumb_oppose, …]   # robot::names::RIGHT_HAND, in that order
//! unit: rad
//! passing: [0.0, 0.6, …]              # null: no demonstration passed an obstacle
//! grasp: [0.06, 0.88, …]
//! ```

use crate::types::HAND_DOF;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::ds::error::{CdsError, Result};
use crate::robot::names::RIGHT_HAND;

/// The `format` field of a hand-configurations file.
pub const FORMAT: &str = "cds_reach_hand_configurations";
/// The `version` field this build reads and writes.
pub const VERSION: u32 = 1;
/// The joint angles a configuration may hold [rad]: the range of the planner's `hand_preshape`
/// and `hand_grasp` parameters (every iCub hand joint lies within it).
pub const ANGLE_RANGE: (f64, f64) = (-0.5, 3.5);

/// The two hand configurations of a set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HandConfigurations {
    pub format: String,
    pub version: u32,
    /// Where they were learned from.
    pub source: String,
    /// The joints, [`RIGHT_HAND`] in that order.
    pub joints: Vec<String>,
    pub unit: String,
    /// While the palm passes an obstacle (None: no demonstration passed one).
    #[serde(default)]
    pub passing: Option<Vec<f64>>,
    /// At the grasp.
    pub grasp: Vec<f64>,
}

impl HandConfigurations {
    pub fn new(source: &str, passing: Option<[f64; HAND_DOF]>, grasp: [f64; HAND_DOF]) -> Self {
        HandConfigurations {
            format: FORMAT.into(),
            version: VERSION,
            source: source.into(),
            joints: RIGHT_HAND.iter().map(|j| j.to_string()).collect(),
            unit: "rad".into(),
            passing: passing.map(|p| p.to_vec()),
            grasp: grasp.to_vec(),
        }
    }

    /// The passing configuration, if any, and the grasp, checked: the format and version,
    /// the joints by name and order, nine finite angles in [`ANGLE_RANGE`] each.
    pub fn configurations(&self) -> Result<(Option<[f64; HAND_DOF]>, [f64; HAND_DOF])> {
        let bad = |message: String| CdsError::Parse { path: "<hand configurations>".into(), message };
        if self.format != FORMAT || self.version != VERSION {
            return Err(bad(format!(
                "format {:?} version {}: expected {FORMAT:?} version {VERSION}",
                self.format, self.version
            )));
        }
        if self.unit != "rad" {
            return Err(bad(format!("unit {:?}: expected \"rad\"", self.unit)));
        }
        if let Some(i) = (0..9).find(|&i| self.joints.get(i).map(String::as_str) != Some(RIGHT_HAND[i])) {
            return Err(bad(format!(
                "joints: entry {i} is {:?}, expected {:?} (the iCub hand joints in order: {})",
                self.joints.get(i),
                RIGHT_HAND[i],
                RIGHT_HAND.join(", ")
            )));
        }
        if self.joints.len() != HAND_DOF {
            return Err(bad(format!("joints: {} names, expected 9", self.joints.len())));
        }
        let angles = |field: &str, v: &[f64]| -> Result<[f64; HAND_DOF]> {
            let a: [f64; HAND_DOF] =
                v.try_into().map_err(|_| bad(format!("{field}: {} angles, expected {HAND_DOF}", v.len())))?;
            match a.iter().position(|x| !(ANGLE_RANGE.0..=ANGLE_RANGE.1).contains(x)) {
                Some(i) => Err(bad(format!(
                    "{field}: {} ({}) is {} rad, outside [{}, {}]",
                    i, RIGHT_HAND[i], a[i], ANGLE_RANGE.0, ANGLE_RANGE.1
                ))),
                None => Ok(a),
            }
        };
        let passing = self.passing.as_deref().map(|p| angles("passing", p)).transpose()?;
        Ok((passing, angles("grasp", &self.grasp)?))
    }

    /// Parses YAML without checking the configurations.
    pub fn parse(text: &str) -> Result<Self> {
        serde_yaml::from_str(text)
            .map_err(|e| CdsError::Parse { path: "<hand configurations>".into(), message: e.to_string() })
    }

    /// Reads and checks a file; the error names it.
    pub fn load(path: &Path) -> Result<(Option<[f64; HAND_DOF]>, [f64; HAND_DOF])> {
        let text = std::fs::read_to_string(path).map_err(|source| CdsError::Io { path: path.into(), source })?;
        Self::parse(&text).and_then(|file| file.configurations()).map_err(|e| match e {
            CdsError::Parse { message, .. } => CdsError::Parse { path: path.into(), message },
            other => other.in_file(path),
        })
    }

    /// Writes the file, only if it checks, and whole (see [`crate::data::model_file::write_whole`]).
    pub fn save(&self, path: &Path) -> Result<()> {
        self.configurations().map_err(|e| e.in_file(path))?;
        let text =
            serde_yaml::to_string(self).map_err(|e| CdsError::Parse { path: path.into(), message: e.to_string() })?;
        crate::data::model_file::write_whole(path, &text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::grasp::{HAND_GRASP, HAND_OPEN};

    fn dir() -> tempfile::TempDir {
        tempfile::tempdir().expect("tempdir")
    }

    #[test]
    fn a_written_file_reads_back_the_same_configurations() {
        let d = dir();
        let path = d.path().join("hand_configurations.yaml");
        HandConfigurations::new("test", Some(HAND_OPEN), HAND_GRASP).save(&path).unwrap();
        assert_eq!(HandConfigurations::load(&path).unwrap(), (Some(HAND_OPEN), HAND_GRASP));
        HandConfigurations::new("test", None, HAND_GRASP).save(&path).unwrap();
        assert_eq!(HandConfigurations::load(&path).unwrap(), (None, HAND_GRASP));
    }

    #[test]
    fn a_bad_file_is_refused_with_the_file_and_the_field() {
        let d = dir();
        let path = d.path().join("bad.yaml");
        let good = serde_yaml::to_string(&HandConfigurations::new("test", Some(HAND_OPEN), HAND_GRASP)).unwrap();
        let cases = [
            (good.replace("version: 1", "version: 2"), "version 2"),
            (good.replace("r_thumb_oppose", "r_oppose"), "joints: entry 1"),
            (good.replacen("- 0.06", "- .nan", 1), "grasp: 0"),
            (good.replacen("- 0.06", "- 7.0", 1), "outside"),
            (good.replacen("grasp:", "grasp_:", 1), "missing field `grasp`"),
            ("passing: [1, 2".to_string(), "bad.yaml"),
        ];
        for (text, wanted) in cases {
            std::fs::write(&path, &text).unwrap();
            let err = HandConfigurations::load(&path).unwrap_err().to_string();
            assert!(err.contains("bad.yaml") && err.contains(wanted), "{wanted}: {err}");
        }
        let missing = HandConfigurations::load(&d.path().join("none.yaml")).unwrap_err().to_string();
        assert!(missing.contains("none.yaml"), "{missing}");
    }

    #[test]
    fn a_bad_configuration_is_never_written() {
        let d = dir();
        let path = d.path().join("hand_configurations.yaml");
        let mut grasp = HAND_GRASP;
        grasp[3] = f64::NAN;
        assert!(HandConfigurations::new("test", None, grasp).save(&path).is_err());
        assert!(!path.exists());
    }
}
