//! Physics that diverges: detected after each step, undone, reported.
//!
//! MuJoCo checks the state after each step (`mj_checkPos`, `mj_checkVel`, `mj_checkAcc`): a
//! non-finite value or one past `mjMAXVAL` (1e10) raises the warning `mjWARN_BADQPOS`,
//! `mjWARN_BADQVEL` or `mjWARN_BADQACC` and **resets the simulation** (`mj_resetData`: time 0,
//! the model's default posture, controls zero) and carries on from there. Seen from outside,
//! time jumps back and the robot slumps. [`StateGuard`] keeps the integration state of the
//! step before (time, qpos, qvel, act, controls, warm start: `mjSTATE_INTEGRATION`), compares
//! the warning counters and the time across the step, and on a divergence puts the state
//! back, so that the last good state is what the node holds and reports.

use std::sync::Arc;

use mujoco_rs::prelude::*;

/// The simulator's MuJoCo data.
type Data = MjData<Arc<MjModel>>;

/// One physics step that MuJoCo could not take.
#[derive(Debug, Clone, PartialEq)]
pub struct Divergence {
    /// Sim time of the last good state [s].
    pub time_s: f64,
    /// What MuJoCo found ("bad qacc (non-finite or past 1e10) at dof 42", "time went back").
    pub what: String,
}

impl std::fmt::Display for Divergence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the physics diverged after sim time {:.3} s: {}", self.time_s, self.what)
    }
}

/// The warnings that come with MuJoCo's automatic reset, with what they mean.
const RESET_WARNINGS: [(MjtWarning, &str); 3] = [
    (MjtWarning::mjWARN_BADQPOS, "bad qpos"),
    (MjtWarning::mjWARN_BADQVEL, "bad qvel"),
    (MjtWarning::mjWARN_BADQACC, "bad qacc"),
];

/// Warning counters of [`RESET_WARNINGS`] and where the last one was raised.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct WarningCounts {
    pub number: [i32; 3],
    pub lastinfo: [i32; 3],
}

impl WarningCounts {
    pub fn of(data: &Data) -> Self {
        let w = data.warning();
        let mut c = WarningCounts::default();
        for (k, (kind, _)) in RESET_WARNINGS.iter().enumerate() {
            c.number[k] = w[*kind as usize].number;
            c.lastinfo[k] = w[*kind as usize].lastinfo;
        }
        c
    }
}

/// What went wrong across one step, from the warning counters and the time before and
/// after it; `None` for a good step.
pub fn judge(before: &WarningCounts, after: &WarningCounts, time_before: f64, time_after: f64) -> Option<String> {
    for (k, (_, what)) in RESET_WARNINGS.iter().enumerate() {
        if after.number[k] > before.number[k] {
            return Some(format!("{what} (non-finite or past 1e10) at dof {}; MuJoCo reset itself", after.lastinfo[k]));
        }
    }
    (!(time_after > time_before)).then(|| format!("time went from {time_before:.6} s to {time_after:.6} s"))
}

/// The state before a step, to put back if the step diverges.
pub struct StateGuard {
    snapshot: Vec<f64>,
    warnings: WarningCounts,
    time: f64,
}

impl StateGuard {
    /// Room for `model`'s integration state.
    pub fn new(data: &Data) -> Self {
        let size = data.model().state_size(MjtState::mjSTATE_INTEGRATION as u32);
        StateGuard { snapshot: vec![0.0; size], warnings: WarningCounts::default(), time: 0.0 }
    }

    /// Keeps the state before a step (no allocation).
    pub fn before(&mut self, data: &Data) {
        let _ = data.try_read_state_into(MjtState::mjSTATE_INTEGRATION as u32, &mut self.snapshot);
        self.warnings = WarningCounts::of(data);
        self.time = data.ffi().time;
    }

    /// After the step: on a divergence, the state before it is put back and described.
    pub fn after(&mut self, data: &mut Data) -> Option<Divergence> {
        let what = judge(&self.warnings, &WarningCounts::of(data), self.time, data.ffi().time)?;
        let _ = data.set_state(&self.snapshot, MjtState::mjSTATE_INTEGRATION as u32);
        data.forward();
        Some(Divergence { time_s: self.time, what })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_new_reset_warning_or_time_not_advancing_is_a_divergence() {
        let quiet = WarningCounts::default();
        assert_eq!(judge(&quiet, &quiet, 1.0, 1.001), None);
        let mut acc = quiet;
        acc.number[2] = 1;
        acc.lastinfo[2] = 42;
        let what = judge(&quiet, &acc, 1.0, 0.0).expect("bad qacc");
        assert!(what.starts_with("bad qacc") && what.contains("dof 42"), "{what}");
        assert_eq!(judge(&acc, &acc, 1.0, 1.001), None, "an old warning is not a new divergence");
        let back = judge(&quiet, &quiet, 1.0, 0.5).expect("time back");
        assert!(back.contains("time went from 1.000000 s to 0.500000 s"), "{back}");
        assert!(judge(&quiet, &quiet, 1.0, f64::NAN).is_some(), "NaN time");
    }
}
