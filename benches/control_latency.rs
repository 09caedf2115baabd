//! Control-path latency of the running loop, per hop (issue 12, item 4): the whole suite
//! (simulator, vision, planner, the five CDS nodes of seed 002 Algorithm 1) on the default
//! scene in real time, watched by one subscriber that notes when each message arrives.
//!
//! Every node stamps what it publishes with its sim time: a DS node steps on each 10 ms
//! `/clock` tick and stamps its state and commands with it, a coupling node keeps the stamp
//! of the master state it answers. So a hop's latency is the time between the watcher
//! receiving the hop's input and its output with the same stamp:
//!
//! - `gaze_ds`, `arm_ds`, `hand_ds`: `/clock` t → their state stamped t;
//! - `eye_arm_coupling`, `arm_hand_coupling`: master state t → the slave's desired state t;
//! - `/icub/joint_states` t → `/icub/right_arm/command` t (a reading in, a command out).
//!
//! A DS node steps on its clock, not on its coupling's answer: the state it publishes at
//! t used the desired state of tick t − n. That n ("ticks behind") is the loop's real
//! delay between levels; Algorithm 1 in one process has n = 0.
//!
//!     cargo bench --bench control_latency            # ~25 s
//!     SECONDS=30 cargo bench --bench control_latency

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use cds_reach::launch::{Suite, SuiteOptions};
use cds_reach::msgs::cds_reach_msgs::DsState;
use cds_reach::msgs::rosgraph_msgs::Clock;
use cds_reach::msgs::sensor_msgs::JointState;
use cds_reach::ros::{NodeShell, QosPreset};
use cds_reach::sim::Scene;

const DOMAIN: u16 = 165;
/// Seconds after the start that are not counted (discovery, the first segment).
const WARMUP: f64 = 2.0;

/// When each stamp of one topic arrived (the first arrival), in seconds since the watch began.
#[derive(Default)]
struct Arrivals {
    at: HashMap<i64, f64>,
    /// The `desired` of each stamped DS state (for the ticks behind).
    desired: HashMap<i64, Vec<f64>>,
}

impl Arrivals {
    fn note(&mut self, stamp: i64, t: f64) {
        self.at.entry(stamp).or_insert(t);
    }
}

/// p50 and p99 of `v` (sorted here), in milliseconds.
fn percentiles(v: &mut [f64]) -> Option<(f64, f64)> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize] * 1e3;
    Some((at(0.5), at(0.99)))
}

/// Latencies from `input`'s arrival to `output`'s arrival of the same stamp, after the warm-up.
fn hop(input: &Arrivals, output: &Arrivals, since: f64) -> Vec<f64> {
    output
        .at
        .iter()
        .filter(|(_, &t)| t > since)
        .filter_map(|(stamp, &t_out)| input.at.get(stamp).map(|&t_in| t_out - t_in))
        .collect()
}

/// For each DS state of `slave` after the warm-up, how many 10 ms ticks older the desired
/// state it used is: the coupling answer with that value at or before its stamp, counted
/// only where one answer of the last 100 ms has it (a converged level repeats its value,
/// and which tick it came from is then unknown). Also returns how many were ambiguous.
fn ticks_behind(slave: &Arrivals, coupling: &Arrivals, since: f64) -> (Vec<f64>, usize) {
    let mut ambiguous = 0;
    let mut behind = Vec::new();
    for (stamp, used) in slave.desired.iter().filter(|(s, _)| slave.at.get(s).is_some_and(|&t| t > since)) {
        let same: Vec<i64> = coupling
            .desired
            .iter()
            .filter(|(s, d)| *s <= stamp && stamp - *s <= 100_000_000 && *d == used)
            .map(|(s, _)| *s)
            .collect();
        match same[..] {
            [s] => behind.push(((stamp - s) as f64 / 1e7).round()),
            [] => {}
            _ => ambiguous += 1,
        }
    }
    (behind, ambiguous)
}

fn main() {
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    let seconds: f64 = std::env::var("SECONDS").ok().and_then(|s| s.parse().ok()).unwrap_or(14.0);
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let scene_file = repo.join("config/scenes/default.yaml");
    let scene = Scene::load(&scene_file).expect("scene");
    let logs = tempfile::tempdir().expect("tempdir");
    let opts = SuiteOptions {
        bin_dir: Path::new(env!("CARGO_BIN_EXE_icub_sim")).parent().expect("bin dir").to_path_buf(),
        scene: scene_file,
        domain: Some(DOMAIN),
        margin: scene.planner_margin,
        log_dir: Some(logs.path().to_path_buf()),
        real_time_factor: 1.0,
        models: None,
        planner_args: Vec::new(),
        vision_args: Vec::new(),
        namespace: None,
    };
    let mut shell =
        NodeShell::start_on_domain(DOMAIN, "latency_watch", vec![], Vec::<String>::new()).expect("watcher node");
    let mut clock_in = shell.inbox::<Clock>("/clock", QosPreset::Clock).expect("clock");
    let mut joints_in = shell.inbox::<JointState>("/icub/joint_states", QosPreset::SensorData).expect("joints");
    let mut arm_cmd_in = shell.inbox::<JointState>("/icub/right_arm/command", QosPreset::Command).expect("arm cmd");
    let ds_topics = ["/cds/eye_state", "/cds/arm_desired", "/cds/arm_state", "/cds/hand_desired", "/cds/hand_state"];
    let mut ds_in: Vec<_> =
        ds_topics.iter().map(|t| shell.inbox::<DsState>(t, QosPreset::Command).expect("ds topic")).collect();

    let suite = Suite::start(&opts).expect("suite");
    let start = Instant::now();
    let (mut clock, mut joints, mut arm_cmd) = (Arrivals::default(), Arrivals::default(), Arrivals::default());
    let mut ds: Vec<Arrivals> = ds_topics.iter().map(|_| Arrivals::default()).collect();
    while start.elapsed().as_secs_f64() < seconds {
        let now = start.elapsed().as_secs_f64();
        clock_in.drain(|c, _| clock.note(c.clock.to_nanos(), now));
        joints_in.drain(|j, _| joints.note(j.header.stamp.to_nanos(), now));
        arm_cmd_in.drain(|j, _| arm_cmd.note(j.header.stamp.to_nanos(), now));
        for (inbox, arrivals) in ds_in.iter_mut().zip(ds.iter_mut()) {
            inbox.drain(|m, _| {
                let stamp = m.header.stamp.to_nanos();
                arrivals.note(stamp, now);
                arrivals.desired.entry(stamp).or_insert(m.desired);
            });
        }
        std::thread::sleep(Duration::from_micros(100));
    }
    let restarted = suite.restarted().to_vec();
    suite.stop(Duration::from_secs(3));

    let [eye, arm_desired, arm, hand_desired, hand] = &ds[..] else { unreachable!("five DS topics") };
    println!(
        "control-path latency, whole suite on the default scene, {:.0} s (first {WARMUP:.0} s not counted), one watcher polling every 0.1 ms{}",
        seconds,
        if restarted.is_empty() { String::new() } else { format!("; restarted at start: {restarted:?}") }
    );
    println!("{:<52} {:>7} {:>9} {:>9}", "hop", "n", "p50 ms", "p99 ms");
    let rows: [(&str, Vec<f64>); 6] = [
        ("gaze_ds: /clock t -> /cds/eye_state t", hop(&clock, eye, WARMUP)),
        ("eye_arm_coupling: /cds/eye_state -> /cds/arm_desired", hop(eye, arm_desired, WARMUP)),
        ("arm_ds: /clock t -> /cds/arm_state t", hop(&clock, arm, WARMUP)),
        ("arm_hand_coupling: /cds/arm_state -> /cds/hand_desired", hop(arm, hand_desired, WARMUP)),
        ("hand_ds: /clock t -> /cds/hand_state t", hop(&clock, hand, WARMUP)),
        ("/icub/joint_states t -> /icub/right_arm/command t", hop(&joints, &arm_cmd, WARMUP)),
    ];
    for (name, mut v) in rows {
        match percentiles(&mut v) {
            Some((p50, p99)) => println!("{name:<52} {:>7} {p50:>9.2} {p99:>9.2}", v.len()),
            None => println!("{name:<52} {:>7} {:>9} {:>9}", 0, "-", "-"),
        }
    }
    for (name, slave, coupling) in [("arm_ds", arm, arm_desired), ("hand_ds", hand, hand_desired)] {
        let (behind, ambiguous) = ticks_behind(slave, coupling, WARMUP);
        let mut counts: std::collections::BTreeMap<i64, usize> = std::collections::BTreeMap::new();
        for b in &behind {
            *counts.entry(*b as i64).or_default() += 1;
        }
        let shares: Vec<String> = counts
            .iter()
            .map(|(k, n)| format!("{k}: {:.0} %", 100.0 * *n as f64 / behind.len().max(1) as f64))
            .collect();
        println!(
            "{name} used its coupling's answer of n ticks (10 ms) before: {} ({} states; {ambiguous} with a repeated value not counted)",
            shares.join(", "),
            behind.len()
        );
    }
}
