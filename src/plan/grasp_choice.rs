//! From which side the hand grasps the target: the first side, in order of preference, from
//! which the arm in its grasp posture keeps clear of every other object.
//!
//! The paper's forward model treats the palm as a point (seed 002 line 383) and sends the
//! forearm's sweep to the "likely collision" tag; it does not say what the arm does at the
//! grasp itself. With the iCub's hand beside the glass and the forearm running back from the
//! wrist toward the elbow, an obstacle standing 10–13 cm behind the target (toward the body)
//! lies under the forearm at the grasp, whatever way the palm came (measured in MuJoCo: the
//! forearm grazed the flute's rim in 7 of 20 random scenes). Turning the grasp about the
//! target's vertical axis ([`crate::robot::grasp::Grasp::turned`]) swings the forearm aside.
//!
//! For each azimuth φ in `azimuths` (preference order, the untouched grasp 0 first) the arm
//! model solves the grasp posture (palm IK with the hand orientation) and measures the least
//! distance between the arm's collision shapes and the other objects' cylinders ([`ArmFit`]).
//! The choice is the first φ whose posture reaches the hand orientation within
//! `max_orientation_error` and keeps `arm_clearance`; failing that, the clearest φ among those
//! within the orientation bound; failing that, the first φ.

use crate::plan::ArmFit;
use crate::robot::grasp::Grasp;

/// Tuning of the choice (ROS parameters of `forward_planner`).
#[derive(Debug, Clone, PartialEq)]
pub struct GraspChoiceParams {
    /// Azimuths to try, in order of preference (rad); the first is the fallback.
    pub azimuths: Vec<f64>,
    /// Least distance between the arm and every other object wanted at the grasp (m).
    pub arm_clearance: f64,
    /// Largest miss of the hand orientation in the grasp posture (rad): a grasp holds only
    /// for the hand orientation it was made for.
    pub max_orientation_error: f64,
    /// Least distance between the arm and every other object wanted on the straight way from
    /// a via point down to the grasp pose (m); nearer, the palm goes by the approach point.
    pub way_clearance: f64,
}

/// The azimuths tried by default (deg): 0, then 10° steps out to −90° (the right arm reaches
/// round behind the glass), +10° among them (turned that way the wrist runs out of range
/// soon: 5–13° of orientation error measured at +10…+20° for targets in front of the obstacle).
pub const GRASP_AZIMUTHS_DEG: [f64; 11] = [0.0, -10.0, 10.0, -20.0, -30.0, -40.0, -50.0, -60.0, -70.0, -80.0, -90.0];

impl Default for GraspChoiceParams {
    fn default() -> Self {
        GraspChoiceParams {
            azimuths: GRASP_AZIMUTHS_DEG.iter().map(|a| a.to_radians()).collect(),
            arm_clearance: 0.04,
            // 16°: at human_obs1–2 the arm keeps 3.8 cm from the obstacle only from −30° on,
            // which the wrist reaches within 14.4°; those grasps held, and with 8° (−10°) the
            // back of the hand touched the obstacle at the grasp (docs/results/loop.md)
            max_orientation_error: 16.0_f64.to_radians(),
            way_clearance: 0.015,
        }
    }
}

/// The grasp chosen, and how the arm fits it (None: no arm model, or the grasp pose is out
/// of the arm's reach).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraspChoice {
    pub azimuth: f64,
    pub grasp: Grasp,
    pub fit: Option<ArmFit>,
}

/// Chooses among `base` turned by each azimuth; `fit` measures the arm in a grasp's posture
/// (None when it cannot reach the grasp pose).
pub fn choose(base: &Grasp, params: &GraspChoiceParams, mut fit: impl FnMut(&Grasp) -> Option<ArmFit>) -> GraspChoice {
    let mut best: Option<GraspChoice> = None;
    let mut first: Option<GraspChoice> = None;
    for &azimuth in &params.azimuths {
        let grasp = base.turned(azimuth);
        let f = fit(&grasp);
        let choice = GraspChoice { azimuth, grasp, fit: f };
        first.get_or_insert(choice);
        let Some(f) = f.filter(|f| f.orientation_error <= params.max_orientation_error) else { continue };
        if f.clearance >= params.arm_clearance {
            return choice;
        }
        if best.and_then(|b| b.fit).is_none_or(|b| f.clearance > b.clearance) {
            best = Some(choice);
        }
    }
    best.or(first).unwrap_or(GraspChoice { azimuth: 0.0, grasp: *base, fit: None })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> GraspChoiceParams {
        GraspChoiceParams {
            azimuths: vec![0.0, -0.2, 0.2, -0.4],
            arm_clearance: 0.03,
            max_orientation_error: 0.1,
            way_clearance: 0.015,
        }
    }

    /// `fit` answering from `fits` (clearance, orientation error) in the order of `params().azimuths`.
    fn answers(fits: &[(f64, f64)]) -> impl FnMut(&Grasp) -> Option<ArmFit> + '_ {
        let mut k = 0;
        move |_| {
            let (clearance, orientation_error) = fits[k];
            k += 1;
            Some(ArmFit { clearance, orientation_error })
        }
    }

    #[test]
    fn the_first_azimuth_that_keeps_the_arm_clear_is_chosen() {
        let c = choose(&Grasp::default(), &params(), answers(&[(0.01, 0.0), (0.04, 0.0), (0.05, 0.0), (0.06, 0.0)]));
        assert!((c.azimuth + 0.2).abs() < 1e-12, "{c:?}");
        assert_eq!(c.grasp, Grasp::default().turned(-0.2));
        assert_eq!(c.fit.map(|f| f.clearance), Some(0.04));
    }

    #[test]
    fn the_untouched_grasp_stays_when_the_arm_is_clear() {
        let c = choose(&Grasp::default(), &params(), |_| Some(ArmFit { clearance: 0.2, orientation_error: 0.0 }));
        assert_eq!(c.azimuth, 0.0);
        assert_eq!(c.grasp, Grasp::default());
    }

    #[test]
    fn a_side_the_wrist_cannot_turn_to_is_not_chosen_and_without_a_clear_side_the_clearest_is() {
        let c = choose(&Grasp::default(), &params(), answers(&[(0.0, 0.0), (0.02, 0.0), (0.5, 0.3), (0.01, 0.05)]));
        // +0.2 is clear by 0.5 m but misses the hand orientation by 0.3 rad
        assert!((c.azimuth + 0.2).abs() < 1e-12, "{c:?}");
    }

    #[test]
    fn out_of_reach_everywhere_falls_back_to_the_first_azimuth() {
        let c = choose(&Grasp::default(), &params(), |_| None);
        assert_eq!((c.azimuth, c.fit), (0.0, None));
    }
}
