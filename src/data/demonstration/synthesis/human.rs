//! The human numbers the synthesiser draws from, each with its source. Distributions given
//! by quartiles are drawn as normals with the median as mean and σ = IQR / 1.349.

use rand_chacha::ChaCha8Rng;

use crate::types::Normal;

/// A distribution known by its quartiles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quartiles {
    pub q1: f64,
    pub median: f64,
    pub q3: f64,
}

impl Quartiles {
    /// A normal draw with these quartiles, not below `floor`.
    pub fn draw(&self, rng: &mut ChaCha8Rng, floor: f64) -> f64 {
        normal(rng, self.median, (self.q3 - self.q1) / 1.349).max(floor)
    }
}

/// A normal draw ([`Normal`]).
pub fn normal(rng: &mut ChaCha8Rng, mean: f64, sd: f64) -> f64 {
    Normal::new(mean, sd).sample(rng)
}

/// Duration of one fixation on an obstructing obstacle [s]: quartiles 80 / 120 / 160 ms
/// (seed 002 §2.6.3, Fig. 6).
pub const OBSTACLE_FIXATION: Quartiles = Quartiles { q1: 0.080, median: 0.120, q3: 0.160 };
/// Shortest fixation [s]: the gaze steady for at least 80 ms (seed 002 §2.5).
pub const MIN_FIXATION: f64 = 0.080;
/// How long before the arm the gaze leaves the obstacle [s]: quartiles 120 / 200 / 280 ms
/// (seed 002 §2.6.4).
pub const GAZE_EXIT_LEAD: Quartiles = Quartiles { q1: 0.120, median: 0.200, q3: 0.280 };
/// Mean movement time [s]: the 200 ms lead is "~8 % of 2.4 s" (seed 002 §2.6.4).
pub const MOVEMENT_TIME: f64 = 2.4;
/// Spread of a subject's mean movement time (fraction; not in the seeds).
pub const SUBJECT_SPEED_SD: f64 = 0.10;
/// Spread of one trial's movement time about the subject's (fraction; not in the seeds).
pub const TRIAL_SPEED_SD: f64 = 0.06;
/// The gaze starts before the arm by a sensorimotor delay of 100–250 ms (seed 002 §2.6.4,
/// citing Wolpert et al.), drawn uniformly.
pub const GAZE_LEAD_ONSET: (f64, f64) = (0.100, 0.250);
/// Palm–obstacle safety distance, human 0.142 ± 0.01 m scaled by 0.5 for the iCub
/// (seed 002 §4.2): mean and spread across subjects.
pub const SAFETY_DISTANCE: (f64, f64) = (crate::plan::passing::SAFETY_DISTANCE, 0.005);
/// Probability that the obstacle is fixated, by position obs1 … obs8 (seed 002 Fig. 3b).
pub const OBSTACLE_FIXATED: [f64; 8] = [1.0, 1.0, 1.0, 1.0, 0.8, 0.2, 0.0, 0.0];
/// Palm distance from its goal [m] at which the grip aperture peaks and the hand begins to
/// close, mean and spread across subjects; from there the closing follows the palm's distance,
/// not the clock. Seed 002 §4.1 takes Ψ = ‖·‖ for the arm→hand coupling because the hand's
/// preshape is coupled to the distance from the target (Haggard & Wing 1991, 1995), so the
/// synthesised hand closes as a function of that distance and the learned coupling finds one
/// hand configuration per distance. The distance is the iCub's, not a person's: its curling
/// fingers close around the flute without hooking it when they start within 1.2 cm of the palm's
/// goal (`starter_models::HAND_OPEN_DISTANCE`, found in MuJoCo); closing from 2.4 cm (the
/// aperture peak at 80 % of the movement time, the late end of the 60–80 % of Jeannerod 1984,
/// which this constant replaces) flicked 3–5 of 20 glasses over in the closed loop. On a 14 cm
/// minimum-jerk reach 1.2 cm are left at ~89 % of the movement time, so the peak comes later
/// than in a person's reach, still before contact. The spread is not in the seeds.
pub const CLOSURE_DISTANCE: (f64, f64) = (0.012, 0.001);
/// How much the second submovement (via point → target) overlaps the first, as a fraction
/// of the first's duration: the speed then has a minimum at the obstacle but does not stop
/// (seed 002 §2.6.1, Fig. 4; superposed submovements as in seed 000's via-posture detour).
pub const SUBMOVEMENT_OVERLAP: (f64, f64) = (0.25, 0.05);
/// A subject's spread of the grasp configuration about the grasp [rad] (not in the seeds).
pub const GRASP_SD: f64 = 0.03;
/// One trial's spread of the grasp about the subject's [rad] (not in the seeds).
pub const GRASP_TRIAL_SD: f64 = 0.02;
/// Largest delay of one finger's start behind the hand's, as a fraction of the opening or
/// closing (not in the seeds: the fingers of a grasp do not move in lockstep).
pub const FINGER_LAG_MAX: f64 = 0.3;
/// A subject's spread of the rest posture (torso pitch, yaw, shoulder abduction, flexion)
/// [rad] (not in the seeds).
pub const REST_SD: [f64; 4] = [0.03, 0.05, 0.08, 0.08];
/// Fixational noise of the retinal error once fixated [px] (not in the seeds: the seed's
/// fixation criterion allows 1° of gaze motion, ~6 px in the iCub's 320 px, 50° camera).
pub const FIXATION_NOISE_PX: f64 = 0.8;
/// Saccade duration by amplitude, the main sequence D = 21 ms + 2.2 ms/deg · A (Carpenter
/// 1988; not in the seeds).
pub fn saccade_duration(amplitude_deg: f64) -> f64 {
    0.021 + 0.0022 * amplitude_deg.abs()
}

/// The obstacle position index (1–8) of a human-study scene name `human_obsN`.
pub fn human_position(scene_name: &str) -> Option<usize> {
    scene_name.strip_prefix("human_obs")?.parse().ok().filter(|n| (1..=8).contains(n))
}

/// Minimum-jerk position fraction at phase `s` (clamped to [0, 1]): 10s³ − 15s⁴ + 6s⁵, the
/// bell-shaped speed of an unobstructed reach (Flash and Hogan 1985; seed 002 §2.6.1).
pub fn minimum_jerk(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn quartile_draws_have_the_quartiles() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut v: Vec<f64> = (0..20_000).map(|_| GAZE_EXIT_LEAD.draw(&mut rng, f64::NEG_INFINITY)).collect();
        v.sort_by(f64::total_cmp);
        let q = |p: f64| v[(p * v.len() as f64) as usize];
        assert!((q(0.25) - 0.120).abs() < 0.004 && (q(0.5) - 0.200).abs() < 0.004 && (q(0.75) - 0.280).abs() < 0.004);
    }

    #[test]
    fn minimum_jerk_is_bell_shaped_and_human_positions_parse() {
        assert_eq!(minimum_jerk(0.0), 0.0);
        assert_eq!(minimum_jerk(1.0), 1.0);
        assert!((minimum_jerk(0.5) - 0.5).abs() < 1e-12);
        assert_eq!(human_position("human_obs5"), Some(5));
        assert_eq!(human_position("human_obs9"), None);
        assert_eq!(human_position("default"), None);
    }
}
