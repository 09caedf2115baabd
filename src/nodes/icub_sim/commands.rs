//! Commands per part: positions by joint name, each part moving only its own joints.

use std::collections::BTreeSet;

use crate::robot::Part;
use crate::sim::IcubSim;

/// A position command, by joint name.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JointCommand {
    pub names: Vec<String>,
    pub positions: Vec<f64>,
    /// Names without a position, or positions without a name, left out.
    pub unpaired: usize,
}

/// Most distinct faults [`FaultLog`] remembers: a publisher may invent joint or object
/// names without end, and the node's memory must not grow with them.
pub const MAX_REMEMBERED_FAULTS: usize = 256;

/// What the simulator has logged of bad input: each fault (a kind and a name) once, at most
/// [`MAX_REMEMBERED_FAULTS`] of them; past that one line says that new ones go unlogged.
#[derive(Debug, Default)]
pub struct FaultLog {
    seen: BTreeSet<String>,
    full: bool,
}

impl FaultLog {
    /// Whether `fault` is new and is to be logged now.
    pub fn first(&mut self, fault: &str) -> bool {
        if self.seen.contains(fault) {
            return false;
        }
        if self.seen.len() >= MAX_REMEMBERED_FAULTS {
            if !self.full {
                self.full = true;
                tracing::warn!("{MAX_REMEMBERED_FAULTS} kinds of bad input logged: further ones are not");
            }
            return false;
        }
        self.seen.insert(fault.to_string());
        true
    }

    /// How many faults are remembered.
    pub fn remembered(&self) -> usize {
        self.seen.len()
    }
}

/// Applies one command of `part`: joints of other parts, NaN, unknown names and names
/// without positions are refused and logged once each.
pub fn apply_command(sim: &mut IcubSim, part: Part, cmd: &JointCommand, log: &mut FaultLog) {
    if cmd.unpaired > 0 && log.first(&format!("{part}/unpaired")) {
        tracing::warn!(
            "{}: {} names without a position (or positions without a name); those ignored",
            part.command_topic(),
            cmd.unpaired
        );
    }
    for (name, &q) in cmd.names.iter().zip(&cmd.positions) {
        if !part.has_joint(name) {
            if log.first(&format!("{part}/{name}")) {
                tracing::warn!("{}: `{name}` is not a joint of {part}; ignored", part.command_topic());
            }
            continue;
        }
        if let Err(e) = sim.command(name, q) {
            if log.first(&format!("{part}/{name}/bad")) {
                tracing::warn!("{}: {e}; ignored", part.command_topic());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_fault_is_logged_once_and_invented_names_do_not_grow_the_memory() {
        let mut log = FaultLog::default();
        assert!(log.first("right_arm/r_nope"));
        assert!(!log.first("right_arm/r_nope"), "once");
        for k in 0..10_000 {
            log.first(&format!("right_arm/invented_{k}"));
        }
        assert_eq!(log.remembered(), MAX_REMEMBERED_FAULTS);
        assert!(!log.first("right_arm/yet_another"));
    }
}
