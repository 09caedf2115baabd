//! Transport benchmark: latency, loss and throughput on loopback for JointState at
//! 100 Hz, 320×240 rgb8 images and 19.2 KB compressed images (a PNG camera frame) at
//! 30 Hz, Rust (ros2-client/RustDDS) and rclpy (Fast DDS) at either end, all in one run so
//! that rclpy → rclpy is the reference; then the overhead of a `cds_reach bag record`
//! running beside the traffic.
//!
//!     cargo bench --bench transport            # ~12 min
//!     SECONDS_PER_RUN=4 cargo bench --bench transport
//!
//! rclpy peers run with the default Fast DDS settings and, in the rows marked
//! "+profile", with config/fastdds_large_messages.xml (large socket receive buffers).
//! Every path with a Rust end runs twice: with `ROS_AUTOMATIC_DISCOVERY_RANGE` SUBNET (the
//! ROS 2 default: RustDDS announces loopback and the LAN address) and LOCALHOST (loopback
//! only: Fast DDS sends once, RustDDS sizes its datagrams by the loopback MTU).

use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

#[derive(Clone, Copy, PartialEq)]
enum End {
    Rust,
    Rclpy,
    RclpyProfile,
}

impl End {
    fn label(self) -> &'static str {
        match self {
            End::Rust => "Rust",
            End::Rclpy => "rclpy",
            End::RclpyProfile => "rclpy+profile",
        }
    }
}

#[derive(Clone, Copy)]
struct Kind {
    name: &'static str,
    rust: &'static str,
    ros: &'static str,
    rate: f64,
}

const JOINT_STATE: Kind =
    Kind { name: "JointState 100 Hz", rust: "joint-state", ros: "sensor_msgs/msg/JointState", rate: 100.0 };
const IMAGE: Kind = Kind { name: "Image 320x240 30 Hz", rust: "image", ros: "sensor_msgs/msg/Image", rate: 30.0 };
const COMPRESSED: Kind = Kind {
    name: "CompressedImage 19.2 KB 30 Hz",
    rust: "compressed-image",
    ros: "sensor_msgs/msg/CompressedImage",
    rate: 30.0,
};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn spawn(end: End, role: &str, kind: Kind, qos: &str, secs: f64, domain: u16, range: &str) -> Child {
    let mut cmd = match end {
        End::Rust => {
            let mut c = Command::new(env!("CARGO_BIN_EXE_cds_reach"));
            c.args(["probe", role, "/bench/probe", kind.rust, "--qos", qos]);
            c
        }
        End::Rclpy | End::RclpyProfile => {
            let mut c = Command::new(repo().join(".venv/bin/python"));
            c.arg(repo().join("tests/peers/rclpy_peer.py")).args([role, "/bench/probe", kind.ros, "--qos", qos]);
            if end == End::RclpyProfile {
                c.env("FASTRTPS_DEFAULT_PROFILES_FILE", repo().join("config/fastdds_large_messages.xml"));
            }
            c
        }
    };
    cmd.args(["--duration", &format!("{secs}"), "--rate", &format!("{}", kind.rate), "--warmup", "2"])
        .env("ROS_DOMAIN_ID", domain.to_string())
        .env("ROS_AUTOMATIC_DISCOVERY_RANGE", range)
        .env("RUST_LOG", "off")
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn probe")
}

fn result(child: Child) -> serde_json::Value {
    let out = child.wait_with_output().expect("probe output");
    BufReader::new(&out.stdout[..])
        .lines()
        .map_while(Result::ok)
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(&l).ok())
        .find_map(|v| v.get("result").cloned())
        .unwrap_or(serde_json::Value::Null)
}

struct Row {
    sent: u64,
    received: u64,
    p50: f64,
    p99: f64,
    max: f64,
}

fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    sorted[((q * sorted.len() as f64) as usize).min(sorted.len() - 1)]
}

fn run_pair(talker: End, listener: End, kind: Kind, qos: &str, secs: f64, domain: u16, range: &str) -> Row {
    let l = spawn(listener, "listen", kind, qos, secs + 5.0, domain, range);
    std::thread::sleep(Duration::from_millis(500));
    let t = spawn(talker, "talk", kind, qos, secs, domain, range);
    let sent = result(t)["sent"].as_u64().unwrap_or(0);
    let r = result(l);
    let mut lat: Vec<f64> =
        r["latency_ms"].as_array().map(|a| a.iter().filter_map(|v| v.as_f64()).collect()).unwrap_or_default();
    let received = lat.len() as u64;
    // Drop the first 10 % (discovery, page faults).
    let skip = lat.len() / 10;
    lat.drain(..skip);
    lat.sort_by(|a, b| a.total_cmp(b));
    Row {
        sent,
        received,
        p50: percentile(&lat, 0.5),
        p99: percentile(&lat, 0.99),
        max: lat.last().copied().unwrap_or(f64::NAN),
    }
}

fn cpu_seconds(pid: u32) -> f64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap_or_default();
    let fields: Vec<&str> = stat.rsplit_once(')').map(|(_, r)| r.split_whitespace().collect()).unwrap_or_default();
    let ticks: f64 = fields.get(11).and_then(|s| s.parse::<f64>().ok()).unwrap_or(0.0)
        + fields.get(12).and_then(|s| s.parse::<f64>().ok()).unwrap_or(0.0);
    ticks / 100.0
}

fn main() {
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    let secs: f64 = std::env::var("SECONDS_PER_RUN").ok().and_then(|s| s.parse().ok()).unwrap_or(6.0);
    let mut domain = 150u16;
    println!("loopback, {secs} s per run, first 10 % dropped; latency = receive wall time - header stamp;");
    println!("p99 / ref: the row's p99 over rclpy → rclpy's in the same block (goal ≤ 1.5)");
    println!("| message | QoS | range | path | sent | received | loss | p50 ms | p99 ms | max ms | p99 / ref |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let rust_paths =
        [(End::Rust, End::Rust), (End::Rust, End::Rclpy), (End::Rust, End::RclpyProfile), (End::Rclpy, End::Rust)];
    let blocks = [
        (JOINT_STATE, "sensor"),
        (JOINT_STATE, "reliable"),
        (IMAGE, "sensor"),
        (IMAGE, "reliable"),
        (COMPRESSED, "sensor"),
        (COMPRESSED, "reliable"),
    ];
    for (kind, qos) in blocks {
        let mut runs = vec![(End::Rclpy, End::Rclpy, "—")];
        for range in ["SUBNET", "LOCALHOST"] {
            runs.extend(rust_paths.iter().map(|&(t, l)| (t, l, range)));
        }
        let mut reference = f64::NAN;
        for (t, l, range) in runs {
            domain += 1;
            let r = run_pair(t, l, kind, qos, secs, domain, if range == "—" { "SUBNET" } else { range });
            if t == End::Rclpy && l == End::Rclpy {
                reference = r.p99;
            }
            println!(
                "| {} | {qos} | {range} | {} → {} | {} | {} | {:.1} % | {:.2} | {:.2} | {:.1} | {:.2} |",
                kind.name,
                t.label(),
                l.label(),
                r.sent,
                r.received,
                100.0 * (1.0 - r.received as f64 / r.sent.max(1) as f64),
                r.p50,
                r.p99,
                r.max,
                r.p99 / reference
            );
        }
    }

    // Recording overhead: Rust → Rust joint states and images with a recorder beside them.
    println!("\nbag record beside Rust → Rust traffic (JointState 100 Hz + Image 30 Hz, sensor QoS):");
    for with_recorder in [false, true] {
        domain += 1;
        let dir = std::env::temp_dir().join(format!("cds_reach_bench_bag_{}_{domain}", std::process::id()));
        let recorder = with_recorder.then(|| {
            Command::new(env!("CARGO_BIN_EXE_cds_reach"))
                .args(["bag", "record", "-e", "^/bench/", "-o"])
                .arg(&dir)
                .args(["--duration", &format!("{}", secs + 4.0)])
                .env("ROS_DOMAIN_ID", domain.to_string())
                .env("RUST_LOG", "off")
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .expect("recorder")
        });
        let js_l = spawn(End::Rust, "listen", JOINT_STATE, "sensor", secs + 5.0, domain, "SUBNET");
        let img_l = {
            let mut c = Command::new(env!("CARGO_BIN_EXE_cds_reach"));
            c.args([
                "probe",
                "listen",
                "/bench/image",
                "image",
                "--qos",
                "sensor",
                "--duration",
                &format!("{}", secs + 5.0),
            ])
            .env("ROS_DOMAIN_ID", domain.to_string())
            .env("RUST_LOG", "off")
            .stdout(Stdio::piped())
            .stderr(Stdio::null());
            c.spawn().expect("image listener")
        };
        std::thread::sleep(Duration::from_millis(500));
        let js_t = spawn(End::Rust, "talk", JOINT_STATE, "sensor", secs, domain, "SUBNET");
        let img_t = Command::new(env!("CARGO_BIN_EXE_cds_reach"))
            .args([
                "probe",
                "talk",
                "/bench/image",
                "image",
                "--qos",
                "sensor",
                "--rate",
                "30",
                "--warmup",
                "2",
                "--duration",
                &format!("{secs}"),
            ])
            .env("ROS_DOMAIN_ID", domain.to_string())
            .env("RUST_LOG", "off")
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("image talker");
        let rec_pid = recorder.as_ref().map(|c| c.id());
        std::thread::sleep(Duration::from_secs_f64(secs + 1.0));
        let rec_cpu = rec_pid.map(cpu_seconds).unwrap_or(0.0);
        let js_sent = result(js_t)["sent"].as_u64().unwrap_or(0);
        let img_sent = result(img_t)["sent"].as_u64().unwrap_or(0);
        let stats = |v: serde_json::Value| {
            let mut lat: Vec<f64> =
                v["latency_ms"].as_array().map(|a| a.iter().filter_map(|x| x.as_f64()).collect()).unwrap_or_default();
            let n = lat.len();
            lat.drain(..n / 10);
            lat.sort_by(|a, b| a.total_cmp(b));
            (n, percentile(&lat, 0.5), percentile(&lat, 0.99))
        };
        let (js_n, js_p50, js_p99) = stats(result(js_l));
        let (img_n, img_p50, img_p99) = stats(result(img_l));
        let recorded = recorder.map(|c| {
            let _ = c.wait_with_output();
            cds_reach::bag::BagReader::open(&dir).map(|b| b.metadata.message_count).unwrap_or(0)
        });
        println!(
            "  recorder {}: joint states {js_n}/{js_sent} p50 {js_p50:.2} p99 {js_p99:.2} ms; images {img_n}/{img_sent} p50 {img_p50:.2} p99 {img_p99:.2} ms{}",
            if with_recorder { "on " } else { "off" },
            match recorded {
                Some(n) => format!("; recorded {n} messages, recorder CPU {:.1} % of one core", 100.0 * rec_cpu / (secs + 1.0)),
                None => String::new(),
            }
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
