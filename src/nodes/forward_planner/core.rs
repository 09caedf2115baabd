//! The forward planner's pure core (seed 002 §3.2 end, §3.3): predict the reach toward the
//! grasp target, tag the objects in its way, make each tagged obstacle an intermediary
//! target (via point), and hand the CDS nodes one task segment at a time.
//!
//! - Prediction: [`super::prediction`], always toward the grasp target's centre (line 383),
//!   never toward the current via point, so that a via point cannot remove the collision
//!   that created it.
//! - Tags: [`crate::plan::tagging`]. A tagged obstacle keeps its tag for the rest of the reach;
//!   when it moves, its via point moves with it (same side). Untagged objects are checked
//!   again at every re-plan (one may jump onto the path). The target is never tagged.
//! - Segments: one per tagged obstacle not yet passed (gaze on the obstacle, palm to the
//!   via point, hand to the passing preshape), then the target (gaze on it, palm to the
//!   grasp pose, hand to the grasp), then the lift. A stable DS never passes its attractor,
//!   so a via segment ends on distance: when the palm is within `switch_distance` of the via
//!   point and abreast of it on the way on to the target, or when it leaves the via point
//!   again after its closest approach (line 211).
//! - Approach: when the straight way from the last via point to the grasp pose would cut back
//!   through the obstacle just passed, a segment toward the target's approach point comes
//!   first (gaze on the target, hand open), ended the same way as a via segment; so does one
//!   when the palm's way is clear but the arm on it would come nearer than `way_clearance` to
//!   an object (the forearm trailing over the obstacle as the palm comes down). Once the
//!   grasp segment has begun, no approach segment comes back.
//! - A passed obstacle keeps the position it had when the palm passed it: behind the arm,
//!   vision's estimates of it drift by centimetres (measured: the approach point moved 3 cm
//!   in x and the estimate once sank below the table while the forearm hid the flute).
//! - Grasp side: on every re-plan before the grasp is under way, the side from which the hand
//!   grasps the target is chosen so that the arm's grasp posture keeps clear of the other
//!   objects ([`crate::plan::grasp_choice`]); the grasp pose and the hand orientation of the
//!   approach, grasp and lift segments follow it (the via segments keep the untouched grasp's
//!   hand orientation, so the hand does not turn near the obstacle it passes).
//! - Re-plan: whenever an object estimate moved by more than `replan_distance` since the
//!   last plan. Once the palm is within `hold_distance` of the target (the grasp is under
//!   way) no new tag is made.
//! - Near the hand, vision's estimates are held where the hand hides them ([`super::occlusion`]).

use crate::types::HAND_DOF;
use nalgebra::{Point3, UnitQuaternion, Vector3};

use super::occlusion::{Occlusion, OcclusionSettings};
use super::prediction::ReachPredictor;
use crate::plan::grasp_choice::{choose, GraspChoice, GraspChoiceParams};
pub use crate::plan::SeenObject;
use crate::plan::{
    approach_point, approach_point_between, tag_objects, via_point, ArmModel, CollisionKind, ObjectCylinder, PassSide,
    TaggingError, TaggingParams,
};
use crate::robot::grasp::Grasp;
use crate::robot::grasp::{HAND_GRASP, HAND_OPEN};
use crate::types::RetinalError;
pub use crate::types::{Segment, SegmentKind};

/// The tag of one object (for `/planner/obstacles`).
#[derive(Debug, Clone, PartialEq)]
pub struct Tag {
    pub label: String,
    pub kind: CollisionKind,
    pub side: Option<PassSide>,
    pub position: Point3<f64>,
    pub via_point: Option<Point3<f64>>,
    pub clearance: f64,
    pub passed: bool,
}

/// One object a (re-)plan was made with, as the planner saw it (for `/planner/markers`).
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedObject {
    pub label: String,
    /// The grasp target (never tagged).
    pub target: bool,
    /// The cylinder the tagging checks: the object's grown by the margin (radius + m,
    /// height + 2m, same centre); the target's own cylinder, since it is not checked.
    pub cylinder: ObjectCylinder,
}

/// The planner's view after a (re-)plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    pub tags: Vec<Tag>,
    pub predicted_path: Vec<Point3<f64>>,
    pub grasp_pose: Point3<f64>,
    /// The side the target is grasped from, and how the arm fits it.
    pub grasp: GraspChoice,
    /// The objects of this plan (tracked estimates), in input order.
    pub objects: Vec<PlannedObject>,
}

/// Settings (ROS parameters of `forward_planner`).
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerSettings {
    pub tagging: TaggingParams,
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

pub use crate::robot::grasp::GRASP_OFFSET;

impl Default for PlannerSettings {
    /// The values of `config/forward_planner.yaml`.
    fn default() -> Self {
        PlannerSettings {
            tagging: TaggingParams::default(),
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

/// What the planner needs each cycle.
#[derive(Debug, Clone, Default)]
pub struct PlannerInputs<'a> {
    /// The latest estimate of every seen object (unseen ones left out).
    pub objects: &'a [SeenObject],
    /// The measured palm position.
    pub palm: Option<Point3<f64>>,
    /// The gaze state ξe of the target, for the prediction (0 when unknown).
    pub eye: Option<RetinalError>,
    /// The hand has reached its goal configuration (hand DS at its attractor).
    pub hand_at_goal: bool,
}

/// What changed this cycle.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlannerOutputs {
    pub plan: Option<Plan>,
    pub segment: Option<Segment>,
}

/// Why there is no plan.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    #[error("the target `{0}` is not seen")]
    NoTarget(String),
    #[error("the target is out of reach by {distance:.3} m")]
    Unreachable { distance: f64 },
    #[error("tagging: {0}")]
    Tagging(#[from] TaggingError),
}

#[derive(Debug, Clone)]
struct Memory {
    label: String,
    kind: CollisionKind,
    side: Option<PassSide>,
    /// The obstacle's cylinder where it was when tagged (or last moved).
    cylinder: ObjectCylinder,
    clearance: f64,
    order: usize,
    passed: bool,
    /// When it was passed (counts passes), to find the obstacle passed last.
    passed_as: u32,
    /// On the straight way from its via point down to the grasp pose the arm would come
    /// nearer than `way_clearance` to an object (judged at each re-plan).
    arm_blocked: bool,
}

impl Memory {
    fn seen(&mut self, o: &SeenObject) {
        self.cylinder = o.cylinder();
    }
}

/// The planner between cycles.
pub struct PlannerCore<A: ArmModel> {
    pub settings: PlannerSettings,
    predictor: ReachPredictor,
    arm: A,
    memory: Vec<Memory>,
    planned_positions: Vec<(String, Point3<f64>)>,
    current: Option<Segment>,
    /// The side the target is grasped from (chosen at each re-plan until the grasp is under way).
    grasp: Option<GraspChoice>,
    closest_to_goal: f64,
    stalled_cycles: u32,
    passes: u32,
    /// The palm has been at the approach point of this grasp.
    approached: bool,
    segment_counter: u32,
    predicted_path: Vec<Point3<f64>>,
    /// Vision's estimates near the hand, held where it hides them.
    occlusion: Occlusion,
}

impl<A: ArmModel> PlannerCore<A> {
    pub fn new(settings: PlannerSettings, predictor: ReachPredictor, arm: A) -> Self {
        PlannerCore {
            settings,
            predictor,
            arm,
            memory: Vec::new(),
            planned_positions: Vec::new(),
            current: None,
            grasp: None,
            closest_to_goal: f64::INFINITY,
            stalled_cycles: 0,
            passes: 0,
            approached: false,
            segment_counter: 0,
            predicted_path: Vec::new(),
            occlusion: Occlusion::default(),
        }
    }

    /// The current segment, if any.
    pub fn segment(&self) -> Option<&Segment> {
        self.current.as_ref()
    }

    /// Gives the reach up for `reason` (when the [`super::give_up`] rule says so): a stop
    /// segment with the current segment's targets, the palm goal where the palm is. The next
    /// plan that succeeds makes a segment of another kind, and the reach goes on from there.
    pub fn stop(&mut self, reason: String, palm: Option<Point3<f64>>) -> Segment {
        let base = self.current.take();
        self.segment_counter += 1;
        self.closest_to_goal = f64::INFINITY;
        self.stalled_cycles = 0;
        let seg = Segment {
            index: self.segment_counter,
            kind: SegmentKind::Stop,
            visual_target: base
                .as_ref()
                .map_or_else(|| self.settings.target_label.clone(), |b| b.visual_target.clone()),
            visual_target_position: base.as_ref().map_or(Point3::origin(), |b| b.visual_target_position),
            palm_goal: palm.or(base.as_ref().map(|b| b.palm_goal)).unwrap_or(Point3::origin()),
            hand_configuration: base.as_ref().map_or(self.settings.hand_preshape, |b| b.hand_configuration),
            hand_orientation: base.as_ref().map_or(Some(self.settings.grasp.hand), |b| b.hand_orientation),
            reason,
        };
        self.current = Some(seg.clone());
        seg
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
        let preferred = self.settings.grasp.palm_goal(&target.centre);
        if self.needs_plan(inputs.objects) {
            let Some(palm) = inputs.palm else { return Ok(out) };
            self.arm.check(&preferred).map_err(|distance| PlanError::Unreachable { distance })?;
            let grasping = (palm - target.centre).norm() < self.settings.hold_distance;
            let eye = inputs.eye.unwrap_or_default();
            // the path ends in the target (line 383); the grasp pose beside it is the arm's goal
            self.predicted_path = self.predictor.predict(eye, palm, target.centre);
            // the grasp is under way: nothing is left to pass (late estimates of objects
            // behind the moving arm are unreliable, and they must not add a via point now)
            self.update_tags(inputs.objects, !grasping)?;
            if !grasping || self.grasp.is_none() {
                self.grasp = Some(self.choose_grasp(target));
                self.judge_ways_down(target);
            }
            self.planned_positions = inputs.objects.iter().map(|o| (o.label.clone(), o.centre)).collect();
            out.plan = Some(self.plan(target, inputs.objects));
        }
        let grasp = self.grasp.map_or(self.settings.grasp, |g| g.grasp);
        let mut seg = self.next_segment(inputs, target, &grasp);
        let changed = self.current.as_ref().is_none_or(|c| {
            c.kind != seg.kind
                || c.visual_target != seg.visual_target
                || (c.palm_goal - seg.palm_goal).norm() > GOAL_RESOLUTION
                || c.hand_configuration != seg.hand_configuration
                || orientation_differs(c.hand_orientation, seg.hand_orientation)
        });
        if changed {
            if self.current.as_ref().is_none_or(|c| c.kind != seg.kind || c.visual_target != seg.visual_target) {
                self.segment_counter += 1;
                self.closest_to_goal = f64::INFINITY;
                self.stalled_cycles = 0;
            }
            seg.index = self.segment_counter;
            self.current = Some(seg.clone());
            out.segment = Some(seg);
        }
        Ok(out)
    }

    /// The side to grasp `target` from, with the arm kept clear of every other object seen
    /// so far, where it was last seen (one hidden by the arm is still there). The side chosen
    /// before stays while it still keeps the arm clear, so that the hand does not turn back
    /// and forth with the estimates' jitter.
    fn choose_grasp(&self, target: &SeenObject) -> GraspChoice {
        let others: Vec<ObjectCylinder> = self.memory.iter().map(|m| m.cylinder).collect();
        let fit = |g: &Grasp| self.arm.fit(&g.palm_goal(&target.centre), &g.hand, &others);
        let params = &self.settings.grasp_choice;
        if let Some(current) = self.grasp {
            let refit = fit(&current.grasp);
            let still = refit.is_some_and(|f| {
                f.clearance >= params.arm_clearance && f.orientation_error <= params.max_orientation_error
            });
            if still {
                return GraspChoice { fit: refit, ..current };
            }
        }
        choose(&self.settings.grasp, params, fit)
    }

    /// For each tagged obstacle not yet passed: whether the arm, on the straight way from its
    /// via point to the grasp pose, keeps `way_clearance` from every object seen so far. The
    /// way is judged at `WAY_DOWN_SAMPLES` palm positions between them (excluding both ends:
    /// the grasp posture is the grasp choice's), each posture by palm IK with the grasp's hand
    /// orientation, toward which the arm turns the hand on the way.
    fn judge_ways_down(&mut self, target: &SeenObject) {
        let Some(choice) = self.grasp else { return };
        let grasp = choice.grasp.palm_goal(&target.centre);
        let others: Vec<ObjectCylinder> = self.memory.iter().map(|m| m.cylinder).collect();
        let wanted = self.settings.grasp_choice.way_clearance;
        let judged: Vec<Option<bool>> = self
            .memory
            .iter()
            .map(|m| {
                let via = self.via_point(m).filter(|_| m.kind != CollisionKind::None && !m.passed)?;
                let blocked = (1..=WAY_DOWN_SAMPLES).any(|k| {
                    let palm = via + (grasp - via) * (k as f64 / (WAY_DOWN_SAMPLES + 1) as f64);
                    self.arm.fit(&palm, &choice.grasp.hand, &others).is_some_and(|f| f.clearance < wanted)
                });
                Some(blocked)
            })
            .collect();
        for (m, blocked) in self.memory.iter_mut().zip(judged) {
            if let Some(b) = blocked {
                m.arm_blocked = b;
            }
        }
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

    /// Tagged obstacles keep their tag (and move their via point); the others are checked
    /// against the new prediction.
    fn update_tags(&mut self, objects: &[SeenObject], may_tag: bool) -> Result<(), TaggingError> {
        let target = objects.iter().position(|o| o.label == self.settings.target_label);
        let cylinders: Vec<ObjectCylinder> = objects.iter().map(SeenObject::cylinder).collect();
        let tags = tag_objects(&self.predicted_path, &cylinders, target, &self.settings.tagging)?;
        for tag in tags {
            let o = &objects[tag.object];
            match self.memory.iter_mut().find(|m| m.label == o.label) {
                // passed: where it stood when the palm went by (behind the arm, vision's
                // estimates of it drift by centimetres and the approach point with them)
                Some(m) if m.passed => {}
                Some(m) if m.kind != CollisionKind::None => m.seen(o),
                Some(m) if may_tag || tag.kind == CollisionKind::None => {
                    m.kind = tag.kind;
                    m.side = tag.side;
                    m.seen(o);
                    m.clearance = tag.clearance;
                    m.order = tag.closest_path_index;
                }
                Some(m) => m.seen(o),
                None => self.memory.push(Memory {
                    label: o.label.clone(),
                    kind: tag.kind,
                    side: tag.side,
                    cylinder: o.cylinder(),
                    clearance: tag.clearance,
                    order: tag.closest_path_index,
                    passed: false,
                    passed_as: 0,
                    arm_blocked: false,
                }),
            }
        }
        Ok(())
    }

    fn via_point(&self, m: &Memory) -> Option<Point3<f64>> {
        m.side.map(|side| via_point(&m.cylinder, side, &self.settings.tagging))
    }

    fn plan(&self, target: &SeenObject, objects: &[SeenObject]) -> Plan {
        let grasp = self.grasp.unwrap_or(GraspChoice { azimuth: 0.0, grasp: self.settings.grasp, fit: None });
        let grasp_pose = grasp.grasp.palm_goal(&target.centre);
        let tags = self
            .memory
            .iter()
            .map(|m| Tag {
                label: m.label.clone(),
                kind: m.kind,
                side: m.side,
                position: m.cylinder.centre,
                via_point: self.via_point(m),
                clearance: m.clearance,
                passed: m.passed,
            })
            .collect();
        let m = self.settings.tagging.margin;
        let objects = objects
            .iter()
            .map(|o| {
                let target = o.label == self.settings.target_label;
                let cylinder = if target { o.cylinder() } else { o.cylinder().grown(m) };
                PlannedObject { label: o.label.clone(), target, cylinder }
            })
            .collect();
        Plan { tags, predicted_path: self.predicted_path.clone(), grasp_pose, grasp, objects }
    }

    /// The approach point on the way on from the via point of `m` to the grasp pose, if the
    /// straight way would cut back through `m`'s obstacle (seen or held estimate), or the arm
    /// on it would come too near an object.
    fn approach_after(&self, m: &Memory, grasp: &Point3<f64>) -> Option<Point3<f64>> {
        let via = self.via_point(m)?;
        approach_point(&via, grasp, &m.cylinder, self.settings.tagging.margin)
            .or_else(|| m.arm_blocked.then(|| approach_point_between(&via, grasp)))
    }

    /// Whether the palm is done with the current via or approach segment: near its goal and
    /// abreast of it on the way on to `onward`, or leaving it again after its closest
    /// approach, or no longer getting closer near it.
    fn waypoint_done(&mut self, palm: Point3<f64>, goal: Point3<f64>, onward: Point3<f64>) -> bool {
        let d = (palm - goal).norm();
        if d < self.closest_to_goal - STALL_PROGRESS {
            self.closest_to_goal = d;
            self.stalled_cycles = 0;
        } else {
            self.stalled_cycles += 1;
        }
        // a stable DS closes in on its attractor ever more slowly, and the servos leave
        // a few millimetres: near the goal and no longer getting closer is there
        let stalled = self.closest_to_goal < STALL_RADIUS && self.stalled_cycles >= STALL_CYCLES;
        let leaving = self.closest_to_goal < 2.0 * self.settings.switch_distance && d > self.closest_to_goal + 0.005;
        // abreast of the goal along the way on (horizontal), so that the next segment does
        // not cut the corner back past the obstacle
        let way_on = Vector3::new(onward.x - goal.x, onward.y - goal.y, 0.0);
        let ahead = way_on.try_normalize(1e-9).map_or(0.0, |u| (palm - goal).dot(&u));
        let arrived = d < self.settings.switch_distance && ahead >= -ABREAST_TOLERANCE;
        arrived || leaving || stalled
    }

    /// The segment the reach is in: the first tagged obstacle not yet passed, else the
    /// approach point after it (if the way on needs one), else the target, else (hand closed
    /// at the grasp) the lift.
    fn next_segment(&mut self, inputs: &PlannerInputs<'_>, target: &SeenObject, chosen: &Grasp) -> Segment {
        let grasp = chosen.palm_goal(&target.centre);
        if let (Some(cur), Some(palm)) = (self.current.clone(), inputs.palm) {
            match cur.kind {
                SegmentKind::Via => {
                    let onward = self
                        .memory
                        .iter()
                        .find(|m| m.label == cur.visual_target)
                        .and_then(|m| self.approach_after(m, &grasp))
                        .unwrap_or(grasp);
                    if self.waypoint_done(palm, cur.palm_goal, onward) {
                        self.passes += 1;
                        let pass = self.passes;
                        if let Some(m) = self.memory.iter_mut().find(|m| m.label == cur.visual_target) {
                            m.passed = true;
                            m.passed_as = pass;
                        }
                        self.approached = false;
                    }
                }
                SegmentKind::Approach => {
                    if self.waypoint_done(palm, cur.palm_goal, grasp) {
                        self.approached = true;
                    }
                }
                // the grasp under way does not turn back to an approach point
                SegmentKind::Grasp | SegmentKind::Lift => self.approached = true,
                SegmentKind::Stop => {}
            }
        }
        let lifting = self.current.as_ref().is_some_and(|c| c.kind == SegmentKind::Lift);
        let at_grasp = self.current.as_ref().is_some_and(|c| c.kind == SegmentKind::Grasp)
            && inputs.palm.is_some_and(|p| (p - grasp).norm() < self.settings.lift_distance)
            && inputs.hand_at_goal;
        if lifting || at_grasp {
            return Segment {
                index: 0,
                kind: SegmentKind::Lift,
                visual_target: target.label.clone(),
                visual_target_position: target.centre,
                palm_goal: self
                    .current
                    .as_ref()
                    .filter(|c| c.kind == SegmentKind::Lift)
                    .map(|c| c.palm_goal)
                    // lift_height above where the hand holds the target, which is within
                    // the switch distance of the grasp pose, not on it
                    .unwrap_or(inputs.palm.unwrap_or(grasp) + Vector3::z() * self.settings.lift_height),
                hand_configuration: self.settings.hand_grasp,
                hand_orientation: Some(chosen.hand),
                reason: String::new(),
            };
        }
        let via = self
            .memory
            .iter()
            .filter(|m| m.kind != CollisionKind::None && !m.passed)
            .min_by_key(|m| m.order)
            .and_then(|m| Some((m, self.via_point(m)?)));
        if let Some((m, via)) = via {
            return Segment {
                index: 0,
                kind: SegmentKind::Via,
                visual_target: m.label.clone(),
                visual_target_position: m.cylinder.centre,
                palm_goal: via,
                hand_configuration: self.settings.hand_preshape,
                hand_orientation: Some(self.settings.grasp.hand),
                reason: String::new(),
            };
        }
        let approach = if self.approached {
            None
        } else {
            self.memory
                .iter()
                .filter(|m| m.kind != CollisionKind::None && m.passed)
                .max_by_key(|m| m.passed_as)
                .and_then(|m| self.approach_after(m, &grasp))
        };
        Segment {
            index: 0,
            kind: if approach.is_some() { SegmentKind::Approach } else { SegmentKind::Grasp },
            visual_target: target.label.clone(),
            visual_target_position: target.centre,
            palm_goal: approach.unwrap_or(grasp),
            hand_configuration: if approach.is_some() { self.settings.hand_preshape } else { self.settings.hand_grasp },
            hand_orientation: Some(chosen.hand),
            reason: String::new(),
        }
    }
}

/// Progress toward a via point smaller than this does not count (m) ...
const STALL_PROGRESS: f64 = 0.001;
/// ... for this many planner cycles (0.5 s at 50 Hz), within this distance of the via point
/// (the forearm may hold the palm there against the obstacle): the palm has arrived.
const STALL_CYCLES: u32 = 25;
const STALL_RADIUS: f64 = 0.05;

/// The palm counts as abreast of a via point within this distance behind it (m).
const ABREAST_TOLERANCE: f64 = 0.003;

/// A segment's palm goal that moves less than this is not published again (m): vision's
/// estimates jitter by a few millimetres.
const GOAL_RESOLUTION: f64 = 0.005;
/// Nor a hand orientation that turns less than this (rad).
const ORIENTATION_RESOLUTION: f64 = 1e-3;

/// Whether two segments' hand orientations differ by more than [`ORIENTATION_RESOLUTION`]
/// (one given and the other not counts as a difference).
fn orientation_differs(a: Option<UnitQuaternion<f64>>, b: Option<UnitQuaternion<f64>>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => a.angle_to(&b) > ORIENTATION_RESOLUTION,
        (None, None) => false,
        _ => true,
    }
}

/// Palm positions at which the way from a via point down to the grasp pose is judged.
const WAY_DOWN_SAMPLES: usize = 3;

#[cfg(test)]
mod tests {
    use super::*;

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
        assert!(p.memory[0].kind == CollisionKind::Certain, "a passed obstacle keeps its tag");
        // at the grasp with the hand closed: lift 5 cm
        inputs.palm = Some(Point3::new(-0.25, -0.10, 0.0));
        inputs.hand_at_goal = true;
        let seg = p.step(&inputs).unwrap().segment.expect("lift");
        assert_eq!(seg.kind, SegmentKind::Lift);
        assert!((seg.palm_goal.z - 0.05).abs() < 1e-12);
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
