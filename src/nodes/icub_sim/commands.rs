//! Commands per part: positions by joint name, each part moving only its own joints.

use crate::nodes::fault_log::FaultLog;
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
