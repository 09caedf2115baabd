//! Commands per part: positions by joint name, each part moving only its own joints.

use std::collections::BTreeSet;

use crate::robot::Part;
use crate::sim::IcubSim;

/// A position command, by joint name.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JointCommand {
    pub names: Vec<String>,
    pub positions: Vec<f64>,
}

/// Applies one command of `part`: joints of other parts, NaN and unknown names are refused
/// and logged once each (`warned` remembers what was logged).
pub fn apply_command(sim: &mut IcubSim, part: Part, cmd: &JointCommand, warned: &mut BTreeSet<String>) {
    for (name, &q) in cmd.names.iter().zip(&cmd.positions) {
        if !part.has_joint(name) {
            if warned.insert(format!("{part}/{name}")) {
                tracing::warn!("{}: `{name}` is not a joint of {part}; ignored", part.command_topic());
            }
            continue;
        }
        if let Err(e) = sim.command(name, q) {
            if warned.insert(format!("{part}/{name}/bad")) {
                tracing::warn!("{}: {e}; ignored", part.command_topic());
            }
        }
    }
}
