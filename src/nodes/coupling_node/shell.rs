//! The ROS shell of a coupling node, written once for both: each master DS state in, the
//! slave's desired state out (as a `DsState` whose `desired` is ξ̃).

use crate::data::model_file::load_coupling;
use crate::msgs::cds_reach_msgs::DsState;
use crate::nodes::ds_node::adapter;
use crate::ros::{spin::spin_every, NodeShell, ParamSource, ParamSpec, QosPreset};

use super::core::CouplingCore;

/// What distinguishes the two coupling nodes.
pub struct CouplingNode {
    pub name: &'static str,
    pub master_topic: &'static str,
    pub slave_topic: &'static str,
    pub slave_name: &'static str,
    pub default_model: &'static str,
}

impl CouplingNode {
    /// The node's parameters: the model file.
    pub fn specs(&self) -> Vec<ParamSpec> {
        vec![ParamSpec::string("model", self.default_model, "the coupling model file (config/models/)")]
    }
}

/// Runs the node until shutdown.
pub fn run(node: &CouplingNode) -> anyhow::Result<()> {
    let mut shell = NodeShell::start(node.name, node.specs())?;
    let path = crate::paths::resolve(&shell.param_string("model"));
    let (_, coupling) = load_coupling(&path)?;
    let mut core = CouplingCore::new(coupling);
    let mut master_in = shell.inbox::<DsState>(node.master_topic, QosPreset::Command)?;
    let out = shell.publisher::<DsState>(node.slave_topic, QosPreset::Command)?;
    let mut refused = 0u64;
    spin_every(&mut shell, std::time::Duration::from_millis(1), |_| {
        master_in.drain(|m, _| match core.step(&m.state) {
            Ok(desired) => {
                let _ = out.publish(adapter::ds_state(
                    &adapter::DsStateView {
                        name: node.slave_name,
                        state: &[],
                        velocity: &[],
                        desired,
                        attractor: &[],
                        phase: 0.0,
                        reached: false,
                        segment_index: m.segment_index,
                    },
                    m.header.stamp,
                ));
            }
            Err(e) => {
                refused += 1;
                if refused == 1 {
                    tracing::warn!("{}: {e}; skipped (logged once)", node.master_topic);
                }
            }
        });
        Ok(true)
    })
}
