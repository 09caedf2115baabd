//! Where scene objects may be moved: the box above the table top, within its edges.
//!
//! A perturbation (seed 002 §4.2: the target jumps while the hand approaches it) moves an
//! object on the table. A displacement that carries it off the table, under it or metres
//! away is refused with this box named: MuJoCo meets a position past its `mjMAXVAL` (1e10)
//! by resetting the whole simulation (time and posture back to the start), and an object
//! kilometres away is no experiment.

use nalgebra::Vector3;

/// How far below the table top an object's origin may go [m] (a base slightly inside the
/// top is pushed out by the contact).
const BELOW_TOP: f64 = 0.02;
/// How far above the table top an object's origin may go [m] (held up by a hand, dropped).
const ABOVE_TOP: f64 = 0.6;

/// An axis-aligned box in the root frame [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Workspace {
    pub min: Vector3<f64>,
    pub max: Vector3<f64>,
}

impl Workspace {
    /// Over a table's top face (centre `[cx, cy]`, half sizes `[hx, hy]`, at height `top`),
    /// from [`BELOW_TOP`] below it to [`ABOVE_TOP`] above (the scene's table:
    /// `scene::Table::workspace`).
    pub fn above(centre: [f64; 2], half_size: [f64; 2], top: f64) -> Self {
        let ([cx, cy], [hx, hy]) = (centre, half_size);
        Workspace {
            min: Vector3::new(cx - hx, cy - hy, top - BELOW_TOP),
            max: Vector3::new(cx + hx, cy + hy, top + ABOVE_TOP),
        }
    }

    /// Whether `p` lies inside (bounds included); false for a non-finite point.
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        (0..3).all(|k| p[k] >= self.min[k] && p[k] <= self.max[k])
    }
}

impl std::fmt::Display for Workspace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (a, b) = (self.min, self.max);
        write!(f, "x {:.2}..{:.2}, y {:.2}..{:.2}, z {:.2}..{:.2} m", a.x, b.x, a.y, b.y, a.z, b.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_box_spans_the_table_top_and_refuses_points_off_it() {
        let w = Workspace::above([-0.4, 0.0], [0.2, 0.5], 0.32);
        assert!(w.contains(&Vector3::new(-0.4, 0.0, 0.35)));
        assert!(w.contains(&Vector3::new(-0.2, 0.5, 0.32)), "corner of the top");
        assert!(!w.contains(&Vector3::new(-0.1, 0.0, 0.35)), "beyond the edge");
        assert!(!w.contains(&Vector3::new(-0.4, 0.0, 0.25)), "under the top");
        assert!(!w.contains(&Vector3::new(-0.4, 0.0, 1.0)), "far above");
        assert!(!w.contains(&Vector3::new(f64::NAN, 0.0, 0.35)));
        assert!(w.to_string().starts_with("x -0.60..-0.20"), "{w}");
    }
}
