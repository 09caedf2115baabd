//! What the planner is built from, for the node and for `cds_reach plan`: the three models
//! of the forward model and the arm's reachability by palm IK.

use std::path::Path;

use nalgebra::Point3;

use super::core::Reachability;
use super::prediction::{PredictionSettings, ReachPredictor};
use crate::data::model_file::{load_coupling, load_dynamics};
use crate::robot::icub::REACH_DOF;
use crate::robot::rest_posture::default_rest;
use crate::robot::{Icub, IkSettings, IkSolver};
use crate::types::Gains;

/// The forward model from the gaze DS, eye→arm coupling and arm DS files.
pub fn predictor(gaze: &Path, eye_arm: &Path, arm: &Path, gains: Gains) -> anyhow::Result<ReachPredictor> {
    let (_, gaze) = load_dynamics(gaze)?;
    let (_, coupling) = load_coupling(eye_arm)?;
    let (_, arm) = load_dynamics(arm)?;
    Ok(ReachPredictor::new(gaze, coupling, arm, gains, PredictionSettings::default())?)
}

/// Reachability of a palm position by the torso + right arm (palm IK from the rest posture).
pub struct IkReachability {
    solver: IkSolver<REACH_DOF>,
    /// Misses below this count as reached (m).
    pub tolerance: f64,
}

impl IkReachability {
    pub fn new(icub: &Icub) -> anyhow::Result<Self> {
        Ok(IkReachability { solver: IkSolver::new(icub.right_reach_chain()?, IkSettings::default()), tolerance: 0.005 })
    }
}

impl Reachability for IkReachability {
    fn check(&self, palm_goal: &Point3<f64>) -> Result<(), f64> {
        let rest = default_rest();
        let d = self.solver.solve(palm_goal, &rest, &rest).distance();
        if d <= self.tolerance {
            Ok(())
        } else {
            Err(d)
        }
    }
}
