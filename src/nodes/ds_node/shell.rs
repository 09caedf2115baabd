//! The ROS shell of a DS node, written once for the three: `/planner/segment`, the master
//! and `/icub/joint_states` in, through the adapter ([`DsMessages`]) into the node's pure
//! [`DsNode`], its commands and `DsState` out. Everything the node decides is in the core.

use crate::msgs::cds_reach_msgs::{DsState, TaskSegment};
use crate::msgs::sensor_msgs::JointState;
use crate::ros::{spin::spin_every, NodeShell, ParamSpec, QosPreset};

use super::adapter::{self, DsMessages};
use super::node::{DsNode, Embodiment};
use super::{arm::ArmEmbodiment, gaze::GazeEmbodiment, hand::HandEmbodiment, params};

/// What distinguishes the three DS nodes: name, parameters, and how the node is built from
/// them.
pub struct DsNodeKind<E: Embodiment> {
    pub name: &'static str,
    pub specs: fn() -> Vec<ParamSpec>,
    pub build: fn(&NodeShell) -> anyhow::Result<DsNode<E>>,
}

/// `gaze_ds`: neck + eyes driven by the gaze DS.
pub const GAZE: DsNodeKind<GazeEmbodiment> =
    DsNodeKind { name: "gaze_ds", specs: params::gaze_specs, build: params::gaze_node };
/// `arm_ds`: torso + right arm driven by the arm DS.
pub const ARM: DsNodeKind<ArmEmbodiment> =
    DsNodeKind { name: "arm_ds", specs: params::arm_specs, build: params::arm_node };
/// `hand_ds`: the right hand driven by the hand DS.
pub const HAND: DsNodeKind<HandEmbodiment> =
    DsNodeKind { name: "hand_ds", specs: params::hand_specs, build: params::hand_node };

/// Runs the node until shutdown.
pub fn run<E: DsMessages>(kind: &DsNodeKind<E>) -> anyhow::Result<()> {
    let mut shell = NodeShell::start(kind.name, (kind.specs)())?;
    let mut node = (kind.build)(&shell)?;
    let mut segment_in = shell.inbox::<TaskSegment>("planner/segment", QosPreset::LatchedState)?;
    let mut master_in = shell.inbox::<E::MasterMessage>(E::MASTER, QosPreset::Command)?;
    let mut joints_in = shell.inbox::<JointState>("icub/joint_states", QosPreset::SensorData)?;
    let state_pub = shell.publisher::<DsState>(E::STATE_TOPIC, QosPreset::Command)?;
    let command_pubs = E::COMMANDS
        .iter()
        .map(|part| shell.publisher::<JointState>(&part.command_topic(), QosPreset::Command))
        .collect::<Result<Vec<_>, _>>()?;
    let wall = std::time::Instant::now();

    spin_every(&mut shell, std::time::Duration::from_millis(2), |shell| {
        let wall_ns = wall.elapsed().as_nanos() as i64;
        if let Some(segment) = segment_in.latest().as_ref().and_then(adapter::segment) {
            node.take_segment(&segment);
        }
        if let Some(master) = master_in.latest().as_ref().and_then(E::master) {
            node.take_master(master, wall_ns);
        }
        joints_in.drain(|js, _| {
            if let Some(reading) = E::reading(&js) {
                node.take_reading(reading);
            }
        });
        let tick = node.tick(shell.now_ns(), wall_ns);
        for said in &tick.said {
            tracing::warn!("{said}");
        }
        let Some(command) = tick.command else { return Ok(true) };
        let now = shell.now();
        for (publisher, message) in command_pubs.iter().zip(E::commands(&command, now)) {
            let _ = publisher.publish(message);
        }
        if let Some(state) = node.embodiment.state(node.segment_index(), now) {
            let _ = state_pub.publish(state);
        }
        Ok(true)
    })
}
