//! The forward model of seed 002 (§3.2 end, line 383): the eye–arm part of the CDS rolled
//! out from the current state toward the grasp target until both DS reach their
//! attractors, giving the predicted palm path that the planner checks for collisions.
//!
//! Per step of Δt (Algorithm 1 without the hand): `ξe ← ξe + f_e(ξe) Δt`,
//! `ξ̃a = E[ξa | Ψ(ξe)]`, `ξa ← ξa + α f_a(β (ξa − ξ̃a)) Δt`; the palm is `goal + ξa`.

use nalgebra::{DVector, Point3};

use crate::ds::cascade::{CdsChain, SlaveLevel};
use crate::ds::coupling::Coupling;
use crate::ds::dynamics::DynamicsModel;
use crate::ds::error::{CdsError, Result};
use crate::types::{Gains, RetinalError};

/// Integration settings of the prediction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PredictionSettings {
    /// Step (s).
    pub dt: f64,
    /// Longest prediction (steps).
    pub max_steps: usize,
    /// The palm counts as arrived within this distance of the goal (m).
    pub arm_tolerance: f64,
    /// Keep every n-th predicted point (the first and the last are always kept).
    pub keep_every: usize,
}

impl Default for PredictionSettings {
    fn default() -> Self {
        PredictionSettings { dt: 0.01, max_steps: 2000, arm_tolerance: 1e-3, keep_every: 5 }
    }
}

/// The eye → arm chain used for prediction.
#[derive(Debug, Clone)]
pub struct ReachPredictor {
    chain: CdsChain,
    pub settings: PredictionSettings,
}

impl ReachPredictor {
    pub fn new(
        gaze: DynamicsModel,
        eye_arm: Coupling,
        arm: DynamicsModel,
        gains: Gains,
        settings: PredictionSettings,
    ) -> Result<Self> {
        // The prediction's states are a retinal error (2-D) and a palm offset (3-D).
        for (what, model, expected) in [("gaze DS", &gaze, 2), ("arm DS", &arm, 3)] {
            if model.dim() != expected {
                return Err(CdsError::Dimension {
                    what: format!("forward model's {what}"),
                    expected,
                    got: model.dim(),
                });
            }
        }
        let level = SlaveLevel { coupling: eye_arm, ds: arm, gains, tolerance: settings.arm_tolerance };
        Ok(ReachPredictor { chain: CdsChain::new(gaze, 1e-3, vec![level])?, settings })
    }

    /// The predicted palm path from `palm` to `goal`, the gaze starting at retinal error
    /// `eye` of the goal's object. Ends at the goal.
    pub fn predict(&self, eye: RetinalError, palm: Point3<f64>, goal: Point3<f64>) -> Vec<Point3<f64>> {
        let mut state = self.chain.zero_state();
        state[0] = DVector::from_column_slice(eye.px.as_slice());
        state[1] = DVector::from_column_slice((palm - goal).as_slice());
        let s = self.settings;
        let mut path = Vec::with_capacity(s.max_steps / s.keep_every.max(1) + 2);
        path.push(palm);
        for step in 1..=s.max_steps {
            let done = self.chain.step(&mut state, s.dt);
            let p = goal + nalgebra::Vector3::new(state[1][0], state[1][1], state[1][2]);
            if !p.coords.iter().all(|v| v.is_finite()) {
                break;
            }
            if step % s.keep_every.max(1) == 0 {
                path.push(p);
            }
            if done || state[1].norm() < s.arm_tolerance {
                break;
            }
        }
        path.push(goal);
        path
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::data::model_file::LoadedModel;
    use crate::data::starter_models::starter_set;

    pub(crate) fn starter_predictor() -> ReachPredictor {
        let mut models = std::collections::HashMap::new();
        for (name, file) in starter_set().unwrap() {
            models.insert(name, file.to_model().unwrap());
        }
        let dynamics = |n: &str| match models.get(n) {
            Some(LoadedModel::Dynamics(d)) => d.clone(),
            _ => panic!("{n}"),
        };
        let coupling = match models.get("eye_arm_coupling.yaml") {
            Some(LoadedModel::Coupling(c)) => c.clone(),
            _ => panic!("coupling"),
        };
        ReachPredictor::new(
            dynamics("gaze_ds.yaml"),
            coupling,
            dynamics("arm_ds.yaml"),
            Gains::default(),
            PredictionSettings::default(),
        )
        .unwrap()
    }

    #[test]
    fn models_of_other_dimensions_than_a_retinal_error_and_a_palm_offset_are_refused() {
        let mut models = std::collections::HashMap::new();
        for (name, file) in starter_set().unwrap() {
            models.insert(name, file.to_model().unwrap());
        }
        let (Some(LoadedModel::Dynamics(arm)), Some(LoadedModel::Coupling(c))) =
            (models.get("arm_ds.yaml"), models.get("eye_arm_coupling.yaml"))
        else {
            panic!("starter models")
        };
        // the 3-D arm DS in the gaze's place (before: an index panic in the first step)
        let e =
            ReachPredictor::new(arm.clone(), c.clone(), arm.clone(), Gains::default(), PredictionSettings::default())
                .unwrap_err();
        assert!(e.to_string().contains("gaze DS") && e.to_string().contains('2'), "{e}");
    }

    #[test]
    fn the_prediction_runs_from_the_palm_to_the_goal() {
        let p = starter_predictor();
        let palm = Point3::new(-0.25, 0.22, 0.0);
        let goal = Point3::new(-0.25, 0.0, 0.0);
        let path = p.predict(RetinalError::new(nalgebra::Vector2::new(-80.0, 10.0)), palm, goal);
        assert_eq!(path[0], palm);
        assert_eq!(*path.last().unwrap(), goal);
        assert!(path.len() > 10);
        // a linear arm DS with no coupling pull: the straight line
        assert!(path.iter().all(|q| (q.x + 0.25).abs() < 1e-9 && q.z.abs() < 1e-9));
        assert!(path.windows(2).all(|w| w[1].y <= w[0].y + 1e-12), "monotone toward the goal");
    }
}
