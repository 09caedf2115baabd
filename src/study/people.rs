//! What the study's people did (seed 002 §2.6, Fig. 3, 4 and 7, footnote 4), per obstacle
//! position obs1 … obs8, and the bands within which the robot counts as doing the same.

/// The side people passed the obstacle on (Fig. 3a).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PeopleSide {
    Anterior,
    Ventral,
    /// Both sides seen (obs4: 5 of 8 anterior).
    Either,
}

/// Fig. 3a: obs1–4 passed anteriorly (obs4 by 5 of 8), obs5–8 ventrally.
pub const SIDE: [PeopleSide; 8] = [
    PeopleSide::Anterior,
    PeopleSide::Anterior,
    PeopleSide::Anterior,
    PeopleSide::Either,
    PeopleSide::Ventral,
    PeopleSide::Ventral,
    PeopleSide::Ventral,
    PeopleSide::Ventral,
];

/// Fig. 3b: the share of trials in which the obstacle was fixated.
pub const FIXATED: [f64; 8] = [1.0, 1.0, 1.0, 1.0, 0.8, 0.2, 0.0, 0.0];

/// Footnote 4: the share of trials in which a hand that does not avoid hits the obstacle
/// (obs2–4 always, obs1 and obs5 in 6 of 8, obs6–8 never).
pub const HIT_WITHOUT_AVOIDANCE: [f64; 8] = [0.75, 1.0, 1.0, 1.0, 0.75, 0.0, 0.0, 0.0];

/// Fig. 7: the gaze leaves the obstacle this long before the arm [s], mean and SD ...
pub const GAZE_EXIT_LEAD: (f64, f64) = (0.22, 0.14);
/// ... and the correlation of gaze exit with arm exit times across trials.
pub const EXIT_CORRELATION: f64 = 0.90;

/// Acceptance: the mean lead within this band [s] ...
pub const LEAD_BAND: (f64, f64) = (0.10, 0.35);
/// ... with a positive lead in at least this share of the fixated trials ...
pub const POSITIVE_LEAD_SHARE: f64 = 0.85;
/// ... and the exits correlated at least this much.
pub const MIN_CORRELATION: f64 = 0.7;
/// Acceptance: the tagged positions pass at d_safety within this [m].
pub const DISTANCE_BAND: f64 = 0.01;
/// Acceptance: when the obstacle is fixated the palm's speed has a minimum below this share of
/// its peak so far ...
pub const VIA_SPEED_DIP: f64 = 0.6;
/// ... within this distance of the via point [m];
pub const VIA_NEAR: f64 = 0.03;
/// otherwise a single peak between these shares of the movement.
pub const PEAK_WINDOW: (f64, f64) = (0.10, 0.90);

/// The trials of `n` in which people fixated the obstacle (rounded), and the band of counts
/// that is "within one trial" of it.
pub fn fixated_band(position: usize, n: usize) -> (usize, usize) {
    count_band(FIXATED[position - 1], n)
}

/// The band of counts of `n` within one trial of people's hits without avoidance.
pub fn hit_band(position: usize, n: usize) -> (usize, usize) {
    count_band(HIT_WITHOUT_AVOIDANCE[position - 1], n)
}

/// People's share of `n` trials, rounded both ways and widened by one trial (the study's
/// fixation rates are of 8 subjects; 80 % of 8 is 6.4, so 6 or 7, then 5–8).
fn count_band(share: f64, n: usize) -> (usize, usize) {
    let x = share * n as f64;
    let (lo, hi) = (x.floor() as usize, x.ceil() as usize);
    (lo.saturating_sub(1), (hi + 1).min(n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bands_are_one_trial_about_peoples_counts() {
        assert_eq!(fixated_band(1, 8), (7, 8));
        assert_eq!(fixated_band(5, 8), (5, 8));
        assert_eq!(fixated_band(6, 8), (0, 3));
        assert_eq!(fixated_band(8, 8), (0, 1));
        assert_eq!(hit_band(1, 8), (5, 7));
        assert_eq!(hit_band(2, 2), (1, 2));
        assert_eq!(hit_band(7, 2), (0, 1));
    }
}
