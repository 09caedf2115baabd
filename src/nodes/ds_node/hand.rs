//! `hand_ds`'s core: `ξh` = the nine hand joints − the hand goal (the obstacle-passing
//! preshape in a via segment, the grasp in the target segment), one DS level, and the
//! command `goal + ξh` within the joint limits.
//!
//! The hand is *closed* (the planner lifts) when the DS is at its attractor **and** the
//! measured fingers have come to rest: the grasp configuration lies inside the object, so
//! the fingers stop on it short of the command, and only a grip that has stopped moving
//! holds the object in the lift. `‖ξh‖` alone is the command's distance, not the
//! fingers': a DS that converges fast reached it while the fingers were still closing and
//! the glass slipped in the lift.

use std::collections::VecDeque;

use nalgebra::SVector;

use super::level::DsLevel;
use super::node::Embodiment;
use crate::nodes::first_command::Need;
use crate::types::{Segment, HAND_DOF};

/// What the hand core takes each cycle.
#[derive(Debug, Clone, Copy, Default)]
pub struct HandInputs {
    pub goal: Option<SVector<f64, HAND_DOF>>,
    /// ξ̃h from the arm→hand coupling.
    pub desired: Option<SVector<f64, HAND_DOF>>,
    /// Measured hand joints.
    pub joints: Option<SVector<f64, HAND_DOF>>,
}

/// When measured joints count as at rest: over the last `hold` [s] of the node's clock,
/// every joint stayed within a band of `speed · hold` [rad] — on average slower than
/// `speed` [rad/s]. A band over a window, not a speed per cycle: one joint state to the
/// next differs by contact jitter. The default is what a made grip does: in the demo
/// (default scene, starter models) the middle finger pressed on the glass still creeps at
/// 0.04–0.09 rad/s for ~2.5 s after ‖ξh‖ fell below the tolerance, and a 0.05 rad/s gate
/// held the lift back that long (in CI past the closed-loop tests' time: 4 of 20 glasses
/// not lifted); a hand still closing moves at the command's pace (‖ξh‖ 0.1 rad at ~2.5/s
/// for the learned hand: 0.25 rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RestCriterion {
    pub speed: f64,
    pub hold: f64,
}

impl Default for RestCriterion {
    /// 0.1 rad/s (~6 °/s) for 0.1 s: a band of 10 mrad.
    fn default() -> Self {
        RestCriterion { speed: 0.1, hold: 0.1 }
    }
}

/// Whether measured joints have been at rest ([`RestCriterion`]), from one sample per cycle.
#[derive(Debug, Clone)]
pub struct RestDetector<const D: usize> {
    criterion: RestCriterion,
    /// The node's clock: the sum of the cycles' `dt`.
    now: f64,
    /// (time, joints) of the last `hold` seconds, and the newest sample before them.
    window: VecDeque<(f64, SVector<f64, D>)>,
}

impl<const D: usize> RestDetector<D> {
    pub fn new(criterion: RestCriterion) -> Self {
        RestDetector { criterion, now: 0.0, window: VecDeque::new() }
    }

    /// Takes this cycle's measurement, `dt` after the last one.
    pub fn update(&mut self, q: &SVector<f64, D>, dt: f64) {
        self.now += dt.max(0.0);
        self.window.push_back((self.now, *q));
        let start = self.now - self.criterion.hold;
        while self.window.get(1).is_some_and(|&(t, _)| t <= start + 1e-9) {
            self.window.pop_front();
        }
    }

    pub fn at_rest(&self) -> bool {
        let Some(&(first, q0)) = self.window.front() else { return false };
        // (a sum of cycle times: 10 × 0.01 s falls short of 0.1 s by an ulp)
        if self.now - first < self.criterion.hold - 1e-9 {
            return false;
        }
        let (lo, hi) = self.window.iter().fold((q0, q0), |(lo, hi), (_, q)| (lo.inf(q), hi.sup(q)));
        (hi - lo).amax() <= self.criterion.speed * self.criterion.hold
    }
}

/// The hand DS node between cycles.
pub struct HandCore {
    pub level: DsLevel<HAND_DOF>,
    lower: SVector<f64, HAND_DOF>,
    upper: SVector<f64, HAND_DOF>,
    goal: Option<SVector<f64, HAND_DOF>>,
    fingers: RestDetector<HAND_DOF>,
}

impl HandCore {
    pub fn new(
        level: DsLevel<HAND_DOF>,
        lower: SVector<f64, HAND_DOF>,
        upper: SVector<f64, HAND_DOF>,
        rest: RestCriterion,
    ) -> Self {
        HandCore { level, lower, upper, goal: None, fingers: RestDetector::new(rest) }
    }

    /// The DS at its attractor and the measured fingers at rest: the grip is made.
    pub fn closed(&self) -> bool {
        self.level.at_attractor() && self.fingers.at_rest()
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
        if let Some(q) = inputs.joints {
            self.fingers.update(&q, dt);
        }
        let xi = *self.level.step(dt)?;
        Some((goal + xi).zip_zip_map(&self.lower, &self.upper, |q, lo, hi| q.clamp(lo, hi)))
    }
}

/// The hand DS node's own part ([`Embodiment`]): the segment's hand configuration, the
/// arm→hand coupling's ξ̃h, the measured hand. During the lift the hand holds the grasp: the
/// ξ̃h heard then is taken as zero, so that the arm's new offset (the palm leaving the grasp
/// pose) does not re-open it.
pub struct HandEmbodiment {
    pub core: HandCore,
    inputs: HandInputs,
    /// The current segment is the lift.
    lifting: bool,
}

impl HandEmbodiment {
    pub fn new(core: HandCore) -> Self {
        HandEmbodiment { core, inputs: HandInputs::default(), lifting: false }
    }
}

impl Embodiment for HandEmbodiment {
    /// ξ̃h.
    type Master = SVector<f64, HAND_DOF>;
    type Reading = SVector<f64, HAND_DOF>;
    type Command = SVector<f64, HAND_DOF>;
    const MASTER: &'static str = "cds/hand_desired";
    const HOLDING: &'static str = "the hand keeps its posture";

    fn take_segment(&mut self, s: &Segment) {
        (self.inputs.goal, self.lifting) = (Some(SVector::from(s.hand_configuration)), s.is_lift());
    }

    fn take_master(&mut self, desired: SVector<f64, HAND_DOF>) {
        self.inputs.desired = Some(if self.lifting { SVector::zeros() } else { desired });
    }

    fn take_reading(&mut self, q: SVector<f64, HAND_DOF>) {
        self.inputs.joints = Some(q);
    }

    fn needs(&self) -> Vec<Need> {
        vec![
            Need { what: "/planner/segment", has: self.inputs.goal.is_some() },
            Need { what: "/cds/hand_desired", has: self.inputs.desired.is_some() },
            Need { what: "/icub/joint_states", has: self.inputs.joints.is_some() },
        ]
    }

    fn step(&mut self, dt: f64, _: &mut Vec<String>) -> Option<SVector<f64, HAND_DOF>> {
        self.core.step(&self.inputs, dt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::model_file::LoadedModel;
    use crate::data::starter_models::linear_dynamics;
    use crate::types::{Gains, SegmentKind};

    fn hand() -> HandEmbodiment {
        let LoadedModel::Dynamics(d) = linear_dynamics("h", HAND_DOF, 2.0, 0.1, "rad").unwrap().to_model().unwrap()
        else {
            panic!("a dynamics model")
        };
        let level = DsLevel::new(d.to_fixed().unwrap(), Gains::default(), 1e-3);
        let (lower, upper) = (SVector::repeat(-10.0), SVector::repeat(10.0));
        HandEmbodiment::new(HandCore::new(level, lower, upper, RestCriterion::default()))
    }

    fn segment(kind: SegmentKind, hand: [f64; HAND_DOF]) -> Segment {
        Segment {
            index: 1,
            kind,
            visual_target: "target".into(),
            visual_target_position: nalgebra::Point3::origin(),
            palm_goal: nalgebra::Point3::origin(),
            hand_configuration: hand,
            hand_orientation: None,
            reason: String::new(),
        }
    }

    /// The command after `cycles` cycles with the coupling asking `ask` every cycle.
    fn command_after(h: &mut HandEmbodiment, ask: f64, cycles: usize) -> SVector<f64, HAND_DOF> {
        let mut q = SVector::zeros();
        for _ in 0..cycles {
            h.take_master(SVector::repeat(ask));
            q = h.step(0.01, &mut Vec::new()).expect("a command");
        }
        q
    }

    #[test]
    fn the_hand_follows_the_couplings_ask_and_holds_the_grasp_during_the_lift() {
        let grasp = [0.5; HAND_DOF];
        let mut h = hand();
        h.take_reading(SVector::zeros());
        h.take_segment(&segment(SegmentKind::Grasp, grasp));
        let grasping = command_after(&mut h, 0.3, 600);
        assert!((grasping - SVector::repeat(0.8)).amax() < 1e-2, "held open by the ask: {grasping}");
        h.take_segment(&segment(SegmentKind::Lift, grasp));
        let lifting = command_after(&mut h, 0.3, 600);
        assert!((lifting - SVector::from(grasp)).amax() < 1e-2, "the grasp, whatever is asked: {lifting}");
    }

    fn detector() -> RestDetector<2> {
        RestDetector::new(RestCriterion { speed: 0.05, hold: 0.1 })
    }

    #[test]
    fn joints_that_stop_are_at_rest_after_the_hold_time() {
        let mut d = detector();
        let mut q = SVector::<f64, 2>::zeros();
        for _ in 0..20 {
            q[1] += 0.01; // 1 rad/s at 100 Hz
            d.update(&q, 0.01);
            assert!(!d.at_rest());
        }
        for k in 0..12 {
            q[0] += 0.0004; // 0.04 rad/s: slower than the criterion
            d.update(&q, 0.01);
            assert_eq!(d.at_rest(), k >= 9, "cycle {k}");
        }
        q[0] += 0.01; // moves again
        d.update(&q, 0.01);
        assert!(!d.at_rest());
    }

    #[test]
    fn no_measurement_is_not_at_rest() {
        let mut d = detector();
        assert!(!d.at_rest());
        let q = SVector::<f64, 2>::zeros();
        d.update(&q, 0.0);
        d.update(&q, 0.0);
        assert!(!d.at_rest(), "no time has passed");
    }

    #[test]
    fn fingers_chattering_in_place_are_at_rest_and_a_slow_drift_is_not() {
        // pressed on an object: 8e-4 rad back and forth each cycle, 0.08 rad/s per cycle
        let mut d = detector();
        let mut q = SVector::<f64, 2>::zeros();
        for k in 0..30 {
            q[0] = if k % 2 == 0 { 8e-4 } else { 0.0 };
            d.update(&q, 0.01);
        }
        assert!(d.at_rest(), "chatter within the 5 mrad band");
        // 0.06 rad/s steadily: 6 mrad in 0.1 s, outside the band once it spans the window
        for k in 0..30 {
            q[1] += 6e-4;
            d.update(&q, 0.01);
            assert_eq!(d.at_rest(), k < 8, "cycle {k}");
        }
    }

    #[test]
    fn a_zero_hold_time_is_at_rest_from_the_first_measurement() {
        let mut d = RestDetector::<2>::new(RestCriterion { speed: 0.05, hold: 0.0 });
        assert!(!d.at_rest());
        d.update(&SVector::<f64, 2>::zeros(), 0.01);
        assert!(d.at_rest());
    }
}
