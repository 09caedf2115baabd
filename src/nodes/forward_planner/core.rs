//! The forward planner's pure core (seed 002 §3.2 end, §3.3): predict the reach toward the
//! grasp target, tag the objects in its way, make each tagged obstacle an intermediary
//! target (via point), and hand the CDS nodes one task segment at a time.
//!
//! One cycle, in order:
//! 1. Near the hand, vision's estimates are held where the hand hides them ([`super::occlusion`]).
//! 2. Re-plan whenever an object estimate moved by more than `replan_distance` since the last
//!    plan: predict the reach ([`super::prediction`]), always toward the grasp target's centre
//!    (line 383), never toward the current via point, so that a via point cannot remove the
//!    collision that created it; tag the objects on it ([`crate::plan::tagging`]; the target is
//!    never tagged) into the reach's memory ([`super::tag_memory`]: tags are kept, passed
//!    obstacles stay where they were passed, no new tag once the palm is within
//!    `hold_distance` of the target); choose the side the hand grasps from and judge the ways
//!    down to it ([`super::grasp_side`]).
//! 3. The segment the reach is in: via points, approach, grasp, lift ([`super::sequencer`]).

use nalgebra::Point3;

pub use super::cycle::{Plan, PlanError, PlannedObject, PlannerInputs, PlannerOutputs, Tag};
use super::grasp_side::{choose_side, judge_ways_down};
use super::occlusion::Occlusion;
use super::prediction::ReachPredictor;
use super::sequencer::{Now, SegmentSequencer};
pub use super::settings::PlannerSettings;
use super::tag_memory::TagMemory;
use crate::plan::grasp_choice::GraspChoice;
pub use crate::plan::SeenObject;
use crate::plan::{tag_objects, ArmModel, ObjectCylinder, ObstacleTag};
pub use crate::types::{Segment, SegmentKind};

/// The planner between cycles.
pub struct PlannerCore<A: ArmModel> {
    pub settings: PlannerSettings,
    predictor: ReachPredictor,
    arm: A,
    memory: TagMemory,
    planned_positions: Vec<(String, Point3<f64>)>,
    /// The side the target is grasped from (chosen at each re-plan until the grasp is under way).
    grasp: Option<GraspChoice>,
    predicted_path: Vec<Point3<f64>>,
    /// Vision's estimates near the hand, held where it hides them.
    occlusion: Occlusion,
    sequencer: SegmentSequencer,
    /// The last goal whose reach was checked, and the answer.
    reach_checked: Option<(Point3<f64>, Result<(), f64>)>,
}

/// A grasp pose that moved less than this since its reach was checked keeps the answer (m).
const REACH_RECHECK: f64 = 0.001;

impl<A: ArmModel> PlannerCore<A> {
    pub fn new(settings: PlannerSettings, predictor: ReachPredictor, arm: A) -> Self {
        PlannerCore {
            settings,
            predictor,
            arm,
            memory: TagMemory::default(),
            planned_positions: Vec::new(),
            grasp: None,
            predicted_path: Vec::new(),
            occlusion: Occlusion::default(),
            sequencer: SegmentSequencer::default(),
            reach_checked: None,
        }
    }

    /// How many objects the planner keeps between cycles (its tag memory and its tracked
    /// estimates): bounded whatever the network sends.
    pub fn kept_objects(&self) -> usize {
        self.memory.len() + self.occlusion.len()
    }

    /// The current segment, if any.
    pub fn segment(&self) -> Option<&Segment> {
        self.sequencer.current()
    }

    /// Gives the reach up for `reason` (when the [`super::give_up`] rule says so): a stop
    /// segment with the current segment's targets, the palm goal where the palm is. The next
    /// plan that succeeds makes a segment of another kind, and the reach goes on from there.
    pub fn stop(&mut self, reason: String, palm: Option<Point3<f64>>) -> Segment {
        self.sequencer.stop(&self.settings, reason, palm)
    }

    /// One cycle: re-plan if the objects moved, advance the segment if it is done.
    pub fn step(&mut self, inputs: &PlannerInputs<'_>) -> Result<PlannerOutputs, PlanError> {
        let held = self.settings.occlusion();
        let tracked = self.occlusion.track(inputs.objects, inputs.palm, &held);
        let inputs = &PlannerInputs { objects: &tracked, ..inputs.clone() };
        let mut out = PlannerOutputs::default();
        let target = self
            .occlusion
            .target_estimate(inputs.objects, inputs.palm, &self.settings.target_label, held.hold_distance)
            .ok_or_else(|| PlanError::NoTarget(self.settings.target_label.clone()))?;
        let target = &target;
        // every cycle, not only when re-planning: an estimate that jitters across the arm's
        // reach must not leave a plan made for a reachable one standing
        self.check_reach(&self.settings.grasp.palm_goal(&target.centre))?;
        if self.needs_plan(inputs.objects) {
            let Some(palm) = inputs.palm else { return Ok(out) };
            let grasping = (palm - target.centre).norm() < self.settings.hold_distance;
            let eye = inputs.eye.unwrap_or_default();
            // the path ends in the target (line 383); the grasp pose beside it is the arm's goal
            self.predicted_path = self.predictor.predict(eye, palm, target.centre);
            let objects = inputs.objects;
            let index = objects.iter().position(|o| o.label == self.settings.target_label);
            let cylinders: Vec<ObjectCylinder> = objects.iter().map(SeenObject::cylinder).collect();
            let mut tags = tag_objects(&self.predicted_path, &cylinders, index, &self.settings.tagging)?;
            if !self.settings.avoid_obstacles {
                tags.iter_mut().for_each(ObstacleTag::ignore);
            }
            // the grasp is under way: nothing is left to pass
            self.memory.update(&tags, objects, !grasping);
            if !grasping || self.grasp.is_none() {
                let choice = choose_side(&self.arm, &self.settings, &self.memory, self.grasp, target);
                judge_ways_down(&self.arm, &self.settings, &mut self.memory, &choice, target);
                self.grasp = Some(choice);
            }
            self.planned_positions = objects.iter().map(|o| (o.label.clone(), o.centre)).collect();
            out.plan = Some(self.plan(target, objects));
        }
        let grasp = self.grasp.map_or(self.settings.grasp, |g| g.grasp);
        let now = Now { settings: &self.settings, inputs, target, chosen: &grasp };
        out.segment = self.sequencer.step(&mut self.memory, &now);
        Ok(out)
    }

    /// Whether the arm reaches `goal` (the preferred grasp pose); a goal within
    /// `REACH_RECHECK` of the last one checked keeps its answer.
    fn check_reach(&mut self, goal: &Point3<f64>) -> Result<(), PlanError> {
        let answer = match self.reach_checked {
            Some((at, answer)) if (at - goal).norm() < REACH_RECHECK => answer,
            _ => {
                let answer = self.arm.check(goal);
                self.reach_checked = Some((*goal, answer));
                answer
            }
        };
        answer.map_err(|distance| PlanError::Unreachable { distance })
    }

    fn needs_plan(&self, objects: &[SeenObject]) -> bool {
        if self.planned_positions.is_empty() || objects.len() != self.planned_positions.len() {
            return true;
        }
        objects.iter().any(|o| {
            self.planned_positions
                .iter()
                .find(|(l, _)| *l == o.label)
                .is_none_or(|(_, p)| (p - o.centre).norm() > self.settings.replan_distance)
        })
    }

    fn plan(&self, target: &SeenObject, objects: &[SeenObject]) -> Plan {
        let grasp = self.grasp.unwrap_or(GraspChoice { azimuth: 0.0, grasp: self.settings.grasp, fit: None });
        let grasp_pose = grasp.grasp.palm_goal(&target.centre);
        let m = self.settings.tagging.margin;
        let objects = objects
            .iter()
            .map(|o| {
                let target = o.label == self.settings.target_label;
                let cylinder = if target { o.cylinder() } else { o.cylinder().grown(m) };
                PlannedObject { label: o.label.clone(), target, cylinder }
            })
            .collect();
        Plan {
            tags: self.memory.tags(&self.settings.tagging),
            predicted_path: self.predicted_path.clone(),
            grasp_pose,
            grasp,
            objects,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::{CollisionKind, PassSide, TaggingParams};
    use crate::robot::grasp::Grasp;
    use nalgebra::Vector3;

    struct AlwaysReachable;
    impl ArmModel for AlwaysReachable {
        fn check(&self, _: &Point3<f64>) -> Result<(), f64> {
            Ok(())
        }
    }
    struct ReachOf(f64);
    impl ArmModel for ReachOf {
        fn check(&self, p: &Point3<f64>) -> Result<(), f64> {
            let d = p.coords.norm() - self.0;
            if d > 0.0 {
                Err(d)
            } else {
                Ok(())
            }
        }
    }

    fn settings() -> PlannerSettings {
        PlannerSettings {
            tagging: TaggingParams { margin: 0.025, ..Default::default() },
            grasp: Grasp { offset: Vector3::zeros(), ..Grasp::default() },
            switch_distance: 0.02,
            ..Default::default()
        }
    }

    fn planner() -> PlannerCore<AlwaysReachable> {
        PlannerCore::new(settings(), super::super::prediction::tests::starter_predictor(), AlwaysReachable)
    }

    /// The via points' height: 4 cm above the test objects' top (0.05 m).
    const VIA_Z: f64 = 0.09;

    fn object(label: &str, x: f64, y: f64) -> SeenObject {
        SeenObject { label: label.into(), centre: Point3::new(x, y, 0.0), radius: 0.0125, height: 0.1 }
    }

    #[test]
    fn an_obstacle_on_the_line_becomes_a_via_segment_then_the_target_then_the_lift() {
        let mut p = planner();
        let objects = [object("target", -0.25, -0.10), object("obstacle", -0.25, 0.0)];
        let mut inputs =
            PlannerInputs { objects: &objects, palm: Some(Point3::new(-0.25, 0.125, 0.0)), ..Default::default() };
        let out = p.step(&inputs).unwrap();
        let plan = out.plan.expect("planned");
        let tag = plan.tags.iter().find(|t| t.label == "obstacle").unwrap();
        assert_eq!((tag.kind, tag.side), (CollisionKind::Certain, Some(PassSide::Anterior)));
        let seg = out.segment.expect("segment");
        assert_eq!((seg.kind, seg.visual_target.as_str(), seg.index), (SegmentKind::Via, "obstacle", 1));
        assert!((seg.palm_goal - Point3::new(-0.321, 0.0, VIA_Z)).norm() < 1e-9);
        // nothing moved: no new plan, no new segment
        assert_eq!(p.step(&inputs).unwrap(), PlannerOutputs::default());
        // the palm arrives at the via point: on to the target
        inputs.palm = Some(Point3::new(-0.31, 0.0, VIA_Z));
        let seg = p.step(&inputs).unwrap().segment.expect("target segment");
        assert_eq!((seg.kind, seg.visual_target.as_str(), seg.index), (SegmentKind::Grasp, "target", 2));
        assert!(
            p.memory.iter().next().is_some_and(|m| m.kind == CollisionKind::Certain),
            "a passed obstacle keeps its tag"
        );
        // at the grasp with the hand closed: lift 5 cm
        inputs.palm = Some(Point3::new(-0.25, -0.10, 0.0));
        inputs.hand_at_goal = true;
        let seg = p.step(&inputs).unwrap().segment.expect("lift");
        assert_eq!(seg.kind, SegmentKind::Lift);
        assert!((seg.palm_goal.z - 0.05).abs() < 1e-12);
    }

    #[test]
    fn without_avoidance_an_obstacle_on_the_line_is_left_untagged_and_the_palm_goes_to_the_grasp() {
        let mut p = PlannerCore::new(
            PlannerSettings { avoid_obstacles: false, ..settings() },
            super::super::prediction::tests::starter_predictor(),
            AlwaysReachable,
        );
        let objects = [object("target", -0.25, -0.10), object("obstacle", -0.25, 0.0)];
        let inputs =
            PlannerInputs { objects: &objects, palm: Some(Point3::new(-0.25, 0.125, 0.0)), ..Default::default() };
        let out = p.step(&inputs).unwrap();
        let tag = out.plan.expect("planned").tags.into_iter().find(|t| t.label == "obstacle").unwrap();
        assert_eq!((tag.kind, tag.side, tag.via_point), (CollisionKind::None, None, None));
        assert_eq!(out.segment.expect("segment").kind, SegmentKind::Grasp);
    }

    #[test]
    fn the_closed_hand_lifts_with_the_palm_pushed_off_the_grasp_pose_but_not_far_from_it() {
        let mut p = planner();
        let objects = [object("target", -0.25, -0.10)];
        let mut inputs =
            PlannerInputs { objects: &objects, palm: Some(Point3::new(-0.25, 0.0, 0.0)), ..Default::default() };
        let seg = p.step(&inputs).unwrap().segment.expect("grasp segment");
        assert_eq!(seg.kind, SegmentKind::Grasp);
        inputs.hand_at_goal = true;
        // closed 4 cm from the grasp pose: not yet
        inputs.palm = Some(Point3::new(-0.25, -0.10, 0.04));
        assert!(p.step(&inputs).unwrap().segment.is_none(), "no lift 4 cm off the grasp");
        // closed, the fingers have pushed the palm 2.5 cm up (beyond switch_distance 2 cm)
        inputs.palm = Some(Point3::new(-0.25, -0.10, 0.025));
        let seg = p.step(&inputs).unwrap().segment.expect("lift");
        assert_eq!(seg.kind, SegmentKind::Lift);
        assert!((seg.palm_goal.z - 0.075).abs() < 1e-12, "lift_height above the palm");
    }

    #[test]
    fn once_the_grasp_segment_has_begun_no_approach_point_comes_back() {
        let offset = Vector3::new(0.035, 0.04, 0.0);
        let mut p = PlannerCore::new(
            PlannerSettings { grasp: Grasp { offset, ..Grasp::default() }, ..settings() },
            super::super::prediction::tests::starter_predictor(),
            AlwaysReachable,
        );
        let objects = [object("target", -0.34, -0.16), object("obstacle", -0.25, 0.0)];
        let mut inputs =
            PlannerInputs { objects: &objects, palm: Some(Point3::new(-0.25, 0.125, 0.0)), ..Default::default() };
        assert_eq!(p.step(&inputs).unwrap().segment.expect("via").kind, SegmentKind::Via);
        inputs.palm = Some(Point3::new(-0.315, -0.002, VIA_Z));
        assert_eq!(p.step(&inputs).unwrap().segment.expect("grasp").kind, SegmentKind::Grasp);
        inputs.palm = Some(Point3::new(-0.31, -0.05, 0.05));
        p.step(&inputs).unwrap();
        // the grasp pose moves to where, coming from the via point, it would have needed one
        let moved = [object("target", -0.27, -0.08), object("obstacle", -0.25, 0.0)];
        inputs.objects = &moved;
        let seg = p.step(&inputs).unwrap().segment.expect("the grasp goal follows the target");
        assert_eq!(seg.kind, SegmentKind::Grasp);
        assert!((seg.palm_goal - Point3::new(-0.235, -0.04, 0.0)).norm() < 1e-9, "{:?}", seg.palm_goal);
    }

    /// Behind the arm a passed obstacle's estimate drifts: the planner keeps where it stood,
    /// and once the grasp segment has begun, no approach point comes back.
    #[test]
    fn a_passed_obstacle_stays_where_it_was_passed_and_the_grasp_does_not_turn_back() {
        let mut p = planner();
        let objects = [object("target", -0.33, -0.10), object("obstacle", -0.25, 0.0)];
        let mut inputs =
            PlannerInputs { objects: &objects, palm: Some(Point3::new(-0.25, 0.125, 0.0)), ..Default::default() };
        assert_eq!(p.step(&inputs).unwrap().segment.expect("via").kind, SegmentKind::Via);
        inputs.palm = Some(Point3::new(-0.315, -0.002, VIA_Z));
        assert_eq!(p.step(&inputs).unwrap().segment.expect("grasp").kind, SegmentKind::Grasp);
        // the obstacle's estimate slides 6 cm toward the target (the forearm hides it): had the
        // planner followed it, the way on to the grasp would now need an approach point
        let drifted = [object("target", -0.33, -0.10), object("obstacle", -0.30, -0.06)];
        inputs.objects = &drifted;
        inputs.palm = Some(Point3::new(-0.32, -0.03, 0.02));
        let out = p.step(&inputs).unwrap();
        assert!(out.segment.as_ref().is_none_or(|s| s.kind == SegmentKind::Grasp), "{:?}", out.segment);
        let tag = out.plan.expect("re-planned").tags.into_iter().find(|t| t.label == "obstacle").expect("tag");
        assert!((tag.position - objects[1].centre).norm() < 1e-9, "kept where passed: {:?}", tag.position);
        assert_eq!(p.segment().map(|s| s.kind), Some(SegmentKind::Grasp));
    }

    #[test]
    fn when_the_way_on_would_cut_back_through_the_obstacle_the_palm_goes_round_by_the_approach_point() {
        // the grasp pose beside and behind the target (as for the robot hand), the target beside
        // the obstacle: the straight way from the via point to the grasp pose cuts through it
        let offset = Vector3::new(0.035, 0.04, 0.0);
        let mut p = PlannerCore::new(
            PlannerSettings { grasp: Grasp { offset, ..Grasp::default() }, ..settings() },
            super::super::prediction::tests::starter_predictor(),
            AlwaysReachable,
        );
        let objects = [object("target", -0.27, -0.08), object("obstacle", -0.25, 0.0)];
        let mut inputs =
            PlannerInputs { objects: &objects, palm: Some(Point3::new(-0.25, 0.125, 0.0)), ..Default::default() };
        assert_eq!(p.step(&inputs).unwrap().segment.expect("via").kind, SegmentKind::Via);
        inputs.palm = Some(Point3::new(-0.315, -0.002, VIA_Z));
        let seg = p.step(&inputs).unwrap().segment.expect("approach");
        assert_eq!((seg.kind, seg.visual_target.as_str(), seg.index), (SegmentKind::Approach, "target", 2));
        assert!((seg.palm_goal - Point3::new(-0.321, -0.04, VIA_Z)).norm() < 1e-9, "{:?}", seg.palm_goal);
        assert_eq!(seg.hand_configuration, p.settings.hand_preshape, "the hand stays open");
        // at the approach point (above the obstacle, level with the via point): on to the grasp
        inputs.palm = Some(Point3::new(-0.316, -0.04, VIA_Z));
        let seg = p.step(&inputs).unwrap().segment.expect("grasp");
        assert_eq!((seg.kind, seg.index), (SegmentKind::Grasp, 3));
        assert!((seg.palm_goal - Point3::new(-0.235, -0.04, 0.0)).norm() < 1e-9);
        // a target clear of the obstacle needs no approach: straight on from the via point
        let mut p = planner();
        let objects = [object("target", -0.33, -0.10), object("obstacle", -0.25, 0.0)];
        inputs = PlannerInputs { objects: &objects, palm: Some(Point3::new(-0.25, 0.125, 0.0)), ..Default::default() };
        assert_eq!(p.step(&inputs).unwrap().segment.expect("via").kind, SegmentKind::Via);
        inputs.palm = Some(Point3::new(-0.315, -0.002, VIA_Z));
        assert_eq!(p.step(&inputs).unwrap().segment.expect("grasp").kind, SegmentKind::Grasp);
    }

    #[test]
    fn a_tagged_obstacle_that_moves_takes_its_via_point_along_and_the_target_is_never_tagged() {
        let mut p = planner();
        let palm = Some(Point3::new(-0.25, 0.125, 0.0));
        let objects = [object("target", -0.25, -0.10), object("obstacle", -0.25, 0.0)];
        p.step(&PlannerInputs { objects: &objects, palm, ..Default::default() }).unwrap();
        let moved = [object("target", -0.25, -0.10), object("obstacle", -0.25, 0.03)];
        let out = p.step(&PlannerInputs { objects: &moved, palm, ..Default::default() }).unwrap();
        assert!(out.plan.unwrap().tags.iter().all(|t| t.label != "target"));
        assert!((out.segment.unwrap().palm_goal - Point3::new(-0.321, 0.03, VIA_Z)).norm() < 1e-9);
    }

    #[test]
    fn an_obstacle_far_away_is_ignored_and_one_jumping_onto_the_path_is_tagged() {
        let mut p = planner();
        let palm = Some(Point3::new(-0.25, 0.125, 0.0));
        let far = [object("target", -0.25, -0.10), object("obstacle", -0.40, 0.0)];
        let out = p.step(&PlannerInputs { objects: &far, palm, ..Default::default() }).unwrap();
        assert_eq!(out.plan.unwrap().tags[0].kind, CollisionKind::None);
        assert_eq!(out.segment.unwrap().kind, SegmentKind::Grasp);
        let onto = [object("target", -0.25, -0.10), object("obstacle", -0.26, 0.0)];
        let out = p.step(&PlannerInputs { objects: &onto, palm, ..Default::default() }).unwrap();
        assert_ne!(out.plan.unwrap().tags[0].kind, CollisionKind::None);
        assert_eq!(out.segment.unwrap().kind, SegmentKind::Via);
    }

    #[test]
    fn near_the_palm_a_sliding_estimate_is_held_and_a_jump_is_followed() {
        let mut p = planner();
        // 8 cm from the glass: within hold_distance, beyond grasp_distance
        let palm = Some(Point3::new(-0.25, -0.02, 0.0));
        let mut y = -0.10;
        p.step(&PlannerInputs { objects: &[object("target", -0.25, y)], palm, ..Default::default() }).unwrap();
        for _ in 0..4 {
            // the hand occludes the glass: its estimate slides 1.5 cm per frame
            y -= 0.015;
            let out = p.step(&PlannerInputs { objects: &[object("target", -0.25, y)], palm, ..Default::default() });
            assert_eq!(out.unwrap(), PlannerOutputs::default(), "held at -0.10 while the estimate is at {y}");
        }
        // a perturbation: 5 cm between two frames
        let out = p.step(&PlannerInputs { objects: &[object("target", -0.25, y - 0.05)], palm, ..Default::default() });
        assert!((out.unwrap().segment.expect("follows the jump").palm_goal.y - (y - 0.05)).abs() < 1e-9);
    }

    #[test]
    fn near_the_palm_an_estimate_that_jumps_in_height_is_held_and_one_along_the_table_followed() {
        let mut p = planner();
        // 8 cm from the glass: within hold_distance, beyond grasp_distance
        let palm = Some(Point3::new(-0.25, -0.02, 0.0));
        let at = |x: f64, y: f64, z: f64| [SeenObject { centre: Point3::new(x, y, z), ..object("target", x, y) }];
        p.step(&PlannerInputs { objects: &at(-0.25, -0.10, 0.0), palm, ..Default::default() }).unwrap();
        // the hand hides the flute's foot: the centroid jumps 4.1 cm up, 1.7 cm along x
        let out = p.step(&PlannerInputs { objects: &at(-0.233, -0.10, 0.041), palm, ..Default::default() });
        assert_eq!(out.unwrap(), PlannerOutputs::default(), "held where it stands");
        // moved along the table by 5 cm between two frames: followed
        let out = p.step(&PlannerInputs { objects: &at(-0.25, -0.15, 0.0), palm, ..Default::default() });
        assert!((out.unwrap().segment.expect("follows the jump").palm_goal.y - (-0.15)).abs() < 1e-9);
    }

    #[test]
    fn a_target_hidden_by_the_hand_is_held_and_comes_back_held() {
        let mut p = planner();
        let palm = Some(Point3::new(-0.25, -0.06, 0.0));
        p.step(&PlannerInputs { objects: &[object("target", -0.25, -0.10)], palm, ..Default::default() }).unwrap();
        let none: [SeenObject; 0] = [];
        // hidden by the hand: the reach goes on to where it was held (the hand turned round the
        // glass hid it from both cameras in the random scenes, and the planner stopped)
        let hidden = p.step(&PlannerInputs { objects: &none, palm, ..Default::default() }).expect("held target");
        assert_eq!(hidden.segment, None, "the segment goes on unchanged");
        assert!(hidden.plan.is_none_or(|p| p.grasp_pose == Point3::new(-0.25, -0.10, 0.0)), "to the held position");
        assert_eq!(p.segment().map(|s| s.visual_target.as_str()), Some("target"));
        // lost far from the palm: no target
        let far = Some(Point3::new(-0.05, 0.2, 0.1));
        let lost = p.step(&PlannerInputs { objects: &none, palm: far, ..Default::default() });
        assert!(matches!(lost, Err(PlanError::NoTarget(_))), "{lost:?}");
        let back = [object("target", -0.22, -0.10)];
        let out = p.step(&PlannerInputs { objects: &back, palm, ..Default::default() }).unwrap();
        assert_eq!(out.segment, None, "the held position, not the new estimate 3 cm off");
        assert!(out.plan.is_none_or(|p| p.grasp_pose == Point3::new(-0.25, -0.10, 0.0)), "held");
    }

    #[test]
    fn a_target_that_vanished_far_from_the_hand_is_lost_even_when_the_palm_comes_near() {
        let mut p = planner();
        let far = Some(Point3::new(-0.05, 0.2, 0.1));
        p.step(&PlannerInputs { objects: &[object("target", -0.25, -0.10)], palm: far, ..Default::default() }).unwrap();
        let none: [SeenObject; 0] = [];
        // it jumped out of view while the palm was 35 cm away; the arm goes on to where it stood
        let near = Some(Point3::new(-0.25, -0.06, 0.0));
        let lost = p.step(&PlannerInputs { objects: &none, palm: near, ..Default::default() });
        assert!(matches!(lost, Err(PlanError::NoTarget(_))), "not hidden by the hand: {lost:?}");
    }

    #[test]
    fn at_the_grasp_even_a_jumping_estimate_is_held() {
        let mut p = planner();
        // the palm 4 cm from the glass (< grasp_distance): the hand hides it
        let palm = Some(Point3::new(-0.25, -0.06, 0.0));
        p.step(&PlannerInputs { objects: &[object("target", -0.25, -0.10)], palm, ..Default::default() }).unwrap();
        for jump in [0.04, -0.05, 0.045] {
            let objects = [object("target", -0.25 + jump, -0.10)];
            let out = p.step(&PlannerInputs { objects: &objects, palm, ..Default::default() }).unwrap();
            assert_eq!(out, PlannerOutputs::default(), "held while the estimate jumps by {jump}");
        }
    }

    #[test]
    fn an_unreachable_target_is_refused_with_the_distance() {
        let mut p = PlannerCore::new(settings(), super::super::prediction::tests::starter_predictor(), ReachOf(0.2));
        let objects = [object("target", -0.25, -0.10)];
        let err = p.step(&PlannerInputs { objects: &objects, palm: Some(Point3::origin()), ..Default::default() });
        match err {
            Err(PlanError::Unreachable { distance }) => assert!((distance - (0.0725f64.sqrt() - 0.2)).abs() < 1e-9),
            other => panic!("{other:?}"),
        }
        let none: [SeenObject; 0] = [];
        assert!(matches!(p.step(&PlannerInputs { objects: &none, ..Default::default() }), Err(PlanError::NoTarget(_))));
    }

    #[test]
    fn a_target_estimate_that_moves_out_of_reach_by_less_than_the_replan_distance_is_refused() {
        let mut p = PlannerCore::new(settings(), super::super::prediction::tests::starter_predictor(), ReachOf(0.3));
        let palm = Some(Point3::origin());
        let near = [object("target", -0.295, 0.0)];
        assert!(p.step(&PlannerInputs { objects: &near, palm, ..Default::default() }).is_ok_and(|o| o.plan.is_some()));
        // 9.5 mm on: no re-plan (replan_distance 1 cm), but out of the arm's reach
        let beyond = [object("target", -0.3045, 0.0)];
        let err = p.step(&PlannerInputs { objects: &beyond, palm, ..Default::default() });
        assert!(matches!(err, Err(PlanError::Unreachable { distance }) if (distance - 0.0045).abs() < 1e-9), "{err:?}");
    }

    #[test]
    fn a_flood_of_new_labels_leaves_the_planner_bounded_and_planning() {
        use super::super::occlusion::{MAX_UNSEEN, UNSEEN_KEPT_CYCLES};
        use super::super::tag_memory::MAX_REMEMBERED;
        let mut p = planner();
        let palm = Some(Point3::new(-0.1, 0.25, 0.0));
        // 164 cycles of 300 new labels each (49 200 labels), far off the path, beside the target
        for cycle in 0..164 {
            let mut objects = vec![object("target", -0.25, 0.0)];
            objects.extend((0..300).map(|k| object(&format!("flood_{cycle}_{k}"), -0.6 - 0.001 * k as f64, -0.4)));
            let out = p.step(&PlannerInputs { objects: &objects, palm, ..Default::default() });
            assert!(out.is_ok_and(|o| o.plan.is_some()), "still planning at cycle {cycle}");
        }
        // the current cycle's 301 plus what is kept of the past
        assert!(p.kept_objects() <= 301 + MAX_REMEMBERED + MAX_UNSEEN, "{} kept", p.kept_objects());
        // the labels gone for longer than they are kept are forgotten
        let objects = [object("target", -0.25, 0.0)];
        for _ in 0..UNSEEN_KEPT_CYCLES + 2 {
            p.step(&PlannerInputs { objects: &objects, palm, ..Default::default() }).unwrap();
        }
        assert!(p.kept_objects() <= 1 + MAX_REMEMBERED, "{} kept", p.kept_objects());
    }

    #[test]
    fn a_stopped_reach_holds_the_palm_and_goes_on_when_the_target_is_back() {
        let mut p = planner();
        let palm = Some(Point3::new(-0.05, 0.2, 0.1));
        let objects = [object("target", -0.25, -0.10)];
        let first = p.step(&PlannerInputs { objects: &objects, palm, ..Default::default() }).unwrap();
        let grasp = first.segment.expect("grasp segment");
        let stop = p.stop("the target is lost".into(), palm);
        assert_eq!(
            (stop.kind, stop.index, stop.reason.as_str()),
            (SegmentKind::Stop, grasp.index + 1, "the target is lost")
        );
        assert_eq!(stop.palm_goal, palm.unwrap(), "holds where the palm is");
        assert_eq!((stop.visual_target.as_str(), stop.hand_configuration), ("target", grasp.hand_configuration));
        // the target seen again: the reach goes on with a new segment of its own kind
        let back = p.step(&PlannerInputs { objects: &objects, palm, ..Default::default() }).unwrap();
        let resumed = back.segment.expect("a new segment after the stop");
        assert_eq!((resumed.kind, resumed.index), (SegmentKind::Grasp, stop.index + 1));
        assert_eq!(resumed.palm_goal, grasp.palm_goal);
    }
}
