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
use crate::msgs::sensor_msgs::{CompressedImage, Image, JointState};
use crate::msgs::std_msgs::Header;
use crate::ros::{NodeShell, QosPreset};

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ProbeType {
    JointState,
    Image,
    /// sensor_msgs/CompressedImage of [`COMPRESSED_BYTES`], the size of a PNG camera frame.
    CompressedImage,
}

/// Payload of a compressed probe image [bytes]: icub_sim's PNG frames of the default scene
/// are ~19 KB (README, "Camera images to rclpy").
pub const COMPRESSED_BYTES: usize = 19_200;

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
    let (mut js_pub, mut img_pub, mut png_pub) = (None, None, None);
    match a.msg_type {
        ProbeType::JointState => js_pub = Some(shell.publisher::<JointState>(&a.topic, a.qos.preset())?),
        ProbeType::Image => img_pub = Some(shell.publisher::<Image>(&a.topic, a.qos.preset())?),
        ProbeType::CompressedImage => png_pub = Some(shell.publisher::<CompressedImage>(&a.topic, a.qos.preset())?),
    }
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
    let mut png = CompressedImage {
        format: "rgb8; png compressed bgr8".into(),
        data: (0..COMPRESSED_BYTES).map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8).collect(),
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
            ProbeType::CompressedImage => {
                png.header = header;
                if let Some(p) = &png_pub {
                    let _ = p.publish(png.clone());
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
    let qos = a.qos.preset();
    let take_errors = match a.msg_type {
        ProbeType::JointState => {
            take_until(&shell.subscription::<JointState>(&a.topic, qos)?, end, |m| &m.header, &mut record)
        }
        ProbeType::Image => take_until(&shell.subscription::<Image>(&a.topic, qos)?, end, |m| &m.header, &mut record),
        ProbeType::CompressedImage => {
            take_until(&shell.subscription::<CompressedImage>(&a.topic, qos)?, end, |m| &m.header, &mut record)
        }
    };
    emit(serde_json::json!({"result": {
        "received": latency_ms.len(), "latency_ms": latency_ms, "seqs": seqs, "take_errors": take_errors
    }}));
    Ok(())
}

/// Takes every message of `sub` until `end`, polling every 0.2 ms; returns how many takes
/// failed (a sample that did not deserialize, say), which would otherwise look like loss.
fn take_until<M: 'static + serde::de::DeserializeOwned>(
    sub: &ros2_client::Subscription<M>,
    end: Instant,
    header: fn(&M) -> &Header,
    record: &mut impl FnMut(&Header),
) -> u64 {
    let mut errors = 0;
    while Instant::now() < end {
        loop {
            match sub.take() {
                Ok(Some((m, _))) => record(header(&m)),
                Ok(None) => break,
                Err(_) => {
                    errors += 1;
                    break;
                }
            }
        }
        std::thread::sleep(Duration::from_micros(200));
    }
    errors
}
