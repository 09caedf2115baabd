//! The columns of a demonstration file and their units (docs/demonstration_format.md).
//!
//! A header names every column as `name[unit]`; a value is converted to the column's
//! canonical unit (m, rad, s, px) on reading, so that recordings in millimetres or degrees
//! train the same models. A unit of another kind than the column's (a palm in degrees) is
//! an error, not a guess.

use crate::robot::names;

/// What a column measures, which fixes its canonical unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    Time,
    Length,
    Angle,
    Pixels,
    /// A text label (no unit).
    Label,
}

impl Quantity {
    /// The canonical unit values are stored in.
    pub fn canonical(self) -> &'static str {
        match self {
            Quantity::Time => "s",
            Quantity::Length => "m",
            Quantity::Angle => "rad",
            Quantity::Pixels => "px",
            Quantity::Label => "",
        }
    }

    /// The factor that takes a value in `unit` to the canonical unit, or None when `unit`
    /// is not one of this quantity's.
    pub fn factor(self, unit: &str) -> Option<f64> {
        match (self, unit) {
            (Quantity::Time, "s") => Some(1.0),
            (Quantity::Time, "ms") => Some(1e-3),
            (Quantity::Length, "m") => Some(1.0),
            (Quantity::Length, "cm") => Some(1e-2),
            (Quantity::Length, "mm") => Some(1e-3),
            (Quantity::Angle, "rad") => Some(1.0),
            (Quantity::Angle, "deg") => Some(std::f64::consts::PI / 180.0),
            (Quantity::Pixels, "px") => Some(1.0),
            (Quantity::Label, "") => Some(1.0),
            _ => None,
        }
    }

    /// Largest magnitude a value in canonical units may plausibly have: a value beyond it
    /// says the unit in the header is not the one the numbers were written in.
    pub fn plausible_limit(self) -> f64 {
        match self {
            Quantity::Time => 1e6,
            Quantity::Length => 3.0,
            Quantity::Angle => 2.0 * std::f64::consts::PI,
            Quantity::Pixels => 1e4,
            Quantity::Label => f64::INFINITY,
        }
    }
}

/// One column of the format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Column {
    pub name: &'static str,
    pub quantity: Quantity,
    /// May be empty in a row (the obstacle's position when there is none).
    pub optional: bool,
}

const fn col(name: &'static str, quantity: Quantity) -> Column {
    Column { name, quantity, optional: false }
}

const fn opt(name: &'static str, quantity: Quantity) -> Column {
    Column { name, quantity, optional: true }
}

/// The trial a row belongs to (rows of a trial contiguous, time increasing).
pub const TRIAL: Column = col("trial", Quantity::Label);
pub const TIME: Column = col("t", Quantity::Time);
/// The arm/hand task segment: `via` (to the point that passes an obstacle) or `target`.
pub const SEGMENT: Column = col("segment", Quantity::Label);
/// What the gaze is bound for: `hand`, `obstacle` or `target`.
pub const GAZE_TARGET: Column = col("gaze_target", Quantity::Label);
/// Retinal error of the gaze target in the right camera (x right, y down), seed 002 §3.2.1.
pub const GAZE: [Column; 2] = [col("gaze_x", Quantity::Pixels), col("gaze_y", Quantity::Pixels)];
/// Palm centre in the root frame.
pub const PALM: [Column; 3] =
    [col("palm_x", Quantity::Length), col("palm_y", Quantity::Length), col("palm_z", Quantity::Length)];
/// Target object centre in the root frame.
pub const TARGET: [Column; 3] =
    [col("target_x", Quantity::Length), col("target_y", Quantity::Length), col("target_z", Quantity::Length)];
/// Obstacle centre in the root frame; empty when the trial has none.
pub const OBSTACLE: [Column; 3] =
    [opt("obstacle_x", Quantity::Length), opt("obstacle_y", Quantity::Length), opt("obstacle_z", Quantity::Length)];

/// The nine hand joints, named as in the URDF.
pub fn hand() -> [Column; 9] {
    names::RIGHT_HAND.map(|n| col(n, Quantity::Angle))
}

/// The four joints of the rest-posture model (seed 002 §3.3): torso pitch, torso yaw,
/// shoulder abduction (`r_shoulder_roll`), shoulder flexion (`r_shoulder_pitch`).
pub const POSTURE: [Column; 4] = [
    col("torso_pitch", Quantity::Angle),
    col("torso_yaw", Quantity::Angle),
    col("r_shoulder_roll", Quantity::Angle),
    col("r_shoulder_pitch", Quantity::Angle),
];

/// Every column of the format, in the order the writer puts them.
pub fn all() -> Vec<Column> {
    let mut c = vec![TRIAL, TIME, SEGMENT, GAZE_TARGET];
    c.extend(GAZE);
    c.extend(PALM);
    c.extend(hand());
    c.extend(POSTURE);
    c.extend(TARGET);
    c.extend(OBSTACLE);
    c
}

/// Splits a header field `name[unit]` (a label column has no unit).
pub fn split_header(field: &str) -> (&str, Option<&str>) {
    match field.find('[') {
        Some(i) if field.ends_with(']') => (field[..i].trim(), Some(field[i + 1..field.len() - 1].trim())),
        _ => (field.trim(), None),
    }
}

/// The header field the writer puts for `c`.
pub fn header_field(c: &Column) -> String {
    match c.quantity {
        Quantity::Label => c.name.to_string(),
        q => format!("{}[{}]", c.name, q.canonical()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_column_name_is_unique_and_round_trips_through_its_header() {
        let all = all();
        for (i, c) in all.iter().enumerate() {
            assert!(all[i + 1..].iter().all(|o| o.name != c.name), "{} twice", c.name);
            let h = header_field(c);
            let (name, unit) = split_header(&h);
            assert_eq!(name, c.name);
            assert_eq!(c.quantity.factor(unit.unwrap_or("")), Some(1.0), "{h}");
        }
    }

    #[test]
    fn units_convert_within_their_kind_only() {
        assert_eq!(Quantity::Length.factor("mm"), Some(1e-3));
        assert!((Quantity::Angle.factor("deg").unwrap() - 0.017453292519943295).abs() < 1e-15);
        assert_eq!(Quantity::Length.factor("deg"), None);
        assert_eq!(Quantity::Angle.factor("m"), None);
        assert_eq!(split_header("palm_x [ mm ]"), ("palm_x", Some("mm")));
        assert_eq!(split_header("trial"), ("trial", None));
    }
}
