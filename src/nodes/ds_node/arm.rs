//! `arm_ds`'s core: `ξa` = palm − current arm goal (the via point of segment 1, the grasp
//! pose of segment 2, the lift), one DS level, then palm IK for `goal + ξa` with a rest
//! posture, warm-started from the last command (seed 002 §3.3).
//!
//! The rest posture is the posture the reach started from (so the hand keeps the orientation
//! it had: palm-position IK leaves it free), or, with a posture model `P(q | x)` (q: torso
//! pitch, torso yaw, shoulder abduction, shoulder flexion), `E[q | x]` at the new palm
//! position for those four joints, held with a higher weight. With a hand orientation (the
//! segment's: the palm frame of the planner's grasp from the side it chose, its parameter
//! `grasp_orientation` the one place the grasp's orientation is set), the IK turns the hand
//! toward it as far as the palm position leaves it free, ahead of the rest posture: a grasp
//! holds only for the hand orientation it was made for. A segment without one leaves the hand
//! free (or to the solver's own orientation, if it was built with one).

use nalgebra::{Point3, SVector, UnitQuaternion, Vector3};

use super::level::DsLevel;
use super::node::Embodiment;
use crate::ds::posture::PostureModel;
use crate::nodes::first_command::Need;
use crate::robot::icub::REACH_DOF;
use crate::robot::rest_posture::POSTURE_JOINTS;
use crate::robot::{IkOutcome, IkSolver, OrientationTask};
use crate::types::Segment;

/// Rest weight of the joints a posture model sets (the others keep 1).
const POSTURE_WEIGHT: f64 = 4.0;

/// What the arm core takes each cycle.
#[derive(Debug, Clone, Copy, Default)]
pub struct ArmInputs {
    /// The palm goal of the current segment.
    pub goal: Option<Point3<f64>>,
    /// ξ̃a from the eye→arm coupling.
    pub desired: Option<Vector3<f64>>,
    /// Measured torso + right arm joints (reach-chain order).
    pub joints: Option<SVector<f64, REACH_DOF>>,
    /// The segment's hand orientation (None: the node's own, if any).
    pub hand_orientation: Option<UnitQuaternion<f64>>,
}

/// What it gives back.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ArmCommand {
    /// Torso + arm joints for `goal + ξa`.
    Move { q: SVector<f64, REACH_DOF>, palm_target: Point3<f64> },
    /// `goal + ξa` is out of reach: the nearest posture, and by how much it misses (m).
    OutOfReach { q: SVector<f64, REACH_DOF>, palm_target: Point3<f64>, distance: f64 },
}

/// The arm DS node between cycles.
pub struct ArmCore {
    pub level: DsLevel<3>,
    solver: IkSolver<REACH_DOF>,
    rest: Option<SVector<f64, REACH_DOF>>,
    posture: Option<PostureModel>,
    goal: Option<Point3<f64>>,
    last_q: Option<SVector<f64, REACH_DOF>>,
    /// The node's own hand orientation (the solver's at construction), for segments without one.
    own_orientation: Option<OrientationTask>,
}

impl ArmCore {
    /// `rest`: a fixed rest posture, or None for the posture the reach starts from.
    pub fn new(
        level: DsLevel<3>,
        solver: IkSolver<REACH_DOF>,
        rest: Option<SVector<f64, REACH_DOF>>,
        posture: Option<PostureModel>,
    ) -> Self {
        let mut solver = solver;
        if posture.is_some() {
            for &j in &POSTURE_JOINTS {
                solver.rest_weights[j] = POSTURE_WEIGHT;
            }
        }
        let own_orientation = solver.orientation;
        ArmCore { level, solver, rest, posture, goal: None, last_q: None, own_orientation }
    }

    /// The current goal.
    pub fn goal(&self) -> Option<Point3<f64>> {
        self.goal
    }

    /// One control cycle of `dt` seconds.
    pub fn step(&mut self, inputs: &ArmInputs, dt: f64) -> Option<ArmCommand> {
        if let Some(d) = inputs.desired {
            self.level.set_desired(d);
        }
        let goal = inputs.goal?;
        match (self.goal, self.level.state()) {
            (Some(old), Some(_)) if old != goal => self.level.shift_goal(&(goal - old)),
            (_, None) => {
                let q = inputs.joints?;
                let palm = self.solver.chain.fk(&q).translation.vector;
                self.level.reset(palm - goal.coords);
                self.last_q = Some(q);
                self.rest.get_or_insert(q);
            }
            _ => {}
        }
        self.goal = Some(goal);
        self.solver.orientation = match inputs.hand_orientation {
            Some(hand) => {
                Some(OrientationTask { target: hand, ..self.own_orientation.unwrap_or(OrientationTask::new(hand)) })
            }
            None => self.own_orientation,
        };
        let xi = *self.level.step(dt)?;
        let palm_target = goal + xi;
        let start = self.last_q.or(inputs.joints)?;
        let rest = self.rest_for(&palm_target, &start);
        let outcome = self.solver.solve(&palm_target, &start, &rest);
        self.last_q = Some(*outcome.q());
        Some(match outcome {
            IkOutcome::Reached { q, .. } => ArmCommand::Move { q, palm_target },
            IkOutcome::Unreachable { q, distance, .. } => ArmCommand::OutOfReach { q, palm_target, distance },
        })
    }

    fn rest_for(&self, palm: &Point3<f64>, start: &SVector<f64, REACH_DOF>) -> SVector<f64, REACH_DOF> {
        let mut rest = self.rest.unwrap_or(*start);
        if let Some(model) = &self.posture {
            let mut q = [0.0; 4];
            model.rest_posture_into(palm.coords.as_slice(), &mut q);
            if q.iter().all(|v| v.is_finite()) {
                for (k, &j) in POSTURE_JOINTS.iter().enumerate() {
                    rest[j] = q[k];
                }
            }
        }
        rest
    }
}

/// The arm DS node's own part ([`Embodiment`]): the segment's palm goal and hand orientation,
/// the eye→arm coupling's ξ̃a, the measured torso and arm; a palm target out of reach is said
/// once (the arm goes to the nearest posture).
pub struct ArmEmbodiment {
    pub core: ArmCore,
    inputs: ArmInputs,
    said_out_of_reach: bool,
}

impl ArmEmbodiment {
    pub fn new(core: ArmCore) -> Self {
        ArmEmbodiment { core, inputs: ArmInputs::default(), said_out_of_reach: false }
    }
}

impl Embodiment for ArmEmbodiment {
    /// ξ̃a.
    type Master = Vector3<f64>;
    /// Torso + right arm joints, reach-chain order.
    type Reading = SVector<f64, REACH_DOF>;
    /// Torso + right arm joints, reach-chain order.
    type Command = SVector<f64, REACH_DOF>;
    const MASTER: &'static str = "/cds/arm_desired";
    const HOLDING: &'static str = "the arm stops";

    fn take_segment(&mut self, s: &Segment) {
        (self.inputs.goal, self.inputs.hand_orientation) = (Some(s.palm_goal), s.hand_orientation);
    }

    fn take_master(&mut self, desired: Vector3<f64>) {
        self.inputs.desired = Some(desired);
    }

    fn take_reading(&mut self, q: SVector<f64, REACH_DOF>) {
        self.inputs.joints = Some(q);
    }

    fn needs(&self) -> Vec<Need> {
        vec![
            Need { what: "/planner/segment", has: self.inputs.goal.is_some() },
            Need { what: "/cds/arm_desired", has: self.inputs.desired.is_some() },
            Need { what: "/icub/joint_states", has: self.inputs.joints.is_some() },
        ]
    }

    fn step(&mut self, dt: f64, said: &mut Vec<String>) -> Option<SVector<f64, REACH_DOF>> {
        Some(match self.core.step(&self.inputs, dt)? {
            ArmCommand::Move { q, .. } => q,
            ArmCommand::OutOfReach { q, palm_target, distance } => {
                if !std::mem::replace(&mut self.said_out_of_reach, true) {
                    said.push(format!("palm target {palm_target} is out of reach by {distance:.3} m: nearest posture"));
                }
                q
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::model_file::LoadedModel;
    use crate::data::starter_models::starter_set;
    use crate::robot::grasp::Grasp;
    use crate::robot::rest_posture::default_rest;
    use crate::robot::{Icub, IkSettings};
    use crate::types::Gains;

    fn core(own: UnitQuaternion<f64>) -> ArmCore {
        let (_, file) = starter_set().expect("starter").into_iter().find(|(n, _)| *n == "arm_ds.yaml").expect("arm");
        let Ok(LoadedModel::Dynamics(arm)) = file.to_model() else { panic!("arm DS") };
        let level = DsLevel::new(arm.to_fixed().expect("3-D"), Gains::default(), 1e-3);
        let mut solver = IkSolver::new(
            Icub::load_default().expect("urdf").right_reach_chain().expect("chain"),
            IkSettings::default(),
        );
        solver.orientation = Some(OrientationTask::new(own));
        ArmCore::new(level, solver, None, None)
    }

    /// The hand orientation the commands of `cycles` cycles toward `goal` end in.
    fn hand_after(core: &mut ArmCore, hand: Option<UnitQuaternion<f64>>, cycles: usize) -> UnitQuaternion<f64> {
        let q0 = default_rest();
        let goal = Some(core.solver.chain.fk(&q0).translation.vector.into());
        let mut q = q0;
        for _ in 0..cycles {
            let inputs = ArmInputs { goal, desired: Some(Vector3::zeros()), joints: Some(q), hand_orientation: hand };
            if let Some(ArmCommand::Move { q: next, .. } | ArmCommand::OutOfReach { q: next, .. }) =
                core.step(&inputs, 0.01)
            {
                q = next;
            }
        }
        core.solver.chain.fk(&q).rotation
    }

    #[test]
    fn a_segments_hand_orientation_takes_the_place_of_the_nodes_own_and_gives_it_back() {
        let own = Grasp::default().hand;
        let turned = Grasp::default().turned(-0.5).hand;
        let mut c = core(own);
        let with_segment = hand_after(&mut c, Some(turned), 200);
        assert!(with_segment.angle_to(&turned) < 0.5 * own.angle_to(&turned), "turned toward the segment's");
        let without = hand_after(&mut c, None, 200);
        assert!(without.angle_to(&own) < without.angle_to(&turned), "back toward the node's own");
    }
}
