//! What the planner is built from, for the node and for `cds_reach plan`: the three models
//! of the forward model (the arm: [`crate::plan::IkArm`]).

use std::path::Path;

use super::prediction::{PredictionSettings, ReachPredictor};
use crate::data::model_file::{load_coupling, load_dynamics};
use crate::types::Gains;

/// The forward model from the gaze DS, eye→arm coupling and arm DS files.
pub fn predictor(gaze: &Path, eye_arm: &Path, arm: &Path, gains: Gains) -> anyhow::Result<ReachPredictor> {
    let (_, gaze) = load_dynamics(gaze)?;
    let (_, coupling) = load_coupling(eye_arm)?;
    let (_, arm) = load_dynamics(arm)?;
    Ok(ReachPredictor::new(gaze, coupling, arm, gains, PredictionSettings::default())?)
}
