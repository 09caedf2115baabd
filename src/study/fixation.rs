//! Fixations as seed 002 defines them (§2.5): the gaze steady for at least 80 ms within 1°;
//! a fixation is on an object when its direction meets the object or passes within the 3°
//! functional fovea of it.

use nalgebra::{Point3, Unit, Vector3};

use super::gaze_track::{angle, GazeSample};

/// Shortest fixation [s] (seed 002 §2.5).
pub const MIN_DURATION: f64 = 0.080;
/// Largest angle of a fixation's samples from its first [rad] (1°, seed 002 §2.5).
pub const DISPERSION: f64 = std::f64::consts::PI / 180.0;
/// The functional fovea [rad] (3°, seed 002 §2.5).
pub const FOVEA: f64 = 3.0 * std::f64::consts::PI / 180.0;

/// One fixation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fixation {
    /// First and last sample's time [s].
    pub start: f64,
    pub end: f64,
    /// The camera's centre and the mean gaze direction over the fixation.
    pub origin: Point3<f64>,
    pub direction: Unit<Vector3<f64>>,
}

impl Fixation {
    /// Whether the fixation is on a ball of `radius` about `centre`: its direction within
    /// the fovea of the ball's outline.
    pub fn is_on(&self, centre: &Point3<f64>, radius: f64) -> bool {
        let to = centre - self.origin;
        let half_size = (radius / to.norm().max(radius)).asin();
        angle(&self.direction, &to) <= FOVEA + half_size
    }
}

/// The fixations of a gaze track (time-ordered samples): windows of samples within
/// [`DISPERSION`] of the window's first that last [`MIN_DURATION`] or more (dispersion
/// threshold identification); a fixation longer than the window is cut into consecutive ones.
pub fn fixations(track: &[GazeSample]) -> Vec<Fixation> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < track.len() {
        let first = &track[i];
        let mut j = i;
        while j + 1 < track.len() && angle(&first.direction, &track[j + 1].direction) <= DISPERSION {
            j += 1;
        }
        if track[j].t - first.t >= MIN_DURATION {
            let window = &track[i..=j];
            let n = window.len() as f64;
            let direction = window.iter().map(|s| s.direction.into_inner()).sum::<Vector3<f64>>() / n;
            let origin = Point3::from(window.iter().map(|s| s.origin.coords).sum::<Vector3<f64>>() / n);
            out.push(Fixation { start: first.t, end: track[j].t, origin, direction: Unit::new_normalize(direction) });
            i = j + 1;
        } else {
            i += 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, yaw_deg: f64) -> GazeSample {
        let a = yaw_deg.to_radians();
        GazeSample { t, origin: Point3::origin(), direction: Unit::new_normalize(Vector3::new(a.sin(), 0.0, a.cos())) }
    }

    #[test]
    fn a_steady_gaze_of_80_ms_is_a_fixation_and_a_saccade_is_not() {
        // 100 Hz: 0–150 ms at 0°, a 40 ms saccade to 20°, 60 ms there (too short), then 100 ms at 21°
        let mut track: Vec<GazeSample> = (0..=15).map(|k| sample(k as f64 * 0.01, 0.0)).collect();
        track.extend((1..=4).map(|k| sample(0.15 + k as f64 * 0.01, 5.0 * k as f64)));
        track.extend((1..=6).map(|k| sample(0.19 + k as f64 * 0.01, 20.0)));
        track.extend((1..=11).map(|k| sample(0.25 + k as f64 * 0.01, 21.5)));
        let f = fixations(&track);
        assert_eq!(f.len(), 2, "{f:?}");
        assert!((f[0].start, f[0].end) == (0.0, 0.15));
        assert!((f[1].start - 0.26).abs() < 1e-9 && (f[1].end - 0.36).abs() < 1e-9, "{:?}", f[1]);
        // on an object 1 m away straight ahead (radius 2 cm) and not on one 10° aside
        assert!(f[0].is_on(&Point3::new(0.0, 0.0, 1.0), 0.02));
        assert!(!f[0].is_on(&Point3::new(10f64.to_radians().sin(), 0.0, 10f64.to_radians().cos()), 0.02));
        assert!(
            f[0].is_on(&Point3::new(3.5f64.to_radians().sin(), 0.0, 3.5f64.to_radians().cos()), 0.02),
            "3° + the object's own size"
        );
    }
}
