//! `cds_reach probe talk | listen`: the Rust end of the transport benchmark
//! (`benches/transport.rs`); the rclpy end is `tests/peers/rclpy_peer.py`. Both print
//! the same JSON lines (`{"ready": true}`, then `{"result": …}`).
//!
//! Each message's header stamp is the wall time at publish and its frame_id its
//! sequence number, so the listener measures latency and loss without a side channel.

use std::time::{Duration, Instant};

use super::values;
use clap::{Args, Subcommand, ValueEnum};

use crate::msgs::builtin_interfaces::Time;
use crate::msgs::sensor_msgs::{Image, JointState};
use crate::msgs::std_msgs::Header;
use crate::ros::{NodeShell, QosPreset};

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ProbeType {
    JointState,
    Image,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ProbeQos {
    Sensor,
    Reliable,
}

impl ProbeQos {
    fn preset(self) -> QosPreset {
        match self {
            ProbeQos::Sensor => QosPreset::SensorData,
            ProbeQos::Reliable => QosPreset::Command,
        }
    }
}

#[derive(Debug, Args)]
pub struct ProbeArgs {
    pub topic: String,
    #[arg(value_enum)]
    pub msg_type: ProbeType,
    #[arg(long, value_enum, default_value = "sensor")]
    pub qos: ProbeQos,
    #[arg(long, default_value_t = 10.0, value_parser = values::seconds)]
    pub duration: f64,
    #[arg(long, default_value_t = 30.0, value_parser = values::rate_hz)]
    pub rate: f64,
    #[arg(long, default_value_t = 1.5, value_parser = values::wait_seconds)]
    pub warmup: f64,
}

#[derive(Debug, Subcommand)]
pub enum ProbeCommand {
    /// Publish test messages at --rate for --duration seconds.
    Talk(ProbeArgs),
    /// Count test messages and their latency for --duration seconds.
    Listen(ProbeArgs),
}

fn emit(v: serde_json::Value) {
    println!("{v}");
}

pub fn run(cmd: ProbeCommand) -> anyhow::Result<()> {
    match cmd {
        ProbeCommand::Talk(a) => talk(a),
        ProbeCommand::Listen(a) => listen(a),
    }
}

fn talk(a: ProbeArgs) -> anyhow::Result<()> {
    let mut shell = NodeShell::start_with_args("probe_talker", vec![], Vec::<String>::new())?;
    let (js_pub, img_pub) = match a.msg_type {
        ProbeType::JointState => (Some(shell.publisher::<JointState>(&a.topic, a.qos.preset())?), None),
        ProbeType::Image => (None, Some(shell.publisher::<Image>(&a.topic, a.qos.preset())?)),
    };
    let mut js = JointState {
        name: (0..41).map(|i| format!("joint_{i}")).collect(),
        position: (0..41).map(|i| 0.1 * i as f64).collect(),
        ..Default::default()
    };
    let mut img = Image {
        height: 240,
        width: 320,
        encoding: "rgb8".into(),
        step: 960,
        data: vec![0; 320 * 240 * 3],
        ..Default::default()
    };
    emit(serde_json::json!({"ready": true}));
    std::thread::sleep(Duration::from_secs_f64(a.warmup));
    let period = Duration::from_secs_f64(1.0 / a.rate);
    let start = Instant::now();
    let mut n: u64 = 0;
    while start.elapsed().as_secs_f64() < a.duration && !shell.shutdown.requested() {
        let header = Header::new(Time::now(), n.to_string());
        match a.msg_type {
            ProbeType::JointState => {
                js.header = header;
                if let Some(p) = &js_pub {
                    let _ = p.publish(js.clone());
                }
            }
            ProbeType::Image => {
                img.header = header;
                if let Some(p) = &img_pub {
                    let _ = p.publish(img.clone());
                }
            }
        }
        n += 1;
        if let Some(w) = (period * n as u32).checked_sub(start.elapsed()) {
            std::thread::sleep(w);
        }
    }
    // Give reliable writers time to deliver the tail.
    std::thread::sleep(Duration::from_millis(500));
    emit(serde_json::json!({"result": {"sent": n}}));
    Ok(())
}

fn listen(a: ProbeArgs) -> anyhow::Result<()> {
    let mut shell = NodeShell::start_with_args("probe_listener", vec![], Vec::<String>::new())?;
    let mut latency_ms = Vec::new();
    let mut seqs = Vec::new();
    let mut record = |h: &Header| {
        latency_ms.push((Time::now().to_nanos() - h.stamp.to_nanos()) as f64 * 1e-6);
        if let Ok(s) = h.frame_id.parse::<u64>() {
            seqs.push(s);
        }
    };
    emit(serde_json::json!({"ready": true}));
    let end = Instant::now() + Duration::from_secs_f64(a.duration);
    match a.msg_type {
        ProbeType::JointState => {
            let sub = shell.subscription::<JointState>(&a.topic, a.qos.preset())?;
            while Instant::now() < end {
                while let Ok(Some((m, _))) = sub.take() {
                    record(&m.header);
                }
                std::thread::sleep(Duration::from_micros(200));
            }
        }
        ProbeType::Image => {
            let sub = shell.subscription::<Image>(&a.topic, a.qos.preset())?;
            while Instant::now() < end {
                while let Ok(Some((m, _))) = sub.take() {
                    record(&m.header);
                }
                std::thread::sleep(Duration::from_micros(200));
            }
        }
    }
    emit(serde_json::json!({"result": {"received": latency_ms.len(), "latency_ms": latency_ms, "seqs": seqs}}));
    Ok(())
}
