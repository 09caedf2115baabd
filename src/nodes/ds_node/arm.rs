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
//!
//! The hand turns with the reach, not before it ([`HandTurn`]): from the orientation it has
//! when a new one is asked for to the new one, by the share of the way to the goal done,
//! complete at [`TURNED_AT`] of it. Turned at once, the wrist swung 0.28 rad (pro-supination)
//! and 0.37 rad (pitch) in the reach's first 0.1 s (human_obs7, 2026-12-24); turned with the
//! reach, 0.13 and at most 0.19 rad over its first 0.3 s.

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
/// The hand has turned to a segment's orientation when this share of the way is done.
pub const TURNED_AT: f64 = 0.7;
/// A segment orientation this far from the one the hand turns to starts a new turn (rad).
const NEW_TURN_ANGLE: f64 = 1e-3;

/// The hand's turn from one orientation to another along the way: with `d` the share of the
/// way done since the turn began (`1 − ‖ξa‖ / ‖ξa‖₀`, never going back) and `s = d / TURNED_AT`
/// clamped to [0, 1], the orientation is `slerp(from, to, 3s² − 2s³)` (smooth at both ends).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandTurn {
    pub from: UnitQuaternion<f64>,
    pub to: UnitQuaternion<f64>,
    start_norm: f64,
    done: f64,
}

impl HandTurn {
    pub fn new(from: UnitQuaternion<f64>, to: UnitQuaternion<f64>, start_norm: f64) -> Self {
        HandTurn { from, to, start_norm, done: 0.0 }
    }

    /// The orientation with the arm's state at `norm` = ‖ξa‖ (the share done only grows: a
    /// farther goal of the next segment does not turn the hand back).
    pub fn at(&mut self, norm: f64) -> UnitQuaternion<f64> {
        let now = if self.start_norm > 0.0 { 1.0 - norm / self.start_norm } else { 1.0 };
        if now.is_finite() {
            self.done = self.done.max(now);
        }
        let s = (self.done / TURNED_AT).clamp(0.0, 1.0);
        self.from.try_slerp(&self.to, s * s * (3.0 - 2.0 * s), 1e-9).unwrap_or(self.to)
    }
}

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
    /// The hand's turn to the segment's orientation.
    turn: Option<HandTurn>,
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
        ArmCore { level, solver, rest, posture, goal: None, last_q: None, own_orientation, turn: None }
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
                let target = self.turned(hand);
                Some(OrientationTask { target, ..self.own_orientation.unwrap_or(OrientationTask::new(hand)) })
            }
            None => {
                self.turn = None;
                self.own_orientation
            }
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

    /// The orientation the hand has turned to on its way to `hand` ([`HandTurn`]); a new
    /// `hand` starts a turn from where the hand is (or is being turned to).
    fn turned(&mut self, hand: UnitQuaternion<f64>) -> UnitQuaternion<f64> {
        let norm = self.level.state().map_or(0.0, |x| x.norm());
        let retarget = self.turn.as_ref().is_none_or(|t| t.to.angle_to(&hand) > NEW_TURN_ANGLE);
        if retarget {
            let from = match self.turn.as_mut() {
                Some(t) => t.at(norm),
                None => match self.last_q {
                    Some(q) => self.solver.chain.fk(&q).rotation,
                    None => hand,
                },
            };
            self.turn = Some(HandTurn::new(from, hand, norm));
        }
        self.turn.as_mut().map_or(hand, |t| t.at(norm))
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
    const MASTER: &'static str = "cds/arm_desired";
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

    #[test]
    fn the_hand_turns_with_the_way_done_not_at_once() {
        let own = Grasp::default().hand;
        let mut c = core(own);
        let q0 = default_rest();
        let start = c.solver.chain.fk(&q0);
        let turned = start.rotation * UnitQuaternion::from_euler_angles(0.0, 0.0, 0.6);
        let goal = Some(Point3::from(start.translation.vector + Vector3::new(-0.08, -0.06, 0.0)));
        let mut q = q0;
        let mut angles = Vec::new();
        for _ in 0..400 {
            let inputs =
                ArmInputs { goal, desired: Some(Vector3::zeros()), joints: Some(q), hand_orientation: Some(turned) };
            if let Some(ArmCommand::Move { q: next, .. } | ArmCommand::OutOfReach { q: next, .. }) =
                c.step(&inputs, 0.01)
            {
                q = next;
            }
            angles.push(c.solver.chain.fk(&q).rotation.angle_to(&turned));
        }
        assert!(angles[0] > 0.5, "the first command keeps most of the start's orientation: {:.3} rad off", angles[0]);
        assert!(angles[399] < 0.5 * 0.6, "turned most of the way by the goal: {:.3} rad off", angles[399]);
        let mut turn = HandTurn::new(start.rotation, turned, 0.1);
        let half = turn.at(0.1 - 0.5 * TURNED_AT * 0.1).angle_to(&turned);
        assert!((half - 0.3).abs() < 1e-6, "half the turn at half of TURNED_AT: {half}");
        assert!((turn.at(0.2).angle_to(&turned) - half).abs() < 1e-12, "a farther goal does not turn it back");
    }
}
