//! The three DS states of seed 002 (§3.2.1), each in its own unit, and the gains of a
//! slave level (Algorithm 1), so that pixels, metres and radians cannot be swapped.

use nalgebra::{SVector, Vector2, Vector3};
use serde::{Deserialize, Serialize};

/// Number of iCub hand joints in the hand state.
pub const HAND_DOF: usize = 9;

/// `ξe`: offset of the visual target's blob centroid from the right camera's principal
/// point, in pixels (x image right, y image down). Attractor 0.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RetinalError {
    pub px: Vector2<f64>,
}

/// `ξa`: palm centre minus the arm's current goal, in metres, root frame. Attractor 0.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PalmOffset {
    pub m: Vector3<f64>,
}

/// `ξh`: the nine hand joints minus the hand goal configuration, in radians. Attractor 0.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HandOffset {
    pub rad: SVector<f64, HAND_DOF>,
}

impl RetinalError {
    pub fn new(px: Vector2<f64>) -> Self {
        Self { px }
    }
}

impl PalmOffset {
    pub fn new(m: Vector3<f64>) -> Self {
        Self { m }
    }
}

impl HandOffset {
    pub fn new(rad: SVector<f64, HAND_DOF>) -> Self {
        Self { rad }
    }
}

/// Gains of a slave level (Algorithm 1): `ξ̇ = f(β (ξ − ξ̃))`, `ξ ← ξ + α ξ̇ Δt`.
/// `α` scales the slave's speed, `β` how strongly it is pulled to its coupled state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gains {
    pub alpha: f64,
    pub beta: f64,
}

impl Default for Gains {
    /// α = β = 1, the paper's default.
    fn default() -> Self {
        Gains { alpha: 1.0, beta: 1.0 }
    }
}

impl Gains {
    /// Both gains finite and positive.
    pub fn is_valid(&self) -> bool {
        self.alpha.is_finite() && self.alpha > 0.0 && self.beta.is_finite() && self.beta > 0.0
    }
}
