//! The simulated robot's frames as robot_state_publisher publishes a real robot's:
//! `/robot_description` and `/tf_static` once (latched), `/tf` with every joint state.

use std::collections::HashMap;
use std::path::Path;

use ros2_client::Publisher;

use super::super::adapter;
use crate::msgs::std_msgs::StringMsg;
use crate::msgs::tf2_msgs::TFMessage;
use crate::robot::link_frames::{LinkFrames, LinkTransform};
use crate::robot::RobotModel;
use crate::ros::{NodeShell, QosPreset};
use crate::sim::JointReadings;

pub struct TfOutlet {
    frames: LinkFrames,
    tf_pub: Publisher<TFMessage>,
    moving: Vec<LinkTransform>,
    // latched: kept so that late subscribers still get them
    _static_pub: Publisher<TFMessage>,
    _description_pub: Publisher<StringMsg>,
}

impl TfOutlet {
    /// Reads the URDF the simulator runs, latches its text and its fixed frames.
    pub fn start(shell: &mut NodeShell, urdf: &Path, t_ns: i64) -> anyhow::Result<Self> {
        let text = std::fs::read_to_string(urdf).map_err(|e| anyhow::anyhow!("{}: {e}", urdf.display()))?;
        let model = RobotModel::from_urdf_str(&text, urdf.to_path_buf())?;
        let frames = LinkFrames::new(&model);
        let description_pub = shell.publisher::<StringMsg>("robot_description", QosPreset::LatchedState)?;
        let static_pub = shell.publisher::<TFMessage>("tf_static", QosPreset::LatchedState)?;
        let tf_pub = shell.publisher::<TFMessage>("tf", QosPreset::Command)?;
        description_pub
            .publish(adapter::robot_description(text))
            .map_err(|e| anyhow::anyhow!("/robot_description: {e:?}"))?;
        static_pub
            .publish(adapter::static_transforms(frames.fixed(), t_ns))
            .map_err(|e| anyhow::anyhow!("/tf_static: {e:?}"))?;
        tracing::info!(
            "/tf_static: {} fixed frames; /tf: {} moving links and the scene's objects",
            frames.fixed().len() + 1,
            frames.moving_count()
        );
        let moving = Vec::with_capacity(frames.moving_count());
        Ok(TfOutlet { frames, tf_pub, moving, _static_pub: static_pub, _description_pub: description_pub })
    }

    /// `/tf` at the joint readings of `t_ns`, with the objects' frames.
    pub fn publish<'a>(
        &mut self,
        readings: &JointReadings,
        objects: impl Iterator<Item = (&'a str, nalgebra::Isometry3<f64>)>,
        t_ns: i64,
    ) {
        let values: HashMap<&str, f64> =
            readings.names.iter().copied().zip(readings.position.iter().copied()).collect();
        self.frames.moving(|name| values.get(name).copied(), &mut self.moving);
        let _ = self.tf_pub.publish(adapter::transforms(&self.moving, objects, t_ns));
    }
}
