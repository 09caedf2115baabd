//! The task segments of a reach, one at a time (seed 002 §3.3): one per obstacle in the way
//! not yet passed (gaze on the obstacle, palm to the via point, hand to the passing preshape),
//! then the target (gaze on it, palm to the grasp pose, hand to the grasp), then the lift.
//!
//! - A stable DS never passes its attractor, so a via segment ends on distance: when the palm
//!   is within `switch_distance` of the via point and abreast of it on the way on to the
//!   target, or when it leaves the via point again after its closest approach (line 211), or
//!   stalls near it.
//! - Approach: when the straight way from the last via point to the grasp pose would cut back
//!   through the obstacle just passed, a segment toward the target's approach point comes
//!   first (gaze on the target, hand open), ended the same way as a via segment; so does one
//!   when the palm's way is clear but the arm on it would come nearer than `way_clearance` to
//!   an object. Once the grasp segment has begun, no approach segment comes back.
//! - The via segments keep the untouched grasp's hand orientation, so the hand does not turn
//!   near the obstacle it passes; the approach, grasp and lift take the chosen side's.
//! - A segment is numbered anew when its kind or gaze target changes; a palm goal that moves
//!   less than `GOAL_RESOLUTION` is not a change (vision's estimates jitter by millimetres).

use nalgebra::{Point3, UnitQuaternion, Vector3};

use super::cycle::PlannerInputs;
use super::settings::PlannerSettings;
use super::tag_memory::TagMemory;
use crate::plan::SeenObject;
use crate::robot::grasp::Grasp;
use crate::types::{Segment, SegmentKind};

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

/// What the sequencer goes by in one cycle.
#[derive(Clone, Copy)]
pub struct Now<'a> {
    pub settings: &'a PlannerSettings,
    pub inputs: &'a PlannerInputs<'a>,
    /// The target's estimate (tracked).
    pub target: &'a SeenObject,
    /// The grasp from the chosen side.
    pub chosen: &'a Grasp,
}

/// The segment under way and how the palm is doing in it.
#[derive(Debug, Clone)]
pub struct SegmentSequencer {
    current: Option<Segment>,
    counter: u32,
    closest_to_goal: f64,
    stalled_cycles: u32,
    /// The palm has been at the approach point of this grasp.
    approached: bool,
}

impl Default for SegmentSequencer {
    fn default() -> Self {
        SegmentSequencer {
            current: None,
            counter: 0,
            closest_to_goal: f64::INFINITY,
            stalled_cycles: 0,
            approached: false,
        }
    }
}

impl SegmentSequencer {
    pub fn current(&self) -> Option<&Segment> {
        self.current.as_ref()
    }

    /// A new segment number; the palm's progress is counted again.
    fn begin(&mut self) -> u32 {
        self.counter += 1;
        self.closest_to_goal = f64::INFINITY;
        self.stalled_cycles = 0;
        self.counter
    }

    /// A stop segment with the current segment's targets, the palm goal at `palm`; the next
    /// segment of another kind goes on from there.
    pub fn stop(&mut self, settings: &PlannerSettings, reason: String, palm: Option<Point3<f64>>) -> Segment {
        let base = self.current.take();
        let seg = Segment {
            index: self.begin(),
            kind: SegmentKind::Stop,
            visual_target: base.as_ref().map_or_else(|| settings.target_label.clone(), |b| b.visual_target.clone()),
            visual_target_position: base.as_ref().map_or(Point3::origin(), |b| b.visual_target_position),
            palm_goal: palm.or(base.as_ref().map(|b| b.palm_goal)).unwrap_or(Point3::origin()),
            hand_configuration: base.as_ref().map_or(settings.hand_preshape, |b| b.hand_configuration),
            hand_orientation: base.as_ref().map_or(Some(settings.grasp.hand), |b| b.hand_orientation),
            reason,
        };
        self.current = Some(seg.clone());
        seg
    }

    /// One cycle: ends the current via or approach segment when the palm is done with it,
    /// and returns the segment the reach is in when it differs from the one sent.
    pub fn step(&mut self, memory: &mut TagMemory, now: &Now<'_>) -> Option<Segment> {
        let mut seg = self.next_segment(memory, now);
        let changed = self.current.as_ref().is_none_or(|c| {
            c.kind != seg.kind
                || c.visual_target != seg.visual_target
                || (c.palm_goal - seg.palm_goal).norm() > GOAL_RESOLUTION
                || c.hand_configuration != seg.hand_configuration
                || orientation_differs(c.hand_orientation, seg.hand_orientation)
        });
        if !changed {
            return None;
        }
        let renumber = self.current.as_ref().is_none_or(|c| c.kind != seg.kind || c.visual_target != seg.visual_target);
        seg.index = if renumber { self.begin() } else { self.counter };
        self.current = Some(seg.clone());
        Some(seg)
    }

    /// Whether the palm is done with the current via or approach segment: near its goal and
    /// abreast of it on the way on to `onward`, or leaving it again after its closest
    /// approach, or no longer getting closer near it.
    fn waypoint_done(
        &mut self,
        switch_distance: f64,
        palm: Point3<f64>,
        goal: Point3<f64>,
        onward: Point3<f64>,
    ) -> bool {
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
        let leaving = self.closest_to_goal < 2.0 * switch_distance && d > self.closest_to_goal + 0.005;
        // abreast of the goal along the way on (horizontal), so that the next segment does
        // not cut the corner back past the obstacle
        let way_on = Vector3::new(onward.x - goal.x, onward.y - goal.y, 0.0);
        let ahead = way_on.try_normalize(1e-9).map_or(0.0, |u| (palm - goal).dot(&u));
        let arrived = d < switch_distance && ahead >= -ABREAST_TOLERANCE;
        arrived || leaving || stalled
    }

    /// The segment the reach is in: the first tagged obstacle not yet passed, else the
    /// approach point after it (if the way on needs one), else the target, else (hand closed
    /// at the grasp) the lift.
    fn next_segment(&mut self, memory: &mut TagMemory, now: &Now<'_>) -> Segment {
        let Now { settings, inputs, target, chosen } = *now;
        let tagging = &settings.tagging;
        let grasp = chosen.palm_goal(&target.centre);
        if let (Some(cur), Some(palm)) = (self.current.clone(), inputs.palm) {
            match cur.kind {
                SegmentKind::Via => {
                    let onward =
                        memory.get(&cur.visual_target).and_then(|m| m.approach_after(&grasp, tagging)).unwrap_or(grasp);
                    if self.waypoint_done(settings.switch_distance, palm, cur.palm_goal, onward) {
                        memory.pass(&cur.visual_target);
                        self.approached = false;
                    }
                }
                SegmentKind::Approach => {
                    if self.waypoint_done(settings.switch_distance, palm, cur.palm_goal, grasp) {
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
            && inputs.palm.is_some_and(|p| (p - grasp).norm() < settings.lift_distance)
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
                    .unwrap_or(inputs.palm.unwrap_or(grasp) + Vector3::z() * settings.lift_height),
                hand_configuration: settings.hand_grasp,
                hand_orientation: Some(chosen.hand),
                reason: String::new(),
            };
        }
        if let Some((m, via)) = memory.next_to_pass().and_then(|m| Some((m, m.via_point(tagging)?))) {
            return Segment {
                index: 0,
                kind: SegmentKind::Via,
                visual_target: m.label.clone(),
                visual_target_position: m.cylinder.centre,
                palm_goal: via,
                hand_configuration: settings.hand_preshape,
                hand_orientation: Some(settings.grasp.hand),
                reason: String::new(),
            };
        }
        let approach =
            if self.approached { None } else { memory.last_passed().and_then(|m| m.approach_after(&grasp, tagging)) };
        Segment {
            index: 0,
            kind: if approach.is_some() { SegmentKind::Approach } else { SegmentKind::Grasp },
            visual_target: target.label.clone(),
            visual_target_position: target.centre,
            palm_goal: approach.unwrap_or(grasp),
            hand_configuration: if approach.is_some() { settings.hand_preshape } else { settings.hand_grasp },
            hand_orientation: Some(chosen.hand),
            reason: String::new(),
        }
    }
}

/// Whether two segments' hand orientations differ by more than [`ORIENTATION_RESOLUTION`]
/// (one given and the other not counts as a difference).
fn orientation_differs(a: Option<UnitQuaternion<f64>>, b: Option<UnitQuaternion<f64>>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => a.angle_to(&b) > ORIENTATION_RESOLUTION,
        (None, None) => false,
        _ => true,
    }
}
