//! `icub_sim` as a separate process over real DDS: joint states at >= 100 Hz and both
//! cameras at >= 30 Hz of sim time, with /clock and ground truth; commands by joint name
//! move the robot, bad commands and unknown perturbations are refused while the node
//! keeps running; an rclpy subscriber receives the camera images.

mod common;

use std::time::{Duration, Instant};

use cds_reach::msgs::cds_reach_msgs::{Perturbation, SimGroundTruth};
use cds_reach::msgs::geometry_msgs::Vector3;
use cds_reach::msgs::sensor_msgs::{Image, JointState};
use cds_reach::ros::{NodeShell, QosPreset};
use common::{NodeProcess, Peer};

fn position(js: &JointState, joint: &str) -> f64 {
    js.name.iter().position(|n| n == joint).map(|i| js.position[i]).unwrap_or(f64::NAN)
}

#[test]
fn icub_sim_publishes_obeys_and_survives_bad_input() {
    let domain = 62;
    let _sim = NodeProcess::spawn(env!("CARGO_BIN_EXE_icub_sim"), &["--ros-args", "-p", "max_duration:=60.0"], domain);
    // rclpy with the Fast DDS profile the README gives for camera images.
    let profile = common::repo().join("config/fastdds_large_messages.xml");
    let images_py = Peer::spawn_with_env(
        domain,
        &["listen", "/icub/cam/right/image_raw", "sensor_msgs/msg/Image", "--qos", "sensor", "--duration", "8"],
        &[("FASTRTPS_DEFAULT_PROFILES_FILE", &profile)],
    );
    let mut shell = NodeShell::start_on_domain(domain, "sim_test", vec![], Vec::<String>::new()).expect("node");
    let mut js_in = shell.inbox::<JointState>("/icub/joint_states", QosPreset::SensorData).expect("sub");
    let mut left_in = shell.inbox::<Image>("/icub/cam/left/image_raw", QosPreset::SensorData).expect("sub");
    let mut right_in = shell.inbox::<Image>("/icub/cam/right/image_raw", QosPreset::SensorData).expect("sub");
    let mut gt_in = shell.inbox::<SimGroundTruth>("/icub/sim/ground_truth", QosPreset::Command).expect("sub");
    let head = shell.publisher::<JointState>("/icub/head/command", QosPreset::Command).expect("pub");
    let perturb = shell.publisher::<Perturbation>("/icub/sim/perturb", QosPreset::Command).expect("pub");

    // Phase 1: no controller. Collect rates over sim time.
    let mut js_stamps = Vec::new();
    let mut left_stamps = Vec::new();
    let mut right_stamps = Vec::new();
    let mut first_js: Option<JointState> = None;
    let mut last_js: Option<JointState> = None;
    let mut last_gt: Option<SimGroundTruth> = None;
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(90) && js_stamps.len() < 400 {
        js_in.drain(|m, _| {
            js_stamps.push(m.header.stamp.to_nanos());
            if first_js.is_none() {
                first_js = Some(m.clone());
            }
            last_js = Some(m);
        });
        left_in.drain(|m, _| left_stamps.push(m.header.stamp.to_nanos()));
        right_in.drain(|m, _| {
            assert_eq!((m.width, m.height, m.encoding.as_str()), (320, 240, "rgb8"));
            right_stamps.push(m.header.stamp.to_nanos())
        });
        gt_in.drain(|m, _| last_gt = Some(m));
        std::thread::sleep(Duration::from_millis(2));
    }
    let rate = |s: &[i64]| {
        let span = (s.last().copied().unwrap_or(0) - s.first().copied().unwrap_or(0)) as f64 * 1e-9;
        (s.len().saturating_sub(1)) as f64 / span.max(1e-9)
    };
    assert!(js_stamps.len() >= 400, "joint states: {}", js_stamps.len());
    assert!(rate(&js_stamps) >= 95.0, "joint states at {:.1} Hz sim time", rate(&js_stamps));
    assert!(left_stamps.len() >= 20 && right_stamps.len() >= 20, "images {} {}", left_stamps.len(), right_stamps.len());
    assert!(rate(&right_stamps) >= 28.0, "right camera at {:.1} Hz sim time", rate(&right_stamps));
    let (first, last) = (first_js.expect("js"), last_js.expect("js"));
    assert!((position(&first, "r_elbow") - position(&last, "r_elbow")).abs() < 0.01, "posture drifted");
    let gt = last_gt.expect("ground truth");
    assert_eq!(gt.object_names, vec!["target".to_string(), "obstacle".to_string()]);
    let target_y = gt.object_poses[0].position.y;

    // Phase 2: commands (good and bad) and perturbations (known and unknown).
    let cmd = |names: &[&str], q: &[f64]| JointState {
        name: names.iter().map(|s| s.to_string()).collect(),
        position: q.to_vec(),
        ..Default::default()
    };
    let start = Instant::now();
    let mut moved = false;
    let mut perturbed = false;
    while start.elapsed() < Duration::from_secs(20) && !(moved && perturbed) {
        let _ = head.publish(cmd(&["neck_yaw", "bogus_joint", "eyes_tilt"], &[0.3, 1.0, f64::NAN]));
        let _ = perturb.publish(Perturbation { object: "teapot".into(), ..Default::default() });
        if !perturbed {
            let _ = perturb.publish(Perturbation {
                object: "target".into(),
                displacement: Vector3 { x: 0.0, y: -0.04, z: 0.0 },
                ..Default::default()
            });
        }
        std::thread::sleep(Duration::from_millis(200));
        if let Some(js) = js_in.latest() {
            moved = (position(&js, "neck_yaw") - 0.3).abs() < 0.02;
        }
        if let Some(g) = gt_in.latest() {
            if g.perturbations >= 1 {
                perturbed = true;
                // Each accepted request moves the target by 4 cm (more than one may be in flight).
                let expected = target_y - 0.04 * g.perturbations as f64;
                assert!((g.object_poses[0].position.y - expected).abs() < 0.02, "{:?}", g.object_poses[0]);
            }
        }
    }
    assert!(moved, "neck_yaw did not follow the command");
    assert!(perturbed, "the target was not perturbed");
    // Still alive after the bad input.
    std::thread::sleep(Duration::from_millis(300));
    let mut alive = 0;
    let mut now = None;
    js_in.drain(|m, _| {
        alive += 1;
        now = Some(m);
    });
    assert!(alive > 0, "icub_sim stopped publishing");
    // the NaN command left its joint where it was (the good one beside it moved)
    let now = now.expect("a joint state");
    let tilt = (position(&first, "eyes_tilt"), position(&now, "eyes_tilt"));
    assert!((tilt.0 - tilt.1).abs() < 0.01, "eyes_tilt moved from {} to {} on a NaN command", tilt.0, tilt.1);
    // docs/results/transport.md's claim: with the profile rclpy receives every image (≥ 99 % of those the
    // 30 Hz sim-time schedule published between the first and the last it received).
    let r = images_py.result(Duration::from_secs(30));
    let mut stamps: Vec<i64> =
        r["stamps_ns"].as_array().map_or(vec![], |a| a.iter().filter_map(|v| v.as_i64()).collect());
    stamps.sort_unstable();
    stamps.dedup();
    assert!(stamps.len() >= 30, "rclpy received {} images", stamps.len());
    let span = (stamps[stamps.len() - 1] - stamps[0]) as f64 * 1e-9;
    let published = (span * 30.0).round() + 1.0;
    let share = stamps.len() as f64 / published;
    eprintln!("rclpy received {} of {published} images ({:.1} %)", stamps.len(), 100.0 * share);
    assert!(share >= 0.99, "rclpy received {} of {published} images", stamps.len());
}

#[test]
fn lock_step_waits_for_the_controller() {
    let domain = 63;
    let _sim = NodeProcess::spawn(
        env!("CARGO_BIN_EXE_icub_sim"),
        &["--ros-args", "-p", "lock_step:=true", "-p", "lock_step_timeout:=3.0", "-p", "cameras:=false"],
        domain,
    );
    let mut shell = NodeShell::start_on_domain(domain, "lock_step_test", vec![], Vec::<String>::new()).expect("node");
    let mut js_in = shell.inbox::<JointState>("/icub/joint_states", QosPreset::SensorData).expect("sub");
    let torso = shell.publisher::<JointState>("/icub/torso/command", QosPreset::Command).expect("pub");
    // Without a controller: one joint state per timeout (3 s).
    let mut stamps = Vec::new();
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(4) {
        js_in.drain(|m, _| stamps.push(m.header.stamp.to_nanos()));
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(!stamps.is_empty() && stamps.len() <= 3, "{} joint states without a controller", stamps.len());
    // A controller that answers every joint state: sim time runs, 10 ms per answer.
    let mut answered = 0;
    let t0 = *stamps.last().expect("stamp");
    let mut last = t0;
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(4) && answered < 50 {
        js_in.drain(|m, _| {
            last = m.header.stamp.to_nanos();
            let _ =
                torso.publish(JointState { name: vec!["torso_yaw".into()], position: vec![0.1], ..Default::default() });
            answered += 1;
        });
        std::thread::sleep(Duration::from_millis(1));
    }
    assert!(answered >= 50, "answered {answered}");
    let advanced = (last - t0) as f64 * 1e-9;
    assert!((0.3..=1.0).contains(&advanced), "sim advanced {advanced} s for {answered} answers");
}

/// Input an adversary would send: a perturbation metres (and 1e12 m) away, a command whose
/// arrays disagree in length, bytes under the JointState type that are no JointState. Each
/// is refused and named on /rosout; the physics never diverges, sim time only goes on
/// (before: a 1e12 m displacement made MuJoCo reset itself, time went back to zero and the
/// robot fell out of its posture), and the good part of the command is obeyed.
#[test]
fn huge_perturbations_wrong_length_arrays_and_undecodable_bytes_are_refused_and_time_goes_on() {
    use cds_reach::msgs::rcl_interfaces::Log;
    use cds_reach::ros::raw::{RawCdr, RawCdrAdapter};
    let domain = 64;
    let _sim = NodeProcess::spawn(
        env!("CARGO_BIN_EXE_icub_sim"),
        &["--ros-args", "-p", "max_duration:=60.0", "-p", "cameras:=false"],
        domain,
    );
    let mut shell = NodeShell::start_on_domain(domain, "sim_adversary", vec![], Vec::<String>::new()).expect("node");
    let mut js_in = shell.inbox::<JointState>("/icub/joint_states", QosPreset::SensorData).expect("sub");
    let mut gt_in = shell.inbox::<SimGroundTruth>("/icub/sim/ground_truth", QosPreset::Command).expect("sub");
    let mut log_in = shell.inbox::<Log>("/rosout", QosPreset::Rosout).expect("sub");
    let head = shell.publisher::<JointState>("/icub/head/command", QosPreset::Command).expect("pub");
    let perturb = shell.publisher::<Perturbation>("/icub/sim/perturb", QosPreset::Command).expect("pub");
    let participant = shell.context().domain_participant();
    let qos = rustdds::QosPolicyBuilder::new()
        .reliability(rustdds::policy::Reliability::Reliable { max_blocking_time: rustdds::Duration::from_millis(100) })
        .history(rustdds::policy::History::KeepLast { depth: 10 })
        .build();
    let topic = participant
        .create_topic(
            "rt/icub/torso/command".into(),
            "sensor_msgs::msg::dds_::JointState_".into(),
            &qos,
            rustdds::TopicKind::NoKey,
        )
        .expect("topic");
    let garbage = participant
        .create_publisher(&qos)
        .expect("publisher")
        .create_datawriter_no_key::<RawCdr, RawCdrAdapter>(&topic, None)
        .expect("writer");

    let mut seen = Seen::default();
    // The sim runs and the target stands where the scene put it.
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(30) && seen.truths.is_empty() {
        seen.collect(&mut js_in, &mut gt_in, &mut log_in);
        std::thread::sleep(Duration::from_millis(5));
    }
    let target_before = seen.truths.last().expect("ground truth").object_poses[0].position.clone();
    // Four seconds of bad input, five times a second.
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(4) {
        for d in [1e12, 3.0] {
            let _ = perturb.publish(Perturbation {
                object: "target".into(),
                displacement: Vector3 { x: 0.0, y: d, z: 0.0 },
                ..Default::default()
            });
        }
        // three names, one position: only neck_yaw has one
        let _ = head.publish(JointState {
            name: vec!["neck_yaw".into(), "neck_pitch".into(), "eyes_tilt".into()],
            position: vec![0.25],
            ..Default::default()
        });
        let _ = garbage.write(RawCdr(vec![0, 1, 0, 0, 0xff, 0xff, 0xff, 0x7f, 1, 2]), None);
        seen.collect(&mut js_in, &mut gt_in, &mut log_in);
        std::thread::sleep(Duration::from_millis(200));
    }
    std::thread::sleep(Duration::from_millis(500));
    seen.collect(&mut js_in, &mut gt_in, &mut log_in);

    assert!(seen.stamps.len() > 100, "joint states kept coming: {}", seen.stamps.len());
    assert!(seen.stamps.windows(2).all(|w| w[1] > w[0]), "sim time went back");
    let last = seen.truths.last().expect("ground truth");
    assert!(!last.diverged && last.divergence.is_empty(), "{}", last.divergence);
    assert_eq!(last.perturbations, 0, "no perturbation was made");
    let p = &last.object_poses[0].position;
    let moved = ((p.x - target_before.x).powi(2) + (p.y - target_before.y).powi(2)).sqrt();
    assert!(moved < 0.005, "the target moved {moved} m");
    let refusals = seen.logs.iter().filter(|l| l.contains("outside the workspace")).count();
    assert_eq!(refusals, 1, "one refusal line for the kind, not one per message: {:#?}", seen.logs);
    assert!(
        seen.logs.iter().any(|l| l.contains("without a position")),
        "the names without positions are named: {:#?}",
        seen.logs
    );
    let undecodable = seen.logs.iter().filter(|l| l.contains("/icub/torso/command: ignoring a message")).count();
    assert_eq!(undecodable, 1, "the undecodable samples are named once: {:#?}", seen.logs);
    let js = seen.last_js.expect("joint state");
    assert!((position(&js, "neck_yaw") - 0.25).abs() < 0.02, "the good part of the command is obeyed");
}

/// What the adversary test saw.
#[derive(Default)]
struct Seen {
    stamps: Vec<i64>,
    truths: Vec<SimGroundTruth>,
    logs: Vec<String>,
    last_js: Option<JointState>,
}

impl Seen {
    fn collect(
        &mut self,
        js_in: &mut cds_reach::ros::Inbox<JointState>,
        gt_in: &mut cds_reach::ros::Inbox<SimGroundTruth>,
        log_in: &mut cds_reach::ros::Inbox<cds_reach::msgs::rcl_interfaces::Log>,
    ) {
        js_in.drain(|m, _| {
            self.stamps.push(m.header.stamp.to_nanos());
            self.last_js = Some(m);
        });
        gt_in.drain(|m, _| self.truths.push(m));
        log_in.drain(|m, _| self.logs.push(m.msg));
    }
}

/// When the physics diverges (here: the workspace bound taken off and an object moved
/// 1e12 m) the simulator says so on /rosout and in the ground truth, holds the last good
/// state (sim time stops, it does not jump back) and stays up; a timed run ends with an
/// error (before: MuJoCo reset itself silently and the run went on from time zero).
#[test]
fn a_diverged_physics_is_reported_and_held_not_reset() {
    use cds_reach::msgs::rcl_interfaces::Log;
    let domain = 65;
    let mut sim = NodeProcess::spawn(
        env!("CARGO_BIN_EXE_icub_sim"),
        &["--ros-args", "-p", "cameras:=false", "-p", "bound_perturbations:=false"],
        domain,
    );
    let mut shell = NodeShell::start_on_domain(domain, "sim_diverger", vec![], Vec::<String>::new()).expect("node");
    let mut js_in = shell.inbox::<JointState>("/icub/joint_states", QosPreset::SensorData).expect("sub");
    let mut gt_in = shell.inbox::<SimGroundTruth>("/icub/sim/ground_truth", QosPreset::Command).expect("sub");
    let mut log_in = shell.inbox::<Log>("/rosout", QosPreset::Rosout).expect("sub");
    let perturb = shell.publisher::<Perturbation>("/icub/sim/perturb", QosPreset::Command).expect("pub");
    let mut seen = Seen::default();
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(30) && seen.stamps.len() < 100 {
        seen.collect(&mut js_in, &mut gt_in, &mut log_in);
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(seen.stamps.len() >= 100, "the sim runs");
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(10) && !seen.truths.last().is_some_and(|g| g.diverged) {
        let _ = perturb.publish(Perturbation {
            object: "target".into(),
            displacement: Vector3 { x: 1e12, y: 0.0, z: 0.0 },
            ..Default::default()
        });
        seen.collect(&mut js_in, &mut gt_in, &mut log_in);
        std::thread::sleep(Duration::from_millis(100));
    }
    let diverged = seen.truths.iter().find(|g| g.diverged).expect("the ground truth reports the divergence").clone();
    assert!(diverged.divergence.contains("bad qpos"), "{}", diverged.divergence);
    // Held: three more seconds, no joint state beyond the divergence, ground truth still
    // coming once a second with the same stamp; the process is up.
    let n = seen.stamps.len();
    seen.truths.clear();
    std::thread::sleep(Duration::from_secs(3));
    seen.collect(&mut js_in, &mut gt_in, &mut log_in);
    assert!(seen.stamps.windows(2).all(|w| w[1] > w[0]), "sim time went back");
    assert!(seen.stamps.len() <= n + 2, "joint states went on after the divergence: {}", seen.stamps.len() - n);
    assert!(seen.truths.len() >= 2, "the held ground truth is republished: {}", seen.truths.len());
    assert!(seen.truths.iter().all(|g| g.diverged && g.header.stamp == diverged.header.stamp));
    assert!(
        seen.logs.iter().any(|l| l.contains("the physics diverged") && l.contains("holds the last good state")),
        "{:#?}",
        seen.logs
    );
    assert!(sim.0.try_wait().expect("poll").is_none(), "icub_sim is still up");
}

/// The perturbation is a live parameter: set over the parameter services (by rclpy), a
/// displacement arms a jump of the target that fires when the palm comes within the trigger
/// distance (here 1.5 m: at once), and the ground truth shows the target moved by it (before:
/// perturbations came only from the scene file or a /icub/sim/perturb message).
#[test]
fn a_perturbation_set_while_running_fires() {
    let domain = 66;
    let _sim = NodeProcess::spawn(env!("CARGO_BIN_EXE_icub_sim"), &["--ros-args", "-p", "cameras:=false"], domain);
    let mut shell =
        NodeShell::start_on_domain(domain, "live_perturbation", vec![], Vec::<String>::new()).expect("node");
    let mut gt_in = shell.inbox::<SimGroundTruth>("/icub/sim/ground_truth", QosPreset::Command).expect("sub");
    let start = Instant::now();
    let before = loop {
        if let Some(g) = gt_in.latest() {
            break g;
        }
        assert!(start.elapsed() < Duration::from_secs(30), "no ground truth");
        std::thread::sleep(Duration::from_millis(20));
    };
    assert_eq!(before.perturbations, 0);
    let set = |name: &str, value: &str| {
        Peer::spawn(domain, &["graph", "/icub_sim", "--duration", "20", "--set-name", name, "--set-value", value])
            .result(Duration::from_secs(40))
    };
    let r = set("perturbation.trigger_distance", "1.5");
    assert_eq!(r["set_ok"][0]["successful"], true, "{r}");
    let r = set("perturbation.displacement", "[0.0,-0.04,0.0]");
    assert_eq!(r["set_ok"][0]["successful"], true, "{r}");
    let start = Instant::now();
    let after = loop {
        if let Some(g) = gt_in.latest().filter(|g| g.perturbations >= 1) {
            break g;
        }
        assert!(start.elapsed() < Duration::from_secs(5), "the perturbation did not fire");
        std::thread::sleep(Duration::from_millis(20));
    };
    assert_eq!(after.perturbations, 1, "it fires once");
    let dy = after.object_poses[0].position.y - before.object_poses[0].position.y;
    assert!((dy + 0.04).abs() < 0.01, "the target moved {dy} m in y, 0.04 asked");
}

/// Issue 12, item 2: beside each `image_raw`, `image_raw/compressed` (lossless PNG in
/// image_transport's format) reaches an rclpy subscriber with Fast DDS's default settings
/// (no profile file, where most raw 230 kB frames are lost): ≥ 99 % of the 30 Hz frames of
/// the stamps' span, each decoded by OpenCV to 240×320×3.
#[test]
fn a_default_rclpy_subscriber_receives_the_compressed_images() {
    receives_compressed_images(67, "png");
}

/// As above with `compressed_format: jpeg`.
#[test]
fn a_default_rclpy_subscriber_receives_the_jpeg_compressed_images() {
    receives_compressed_images(68, "jpeg");
}

fn receives_compressed_images(domain: u16, format: &str) {
    let format = format!("compressed_format:={format}");
    let _sim = NodeProcess::spawn(
        env!("CARGO_BIN_EXE_icub_sim"),
        &["--ros-args", "-p", "max_duration:=60.0", "-p", &format],
        domain,
    );
    let peer = Peer::spawn(
        domain,
        &[
            "listen",
            "/icub/cam/left/image_raw/compressed",
            "sensor_msgs/msg/CompressedImage",
            "--qos",
            "sensor",
            "--duration",
            "12",
            "--decode",
        ],
    );
    peer.wait_ready(Duration::from_secs(30));
    let r = peer.result(Duration::from_secs(60));
    let mut stamps: Vec<i64> = r["stamps_ns"].as_array().expect("stamps").iter().filter_map(|s| s.as_i64()).collect();
    stamps.sort_unstable();
    stamps.dedup();
    assert!(stamps.len() > 100, "only {} compressed frames in 12 s", stamps.len());
    // the frames published between the first and the last one received, 30 Hz of sim time
    let span_s = (stamps[stamps.len() - 1] - stamps[0]) as f64 * 1e-9;
    let published = (span_s * 30.0).round() + 1.0;
    let share = stamps.len() as f64 / published;
    assert!(
        share >= 0.99,
        "{format}: received {} of {published} compressed frames ({:.1} %)",
        stamps.len(),
        100.0 * share
    );
    assert_eq!(r["decode_failures"], 0, "{}", r["shapes"]);
    let decoded = r["shapes"]["240x320x3"].as_u64().unwrap_or(0);
    assert_eq!(decoded, r["count"].as_u64().unwrap_or(u64::MAX), "every frame 240×320×3: {}", r["shapes"]);
}
