//! Demonstrations, in two formats:
//!
//! - the **trajectories** a dynamical system learns from, `{ξₜⁿ, ξ̇ₜⁿ}` (seed 002 §3.1;
//!   [`trajectory`]), in their CSV `demo, t, x1 … xd` ([`trajectory_csv`]; the LASA
//!   handwriting set's too);
//! - **eye–arm–hand recordings** (seed 002 §2, §3.2.1): what a recording of a person or of the
//!   running suite holds per sample (this module's types), the CSV it is written in ([`csv`],
//!   [`columns`], docs/demonstration_format.md), and the trajectories each model learns from
//!   ([`extract`]). The synthesised human study writes them ([`synthesis`]); a bag of the
//!   running suite reads as one (`bag::demonstration`).

pub mod columns;
pub mod csv;
pub mod extract;
pub mod synthesis;
pub mod trajectory;
pub mod trajectory_csv;

use crate::types::HAND_DOF;
use std::fmt;
use std::str::FromStr;

pub use csv::{read_recording, read_recordings, write_recording, DemonstrationError};

/// The arm/hand task segment a sample belongs to (the planner's segments).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Segment {
    /// To the point that passes an obstacle at the safety distance.
    Via,
    /// To the grasp of the target.
    Target,
}

/// What the gaze is bound for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GazeTarget {
    /// Each trial starts with the gaze on the hand (seed 002 §2.2).
    Hand,
    Obstacle,
    Target,
}

macro_rules! label {
    ($t:ty, $($v:ident => $s:literal),+) => {
        impl $t {
            pub fn as_str(self) -> &'static str {
                match self { $(Self::$v => $s),+ }
            }
        }
        impl FromStr for $t {
            type Err = crate::types::UnknownName;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                match s {
                    $($s => Ok(Self::$v),)+
                    other => Err(crate::types::UnknownName::new(stringify!($t), other, [$($s),+].join(", "))),
                }
            }
        }
        impl fmt::Display for $t {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}
label!(Segment, Via => "via", Target => "target");
label!(GazeTarget, Hand => "hand", Obstacle => "obstacle", Target => "target");

/// One sample of a recording, in canonical units (s, px, m, rad), root frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub t: f64,
    pub segment: Segment,
    pub gaze_target: GazeTarget,
    /// Retinal error of the gaze target in the right camera.
    pub gaze: [f64; 2],
    pub palm: [f64; 3],
    /// The nine hand joints (`robot::names::RIGHT_HAND` order).
    pub hand: [f64; HAND_DOF],
    /// Torso pitch, torso yaw, shoulder abduction, shoulder flexion.
    pub posture: [f64; 4],
    pub target: [f64; 3],
    pub obstacle: Option<[f64; 3]>,
}

/// One reach-and-grasp, samples in time order.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    pub name: String,
    pub samples: Vec<Sample>,
}

/// The trials of one or more files.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Recording {
    /// Where the trials came from, for messages.
    pub source: String,
    pub trials: Vec<Trial>,
}

impl Recording {
    /// Appends another recording's trials (names must stay unique: they are prefixed
    /// with the file when they clash).
    pub fn extend(&mut self, other: Recording) {
        for mut trial in other.trials {
            if self.trials.iter().any(|t| t.name == trial.name) {
                trial.name = format!("{}:{}", other.source, trial.name);
            }
            self.trials.push(trial);
        }
        self.source = if self.source.is_empty() { other.source } else { format!("{}, {}", self.source, other.source) };
    }

    pub fn n_samples(&self) -> usize {
        self.trials.iter().map(|t| t.samples.len()).sum()
    }
}
