//! What the planner knows of the world between its cycles, from its three inputs: the latest
//! object estimates (`/vision/objects`), the palm from the joint states (`/icub/joint_states`,
//! forward kinematics of the reach chain) and whether the hand DS is at its attractor
//! (`/cds/hand_state`). The node's shell and `cds_reach replay planner` feed it the same way,
//! so a replayed bag makes the core's inputs as the node made them.

use nalgebra::{Point3, SVector};

use super::{retinal_error, seen_objects};
use crate::msgs::cds_reach_msgs::{DsState, ObjectEstimates};
use crate::msgs::sensor_msgs::JointState;
use crate::nodes::ds_node::adapter::joints;
use crate::nodes::forward_planner::core::{PlannerInputs, SeenObject};
use crate::robot::{names, FixedChain, REACH_DOF};

/// The most objects one message brings to the planner (a scene holds a handful; a flood of
/// labels from the network is cut here).
pub const MAX_OBJECTS: usize = 64;

/// How the estimates become objects (ROS parameters of `forward_planner`).
#[derive(Debug, Clone, PartialEq)]
pub struct IntakeSettings {
    pub target_label: String,
    /// Vision's point lies this far above an object's volume centre (m).
    pub silhouette_offset: f64,
    /// Radius and height of the target, and of every other object (m).
    pub target_size: [f64; 2],
    pub obstacle_size: [f64; 2],
}

/// The latest of each input.
pub struct PlannerIntake {
    settings: IntakeSettings,
    chain: FixedChain<REACH_DOF>,
    reach_joints: [&'static str; REACH_DOF],
    estimates: ObjectEstimates,
    palm: Option<Point3<f64>>,
    hand_at_goal: bool,
}

impl PlannerIntake {
    pub fn new(settings: IntakeSettings, chain: FixedChain<REACH_DOF>) -> Self {
        PlannerIntake {
            settings,
            chain,
            reach_joints: names::right_reach(),
            // no estimates at all (vision not up, or silent) is the target unseen
            estimates: ObjectEstimates::default(),
            palm: None,
            hand_at_goal: false,
        }
    }

    pub fn objects(&mut self, estimates: ObjectEstimates) {
        self.estimates = estimates;
    }

    /// The palm, when the message names every joint of the reach chain with a finite position.
    pub fn joint_state(&mut self, js: &JointState) {
        if let Some(q) = joints::<REACH_DOF>(js, &self.reach_joints) {
            self.palm = Some(Point3::from(self.chain.fk(&SVector::from(q)).translation.vector));
        }
    }

    pub fn hand_state(&mut self, hand: &DsState) {
        self.hand_at_goal = hand.attractor_reached;
    }

    pub fn palm(&self) -> Option<Point3<f64>> {
        self.palm
    }

    /// The objects with a fresh estimate, as volume centres with their sizes: the target and
    /// at most [`MAX_OBJECTS`] − 1 others, in the message's order.
    pub fn seen(&self) -> Vec<SeenObject> {
        let s = &self.settings;
        let size = |label: &str| if label == s.target_label { s.target_size } else { s.obstacle_size };
        let mut objects = seen_objects(&self.estimates, s.silhouette_offset, size);
        if objects.len() > MAX_OBJECTS {
            let target = objects.iter().position(|o| o.label == s.target_label);
            let kept_target = target.map(|i| objects.remove(i));
            objects.truncate(MAX_OBJECTS - usize::from(kept_target.is_some()));
            objects.extend(kept_target);
        }
        objects
    }

    /// The core's inputs with `objects` (from [`PlannerIntake::seen`]).
    pub fn inputs<'a>(&self, objects: &'a [SeenObject]) -> PlannerInputs<'a> {
        PlannerInputs {
            objects,
            palm: self.palm,
            eye: retinal_error(&self.estimates, &self.settings.target_label),
            hand_at_goal: self.hand_at_goal,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msgs::cds_reach_msgs::ObjectEstimate;
    use crate::msgs::geometry_msgs::Point;
    use crate::robot::Icub;

    #[test]
    fn a_message_of_three_hundred_labels_brings_the_target_and_sixty_three_others() {
        let settings = IntakeSettings {
            target_label: "target".into(),
            silhouette_offset: 0.0,
            target_size: [0.02, 0.12],
            obstacle_size: [0.02, 0.12],
        };
        let mut intake = PlannerIntake::new(settings, Icub::load_default().unwrap().right_reach_chain().unwrap());
        let estimate = |label: String| ObjectEstimate {
            label,
            status: ObjectEstimate::STATUS_OK,
            position: Point::new(-0.3, 0.0, 0.0),
            ..Default::default()
        };
        let mut objects: Vec<ObjectEstimate> = (0..300).map(|k| estimate(format!("flood_{k}"))).collect();
        objects.push(estimate("target".into()));
        intake.objects(ObjectEstimates { objects, ..Default::default() });
        let seen = intake.seen();
        assert_eq!(seen.len(), MAX_OBJECTS);
        assert!(seen.iter().any(|o| o.label == "target"), "the target is kept");
        assert_eq!(seen[0].label, "flood_0", "the others in the message's order");
    }
}
