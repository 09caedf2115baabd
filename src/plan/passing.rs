//! How an obstacle is passed: on which side, and the numbers of the tagging and the via point
//! (seed 002 §3.2 end, §3.3: the hand grown into a margin, the palm passing at d_safety), each
//! written once here.

/// On which side of an obstacle the hand passes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PassSide {
    /// Away from the body (−x of the obstacle).
    Anterior,
    /// Toward the body (+x of the obstacle), between it and the body.
    Ventral,
}

/// How obstacles are grown and passed: the tagging's margin, the via point's distance and
/// height, the tie band (`super::tagging::tag_objects`, `super::via_points`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaggingParams {
    /// Added to the radius and to the half-height of each cylinder, ≥ 0 (default 0.05 m).
    pub margin: f64,
    /// Distance along x from the obstacle centre to the via point, ≥ 0 (default 0.071 m).
    pub safety_distance: f64,
    /// |c.x − x_path| at or below this counts as a tie and is passed anteriorly, ≥ 0 (default 0.005 m).
    pub tie_band: f64,
    /// Height of the via point above the obstacle's top (unscaled cylinder), ≥ 0 (default 0.04 m).
    pub pass_height: f64,
}

/// The cylinders' margin for the robot hand around the palm point [m] (the human-study
/// scenes set 0.025: `planner_margin`).
pub const MARGIN: f64 = 0.05;
/// Palm centre to obstacle centre along x at the via point, d_safety [m]: people's
/// 0.142 ± 0.01 m (seed 002 §4.2) scaled by 0.5 for the iCub.
pub const SAFETY_DISTANCE: f64 = 0.071;
/// |c.x − x_path| counted as on the line [m].
pub const TIE_BAND: f64 = 0.005;
/// The via point's height above the obstacle's top [m].
pub const PASS_HEIGHT: f64 = 0.04;

impl Default for TaggingParams {
    /// The numbers above, the one place they are written (the planner's parameters and the
    /// synthesiser take them from here).
    fn default() -> Self {
        Self { margin: MARGIN, safety_distance: SAFETY_DISTANCE, tie_band: TIE_BAND, pass_height: PASS_HEIGHT }
    }
}
