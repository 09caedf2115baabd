//! From which side the hand grasps the target, and whether the arm keeps clear on the way
//! down to it (seed 002 leaves the grasp to the hand DS; the side is this planner's).
//!
//! On every re-plan before the grasp is under way, the side is chosen so that the arm's grasp
//! posture keeps clear of the other objects ([`crate::plan::grasp_choice`]); the grasp pose
//! and the hand orientation of the approach, grasp and lift segments follow it.

use super::settings::PlannerSettings;
use super::tag_memory::TagMemory;
use crate::plan::grasp_choice::{choose, GraspChoice};
use crate::plan::{ArmModel, SeenObject};
use crate::robot::grasp::Grasp;

/// Palm positions at which the way from a via point down to the grasp pose is judged.
const WAY_DOWN_SAMPLES: usize = 3;

/// The side to grasp `target` from, with the arm kept clear of every remembered object. The
/// side chosen before (`current`) stays while it still keeps the arm clear, so that the hand
/// does not turn back and forth with the estimates' jitter.
pub fn choose_side(
    arm: &impl ArmModel,
    settings: &PlannerSettings,
    memory: &TagMemory,
    current: Option<GraspChoice>,
    target: &SeenObject,
) -> GraspChoice {
    let others = memory.cylinders();
    let fit = |g: &Grasp| arm.fit(&g.palm_goal(&target.centre), &g.hand, &others);
    let params = &settings.grasp_choice;
    if let Some(current) = current {
        let refit = fit(&current.grasp);
        let still = refit.is_some_and(|f| {
            f.clearance >= params.arm_clearance && f.orientation_error <= params.max_orientation_error
        });
        if still {
            return GraspChoice { fit: refit, ..current };
        }
    }
    choose(&settings.grasp, params, fit)
}

/// For each obstacle in the way not yet passed: whether the arm, on the straight way from its
/// via point to the grasp pose of `choice`, comes nearer than `way_clearance` to a remembered
/// object. The way is judged at `WAY_DOWN_SAMPLES` palm positions between them (excluding
/// both ends: the grasp posture is the grasp choice's), each posture by palm IK with the
/// grasp's hand orientation, toward which the arm turns the hand on the way.
pub fn judge_ways_down(
    arm: &impl ArmModel,
    settings: &PlannerSettings,
    memory: &mut TagMemory,
    choice: &GraspChoice,
    target: &SeenObject,
) {
    let grasp = choice.grasp.palm_goal(&target.centre);
    let others = memory.cylinders();
    let wanted = settings.grasp_choice.way_clearance;
    for m in memory.iter_mut() {
        let Some(via) = m.via_point(&settings.tagging).filter(|_| m.in_the_way() && !m.passed) else { continue };
        m.arm_blocked = (1..=WAY_DOWN_SAMPLES).any(|k| {
            let palm = via + (grasp - via) * (k as f64 / (WAY_DOWN_SAMPLES + 1) as f64);
            arm.fit(&palm, &choice.grasp.hand, &others).is_some_and(|f| f.clearance < wanted)
        });
    }
}
