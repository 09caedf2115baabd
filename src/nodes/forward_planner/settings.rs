//! The planner's settings (the ROS parameters of `forward_planner`, [`super::params`]).

use super::occlusion::OcclusionSettings;
use crate::plan::grasp_choice::GraspChoiceParams;
use crate::plan::TaggingParams;
use crate::robot::grasp::{Grasp, HAND_GRASP, HAND_OPEN};
use crate::types::HAND_DOF;

/// Settings (ROS parameters of `forward_planner`).
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerSettings {
    pub tagging: TaggingParams,
    /// Tag the objects in the predicted reach's way and pass them by via points (seed 002
    /// §3.3); `false`: every object is left untagged and the palm goes straight to the grasp
    /// (the study's condition without avoidance, seed 002 footnote 4).
    pub avoid_obstacles: bool,
    pub target_label: String,
    /// The grasp from its preferred side: palm goal relative to the target's volume centre
    /// and hand orientation.
    pub grasp: Grasp,
    /// From which other sides the grasp may be made.
    pub grasp_choice: GraspChoiceParams,
    pub lift_height: f64,
    pub switch_distance: f64,
    /// The closed hand starts the lift with the palm this near the grasp pose (m): the
    /// fingers closing on the glass push the palm off it (1.9 cm measured, beyond
    /// `switch_distance`, and the lift never began).
    pub lift_distance: f64,
    pub replan_distance: f64,
    pub hand_preshape: [f64; HAND_DOF],
    pub hand_grasp: [f64; HAND_DOF],
    /// Objects closer than this to the palm keep their position (m) ...
    pub hold_distance: f64,
    /// ... unless the estimate jumps by more than this along the table (in x, y) from one
    /// cycle to the next (m).
    pub jump_distance: f64,
    /// Objects this near the palm keep their position even when the estimate jumps (m).
    pub grasp_distance: f64,
}

impl Default for PlannerSettings {
    /// The values of `config/forward_planner.yaml`.
    fn default() -> Self {
        PlannerSettings {
            tagging: TaggingParams::default(),
            avoid_obstacles: true,
            target_label: "target".into(),
            grasp: Grasp::default(),
            grasp_choice: GraspChoiceParams::default(),
            lift_height: 0.05,
            switch_distance: 0.012,
            lift_distance: 0.03,
            replan_distance: 0.01,
            hand_preshape: HAND_OPEN,
            hand_grasp: HAND_GRASP,
            hold_distance: 0.12,
            jump_distance: 0.035,
            grasp_distance: 0.06,
        }
    }
}

impl PlannerSettings {
    /// Where vision's estimates are held near the hand.
    pub fn occlusion(&self) -> OcclusionSettings {
        OcclusionSettings {
            hold_distance: self.hold_distance,
            jump_distance: self.jump_distance,
            grasp_distance: self.grasp_distance,
        }
    }
}
