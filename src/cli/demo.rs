//! `cds_reach demo`: the README's main job.
//!
//! Until the simulated iCub and the closed loop land, this is a smoke run of the
//! foundation against a real ROS 2 Jazzy peer: a Rust node publishes joint states
//! (100 Hz) and a 320×240 rgb8 camera image (30 Hz), an rclpy listener in its own
//! process counts what arrives, and the traffic is recorded into a rosbag2 bag.

use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use clap::Args;

use crate::bag::record::{record, RecordOptions};
use crate::bag::BagReader;
use crate::msgs::sensor_msgs::{Image, JointState};
use crate::msgs::std_msgs::Header;
use crate::ros::{NodeShell, QosPreset};

#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Seconds of traffic.
    #[arg(long, default_value_t = 5.0)]
    pub duration: f64,
    /// Output folder for the bag and the report.
    #[arg(long, default_value = "out/demo")]
    pub out: PathBuf,
}

fn spawn_listener(
    topic: &str,
    ty: &str,
    qos: &str,
    secs: f64,
) -> anyhow::Result<std::process::Child> {
    let script = crate::paths::repo_root().join("tests/peers/rclpy_peer.py");
    Ok(Command::new(crate::paths::venv_python())
        .arg(script)
        .args([
            "listen",
            topic,
            ty,
            "--qos",
            qos,
            "--duration",
            &format!("{secs}"),
        ])
        .arg("--node-name")
        .arg(format!(
            "demo_listener_{}",
            topic.replace('/', "_").trim_matches('_')
        ))
        .stdout(Stdio::piped())
        .spawn()?)
}

fn listener_count(child: std::process::Child) -> anyhow::Result<usize> {
    let out = child.wait_with_output()?;
    for line in BufReader::new(&out.stdout[..])
        .lines()
        .map_while(Result::ok)
    {
        if let Ok(v) = serde_json::from_str::<serde_json::Value>(&line) {
            if let Some(n) = v.pointer("/result/received").and_then(|n| n.as_u64()) {
                return Ok(n as usize);
            }
        }
    }
    anyhow::bail!("the rclpy listener printed no result")
}

pub fn run(args: DemoArgs) -> anyhow::Result<()> {
    std::fs::create_dir_all(&args.out)?;
    let bag_dir = args.out.join(format!(
        "bag_{}",
        chrono::Utc::now().format("%Y%m%d_%H%M%S")
    ));
    let listen_secs = args.duration + 4.0;
    let js_listener = spawn_listener(
        "/icub/joint_states",
        "sensor_msgs/msg/JointState",
        "sensor",
        listen_secs,
    )?;
    let img_listener = spawn_listener(
        "/icub/cam/right/image_raw",
        "sensor_msgs/msg/Image",
        "sensor",
        listen_secs,
    )?;

    let mut shell = NodeShell::start_with_args("cds_reach_demo", vec![], Vec::<String>::new())?;
    let js_pub = shell.publisher::<JointState>("/icub/joint_states", QosPreset::SensorData)?;
    let img_pub = shell.publisher::<Image>("/icub/cam/right/image_raw", QosPreset::SensorData)?;

    let recorder_ctx = crate::ros::domain::context_from_env()?;
    let shutdown = shell.shutdown.clone();
    let rec_opts = RecordOptions {
        topics: vec![
            "/icub/joint_states".into(),
            "/icub/cam/right/image_raw".into(),
        ],
        duration: Some(Duration::from_secs_f64(args.duration + 2.0)),
        ..Default::default()
    };
    let bag_for_thread = bag_dir.clone();
    let recorder = std::thread::spawn(move || {
        record(&recorder_ctx, &bag_for_thread, &rec_opts, &shutdown, |_| {})
    });

    // Let the listeners and the recorder discover us.
    std::thread::sleep(Duration::from_millis(1500));
    let names: Vec<String> = (0..41).map(|i| format!("joint_{i}")).collect();
    let mut image = Image {
        height: 240,
        width: 320,
        encoding: "rgb8".into(),
        step: 960,
        data: vec![0; 320 * 240 * 3],
        ..Default::default()
    };
    let start = Instant::now();
    let (mut sent_js, mut sent_img) = (0u64, 0u64);
    let bar = indicatif::ProgressBar::new((args.duration * 100.0) as u64);
    while start.elapsed().as_secs_f64() < args.duration && !shell.shutdown.requested() {
        let t = sent_js as f64 * 0.01;
        let js = JointState {
            header: Header::new(
                crate::msgs::builtin_interfaces::Time::now(),
                sent_js.to_string(),
            ),
            name: names.clone(),
            position: (0..41).map(|i| (t + i as f64 * 0.1).sin() * 0.3).collect(),
            ..Default::default()
        };
        js_pub
            .publish(js)
            .map_err(|e| anyhow::anyhow!("publish: {e:?}"))?;
        sent_js += 1;
        bar.inc(1);
        if sent_js % 3 == 1 {
            // A moving gradient, so consecutive frames differ.
            for (i, px) in image.data.chunks_exact_mut(3).enumerate() {
                px[0] = ((i % 320) as u64 + sent_img) as u8;
                px[1] = ((i / 320) as u64) as u8;
                px[2] = 128;
            }
            image.header = Header::new(
                crate::msgs::builtin_interfaces::Time::now(),
                sent_img.to_string(),
            );
            img_pub
                .publish(image.clone())
                .map_err(|e| anyhow::anyhow!("publish: {e:?}"))?;
            sent_img += 1;
        }
        let next = Duration::from_millis(10 * sent_js);
        if let Some(wait) = next.checked_sub(start.elapsed()) {
            std::thread::sleep(wait);
        }
    }
    bar.finish_and_clear();
    let meta = recorder
        .join()
        .map_err(|_| anyhow::anyhow!("recorder thread panicked"))??;
    let got_js = listener_count(js_listener)?;
    let got_img = listener_count(img_listener)?;
    let report = format!(
        "demo: Rust node -> rclpy (Fast DDS) over loopback, {:.1} s\n\
         joint states: sent {sent_js}, rclpy received {got_js} ({:.1} %)\n\
         images 320x240 rgb8: sent {sent_img}, rclpy received {got_img} ({:.1} %)\n\
         bag: {} ({} messages)\n",
        args.duration,
        100.0 * got_js as f64 / sent_js.max(1) as f64,
        100.0 * got_img as f64 / sent_img.max(1) as f64,
        bag_dir.display(),
        meta.message_count
    );
    print!("{report}");
    print!("{}", BagReader::open(&bag_dir)?.info());
    std::fs::write(args.out.join("report.txt"), report)?;
    Ok(())
}
