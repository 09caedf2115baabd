//! `hand_ds`'s core: `ξh` = the nine hand joints − the hand goal (the obstacle-passing
//! preshape in a via segment, the grasp in the target segment), one DS level, and the
//! command `goal + ξh` within the joint limits.

use nalgebra::SVector;

use super::level::DsLevel;
use crate::types::HAND_DOF;

/// What the hand core takes each cycle.
#[derive(Debug, Clone, Copy, Default)]
pub struct HandInputs {
    pub goal: Option<SVector<f64, HAND_DOF>>,
    /// ξ̃h from the arm→hand coupling.
    pub desired: Option<SVector<f64, HAND_DOF>>,
    /// Measured hand joints.
    pub joints: Option<SVector<f64, HAND_DOF>>,
}

/// The hand DS node between cycles.
pub struct HandCore {
    pub level: DsLevel<HAND_DOF>,
    lower: SVector<f64, HAND_DOF>,
    upper: SVector<f64, HAND_DOF>,
    goal: Option<SVector<f64, HAND_DOF>>,
}

impl HandCore {
    pub fn new(level: DsLevel<HAND_DOF>, lower: SVector<f64, HAND_DOF>, upper: SVector<f64, HAND_DOF>) -> Self {
        HandCore { level, lower, upper, goal: None }
    }

    pub fn goal(&self) -> Option<&SVector<f64, HAND_DOF>> {
        self.goal.as_ref()
    }

    /// One control cycle; the hand joint command.
    pub fn step(&mut self, inputs: &HandInputs, dt: f64) -> Option<SVector<f64, HAND_DOF>> {
        if let Some(d) = inputs.desired {
            self.level.set_desired(d);
        }
        let goal = inputs.goal?;
        match (self.goal, self.level.state()) {
            (Some(old), Some(_)) if old != goal => self.level.shift_goal(&(goal - old)),
            (_, None) => self.level.reset(inputs.joints? - goal),
            _ => {}
        }
        self.goal = Some(goal);
        let xi = *self.level.step(dt)?;
        Some((goal + xi).zip_zip_map(&self.lower, &self.upper, |q, lo, hi| q.clamp(lo, hi)))
    }
}
