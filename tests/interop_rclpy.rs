//! Interop with a real ROS 2 Jazzy (rclpy + Fast DDS, its own process): every message
//! type the nodes publish or take goes Rust → rclpy and rclpy → Rust and arrives
//! field-by-field equal; rclpy sees our node, its topics and types, and gets and sets
//! its parameters.

mod common;

use std::time::{Duration, Instant};

use cds_reach::msgs::builtin_interfaces::Duration as RosDuration;
use cds_reach::msgs::builtin_interfaces::Time;
use cds_reach::msgs::cds_reach_msgs::*;
use cds_reach::msgs::geometry_msgs::{Point, Pose, PoseStamped, Quaternion, Vector3};
use cds_reach::msgs::rosgraph_msgs::Clock;
use cds_reach::msgs::sensor_msgs::{CameraInfo, CompressedImage, Image, JointState, RegionOfInterest};
use cds_reach::msgs::std_msgs::{ColorRGBA, Header, StringMsg};
use cds_reach::msgs::visualization_msgs::{Marker, MarkerArray, MeshFile, UVCoordinate};
use cds_reach::msgs::RosMessage;
use cds_reach::ros::{NodeShell, ParamSource, ParamSpec, QosPreset};
use common::Peer;
use ros2_client::{Publisher, Subscription};

struct Probe {
    name: String,
    publish: Box<dyn Fn()>,
    poll: Box<dyn FnMut() -> (usize, usize)>,
    received: usize,
    equal: usize,
}

fn probe<T: RosMessage + PartialEq + serde::Serialize + std::fmt::Debug>(
    shell: &mut NodeShell,
    name: &str,
    sample: T,
    spec: &mut Vec<serde_json::Value>,
) -> Probe {
    let to_py = format!("/interop/r2p/{name}");
    let from_py = format!("/interop/p2r/{name}");
    spec.push(serde_json::json!({
        "topic_in": to_py, "topic_out": from_py, "type": T::ros_name(),
        "value": serde_json::to_value(&sample).expect("json"),
    }));
    let publisher: Publisher<T> = shell.publisher(&to_py, QosPreset::Command).expect("publisher");
    let subscription: Subscription<T> = shell.subscription(&from_py, QosPreset::Command).expect("subscription");
    let sample_for_pub = sample.clone();
    let label = name.to_string();
    Probe {
        name: name.to_string(),
        publish: Box::new(move || {
            let _ = publisher.publish(sample_for_pub.clone());
        }),
        poll: Box::new(move || {
            let (mut n, mut eq) = (0, 0);
            while let Ok(Some((msg, _))) = subscription.take() {
                n += 1;
                if msg == sample {
                    eq += 1;
                } else if n == 1 {
                    eprintln!("{label}: received {msg:?}\nexpected {sample:?}");
                }
            }
            (n, eq)
        }),
        received: 0,
        equal: 0,
    }
}

fn header(frame: &str) -> Header {
    Header { stamp: Time { sec: 1_700_000_123, nanosec: 456_789_012 }, frame_id: frame.to_string() }
}

/// `/planner/markers` as the planner sends it (DELETEALL, a cylinder, a sphere, a line
/// strip), and one marker with every other field set. float32 values are exact in binary
/// so that the JSON comparison on the Python side is exact too.
fn marker_array() -> MarkerArray {
    let base = |id: i32, kind: i32, ns: &str| Marker {
        header: header("root_link"),
        ns: ns.into(),
        id,
        r#type: kind,
        action: Marker::ADD,
        ..Default::default()
    };
    MarkerArray {
        markers: vec![
            Marker { action: Marker::DELETEALL, ..base(0, Marker::ARROW, "") },
            Marker {
                pose: Pose { position: Point::new(-0.25, 0.0, 0.06), orientation: Quaternion::default() },
                scale: Vector3 { x: 0.09, y: 0.09, z: 0.17 },
                color: ColorRGBA::new(0.875, 0.125, 0.0625, 0.5),
                text: "obstacle".into(),
                ..base(1, Marker::CYLINDER, "objects")
            },
            Marker {
                pose: Pose { position: Point::new(-0.321, 0.0, 0.06), orientation: Quaternion::default() },
                scale: Vector3 { x: 0.02, y: 0.02, z: 0.02 },
                color: ColorRGBA::new(1.0, 0.625, 0.0, 0.875),
                ..base(0, Marker::SPHERE, "via_points")
            },
            Marker {
                scale: Vector3 { x: 0.004, y: 0.0, z: 0.0 },
                color: ColorRGBA::new(0.25, 0.375, 1.0, 1.0),
                points: (0..40).map(|i| Point::new(-0.25 - 0.001 * i as f64, 0.12 - 0.0055 * i as f64, 0.05)).collect(),
                ..base(0, Marker::LINE_STRIP, "predicted_path")
            },
            Marker {
                pose: Pose {
                    position: Point::new(0.1, -0.2, 0.3),
                    orientation: Quaternion { x: 0.0, y: 0.6, z: 0.0, w: 0.8 },
                },
                scale: Vector3 { x: 1.0, y: 2.0, z: 3.0 },
                color: ColorRGBA::new(0.5, 0.25, 0.75, 1.0),
                lifetime: RosDuration { sec: 2, nanosec: 500_000_000 },
                frame_locked: true,
                points: vec![Point::new(0.0, 0.0, 0.0), Point::new(1.0, 0.0, 0.0), Point::new(0.0, 1.0, 0.0)],
                colors: vec![ColorRGBA::new(1.0, 0.0, 0.0, 1.0); 3],
                texture_resource: "embedded://texture".into(),
                texture: CompressedImage {
                    header: header("tex"),
                    format: "png".into(),
                    data: vec![137, 80, 78, 71, 0, 255],
                },
                uv_coordinates: vec![
                    UVCoordinate { u: 0.0, v: 0.0 },
                    UVCoordinate { u: 1.0, v: 0.0 },
                    UVCoordinate { u: 0.5, v: 1.0 },
                ],
                text: "every field ✓".into(),
                mesh_resource: "package://cds_reach/mesh.stl".into(),
                mesh_file: MeshFile { filename: "mesh.stl".into(), data: (0..=255).collect() },
                mesh_use_embedded_materials: true,
                ..base(7, Marker::TRIANGLE_LIST, "all_fields")
            },
        ],
    }
}

#[test]
fn every_type_crosses_both_ways_field_by_field() {
    let domain = 21;
    let mut shell = NodeShell::start_on_domain(domain, "interop_types", vec![], Vec::<String>::new()).expect("node");
    let mut spec = Vec::new();
    let mut probes = vec![
        probe(&mut shell, "string", StringMsg { data: "héllo, iCub ✓".into() }, &mut spec),
        probe(&mut shell, "string_empty", StringMsg::default(), &mut spec),
        probe(&mut shell, "clock", Clock { clock: Time { sec: 12, nanosec: 345 } }, &mut spec),
        probe(&mut shell, "point", Point::new(0.1, -0.25, 1e-9), &mut spec),
        probe(
            &mut shell,
            "pose_stamped",
            PoseStamped {
                header: header("root_link"),
                pose: Pose {
                    position: Point::new(-0.3, 0.1, 0.05),
                    orientation: Quaternion { x: 0.0, y: 0.6, z: 0.0, w: 0.8 },
                },
            },
            &mut spec,
        ),
        probe(
            &mut shell,
            "joint_state",
            JointState {
                header: header("root_link"),
                name: (0..41).map(|i| format!("joint_{i}")).collect(),
                position: (0..41).map(|i| i as f64 * 0.01 - 0.2).collect(),
                velocity: (0..41).map(|i| -(i as f64) * 0.5).collect(),
                effort: vec![],
            },
            &mut spec,
        ),
        probe(&mut shell, "joint_state_empty", JointState::default(), &mut spec),
        probe(
            &mut shell,
            "image",
            Image {
                header: header("r_eye_camera"),
                height: 240,
                width: 320,
                encoding: "rgb8".into(),
                is_bigendian: 0,
                step: 960,
                data: (0..320 * 240 * 3).map(|i: u32| (i.wrapping_mul(2654435761) >> 24) as u8).collect(),
            },
            &mut spec,
        ),
        probe(&mut shell, "image_empty", Image { encoding: "rgb8".into(), ..Default::default() }, &mut spec),
        probe(
            &mut shell,
            "camera_info",
            CameraInfo {
                header: header("r_eye_camera"),
                height: 240,
                width: 320,
                distortion_model: "plumb_bob".into(),
                d: vec![0.0, 0.01, 0.0, 0.0, -0.001],
                k: [257.3, 0.0, 160.0, 0.0, 257.3, 120.0, 0.0, 0.0, 1.0],
                r: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
                p: [257.3, 0.0, 160.0, 0.0, 0.0, 257.3, 120.0, 0.0, 0.0, 0.0, 1.0, 0.0],
                binning_x: 1,
                binning_y: 2,
                roi: RegionOfInterest { x_offset: 3, y_offset: 4, height: 5, width: 6, do_rectify: true },
            },
            &mut spec,
        ),
        probe(
            &mut shell,
            "ds_state",
            DsState {
                header: header("root_link"),
                ds_name: "arm".into(),
                state: vec![0.1, -0.2, 0.3],
                velocity: vec![-0.01, 0.02, -0.03],
                desired: vec![0.09, -0.19, 0.29],
                attractor: vec![-0.3, 0.2, 0.1],
                phase: 0.42,
                attractor_reached: true,
                segment_index: 2,
            },
            &mut spec,
        ),
        probe(
            &mut shell,
            "object_estimates",
            ObjectEstimates {
                header: header("root_link"),
                objects: vec![
                    ObjectEstimate {
                        header: header("root_link"),
                        label: "target".into(),
                        status: ObjectEstimate::STATUS_OK,
                        status_text: "ok".into(),
                        seen_left: true,
                        seen_right: true,
                        centroid_left: [150.5, 121.25],
                        centroid_right: [162.0, 119.75],
                        blob_area_left: 812.0,
                        blob_area_right: 790.0,
                        retinal_error: [2.0, -0.25],
                        position: Point::new(-0.32, 0.12, 0.04),
                        confidence: 0.93,
                        fixated: true,
                    },
                    ObjectEstimate {
                        label: "obstacle".into(),
                        status: ObjectEstimate::STATUS_NOT_SEEN,
                        ..Default::default()
                    },
                ],
            },
            &mut spec,
        ),
        probe(&mut shell, "object_estimates_empty", ObjectEstimates::default(), &mut spec),
        probe(
            &mut shell,
            "obstacle_tags",
            ObstacleTags {
                header: header("root_link"),
                obstacles: vec![ObstacleTag {
                    header: header("root_link"),
                    label: "obstacle".into(),
                    tag: ObstacleTag::TAG_CERTAIN,
                    side: ObstacleTag::SIDE_VENTRAL,
                    obstacle_position: Point::new(-0.3, 0.05, 0.02),
                    via_point: Point::new(-0.24, 0.05, 0.06),
                    clearance: 0.012,
                }],
                predicted_path: (0..50).map(|i| Point::new(-0.1 - i as f64 * 0.004, 0.2, 0.05)).collect(),
            },
            &mut spec,
        ),
        probe(&mut shell, "marker_array", marker_array(), &mut spec),
        probe(&mut shell, "marker_array_empty", MarkerArray::default(), &mut spec),
        probe(
            &mut shell,
            "task_segment_stop",
            TaskSegment {
                header: header("root_link"),
                index: 4,
                kind: TaskSegment::KIND_STOP,
                visual_target_label: "target".into(),
                reason: "the target is out of reach by 0.213 m".into(),
                ..Default::default()
            },
            &mut spec,
        ),
        probe(
            &mut shell,
            "task_segment",
            TaskSegment {
                header: header("root_link"),
                index: 1,
                kind: TaskSegment::KIND_VIA_POINT,
                visual_target_label: "obstacle".into(),
                visual_target: Point::new(-0.3, 0.05, 0.02),
                hand_goal: Point::new(-0.24, 0.05, 0.06),
                hand_configuration: vec![0.0, 0.2, 0.4, 0.1, 0.3, 0.1, 0.3, 0.0, 0.5],
                final_segment: false,
                hand_orientation: Quaternion { x: -0.0609, y: 0.7089, z: -0.6709, w: 0.2088 },
                reason: String::new(),
            },
            &mut spec,
        ),
        probe(
            &mut shell,
            "sim_ground_truth",
            SimGroundTruth {
                header: header("root_link"),
                object_names: vec!["target".into(), "obstacle".into()],
                object_poses: vec![
                    Pose {
                        position: Point::new(-0.27, 0.0, -0.1),
                        orientation: Quaternion { x: 0.0, y: 0.0, z: 0.0, w: 1.0 },
                    },
                    Pose {
                        position: Point::new(-0.25, 0.1, -0.1),
                        orientation: Quaternion { x: 0.0, y: 0.0, z: 0.6, w: 0.8 },
                    },
                ],
                palm_pose: Pose {
                    position: Point::new(-0.2, 0.2, 0.0),
                    orientation: Quaternion { x: 0.5, y: 0.5, z: 0.5, w: 0.5 },
                },
                contacts: vec!["r_thumb_distal|target".into()],
                target_grasped: false,
                target_upright: true,
                target_held: false,
                obstacle_touched: true,
                obstacle_contact_steps: 12,
                arm_obstacle_distance: 0.0375,
                perturbations: 1,
                diverged: true,
                divergence: "the physics diverged after sim time 2.100 s: bad qpos".into(),
            },
            &mut spec,
        ),
        probe(
            &mut shell,
            "perturbation",
            Perturbation {
                header: header("root_link"),
                object: "target".into(),
                displacement: cds_reach::msgs::geometry_msgs::Vector3 { x: 0.0, y: -0.05, z: 0.0 },
            },
            &mut spec,
        ),
    ];
    let dir = tempfile::tempdir().expect("tempdir");
    let spec_path = dir.path().join("spec.json");
    std::fs::write(&spec_path, serde_json::to_vec(&spec).expect("spec")).expect("write spec");
    let peer =
        Peer::spawn(domain, &["interop", spec_path.to_str().expect("utf8"), "--duration", "40", "--stop-when-done"]);
    peer.wait_ready(Duration::from_secs(30));

    let start = Instant::now();
    let mut last_pub = Instant::now() - Duration::from_secs(1);
    while start.elapsed() < Duration::from_secs(40) {
        if last_pub.elapsed() > Duration::from_millis(100) {
            last_pub = Instant::now();
            for p in &probes {
                (p.publish)();
            }
        }
        for p in probes.iter_mut() {
            let (n, eq) = (p.poll)();
            p.received += n;
            p.equal += eq;
        }
        if probes.iter().all(|p| p.equal > 0) && start.elapsed() > Duration::from_secs(3) {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    // Keep publishing until the peer is done with its side.
    let peer_result = {
        let deadline = Instant::now() + Duration::from_secs(45);
        let handle = std::thread::spawn(move || peer.result(Duration::from_secs(60)));
        while !handle.is_finished() && Instant::now() < deadline {
            for p in &probes {
                (p.publish)();
            }
            std::thread::sleep(Duration::from_millis(100));
        }
        handle.join().expect("peer thread")
    };

    let mut failures = Vec::new();
    for p in &probes {
        if p.equal == 0 {
            failures.push(format!("rclpy → Rust {}: received {}, equal {}", p.name, p.received, p.equal));
        }
        let r = &peer_result[format!("/interop/r2p/{}", p.name)];
        if r["equal"].as_u64().unwrap_or(0) == 0 || !r["first_diff"].is_null() {
            failures.push(format!("Rust → rclpy {}: {r}", p.name));
        }
    }
    assert!(failures.is_empty(), "interop failures:\n{}", failures.join("\n"));
}

#[test]
fn rclpy_sees_node_topics_and_parameters() {
    let domain = 22;
    let dir = tempfile::tempdir().expect("tempdir");
    let params = dir.path().join("params.yaml");
    std::fs::write(
        &params,
        "/**:\n  ros__parameters:\n    label: from_wildcard\ninterop_target:\n  ros__parameters:\n    gain: 1.5\n    rate_hz: 10\n",
    )
    .expect("params");
    let specs = vec![
        ParamSpec::f64("gain", 1.0, "a gain").with_range(0.0, 5.0).live(),
        ParamSpec::i64("rate_hz", 30, "a rate").with_range(1.0, 100.0),
        ParamSpec::string("label", "x", "a label"),
    ];
    let argv = [
        "--ros-args",
        "--params-file",
        params.to_str().expect("utf8"),
        "-p",
        "rate_hz:=50",
        "-r",
        "__ns:=/robot",
        "-r",
        "/chatter:=/remapped_chatter",
    ];
    let mut shell = NodeShell::start_on_domain(domain, "interop_target", specs, argv).expect("node");
    assert_eq!(shell.param_f64("gain"), 1.5);
    assert_eq!(shell.param_i64("rate_hz"), 50);
    assert_eq!(shell.param_string("label"), "from_wildcard");
    let chatter: Publisher<StringMsg> = shell.publisher("/chatter", QosPreset::Command).expect("pub");
    let status: Publisher<JointState> = shell.publisher("status", QosPreset::SensorData).expect("pub");

    let peer = Peer::spawn(
        domain,
        &[
            "graph",
            "/robot/interop_target",
            "--duration",
            "20",
            "--params",
            "gain,rate_hz,label",
            "--set-name",
            "gain",
            "--set-value",
            "2.5",
            "--readonly-name",
            "rate_hz",
        ],
    );
    let handle = std::thread::spawn(move || peer.result(Duration::from_secs(60)));
    while !handle.is_finished() {
        let _ = chatter.publish(StringMsg { data: "hi".into() });
        let _ = status.publish(JointState::default());
        std::thread::sleep(Duration::from_millis(100));
    }
    let r = handle.join().expect("peer");
    assert_eq!(r["node_seen"], true, "{r}");
    assert_eq!(r["topics"]["/remapped_chatter"][0], "std_msgs/msg/String", "{r}");
    assert_eq!(r["topics"]["/robot/status"][0], "sensor_msgs/msg/JointState", "{r}");
    let names: Vec<&str> = r["param_names"].as_array().expect("names").iter().filter_map(|v| v.as_str()).collect();
    for n in ["gain", "rate_hz", "label", "use_sim_time"] {
        assert!(names.contains(&n), "{n} not listed: {names:?}");
    }
    assert_eq!(r["param_values"][0]["double_value"], 1.5, "{r}");
    assert_eq!(r["param_values"][1]["integer_value"], 50, "{r}");
    assert_eq!(r["param_values"][2]["string_value"], "from_wildcard", "{r}");
    assert_eq!(r["set_ok"][0]["successful"], true, "{r}");
    assert_eq!(r["set_wrong_type"][0]["successful"], false, "{r}");
    assert!(r["set_wrong_type"][0]["reason"].as_str().unwrap_or("").contains("type"), "{r}");
    assert_eq!(r["after_set"][0]["double_value"], 2.5, "{r}");
    // an integer parameter that applies at start only says so (rclcpp's read_only descriptor)
    assert_eq!(r["set_readonly"][0]["successful"], false, "{r}");
    assert!(r["set_readonly"][0]["reason"].as_str().unwrap_or("").contains("read-only"), "{r}");
    assert_eq!(shell.param_i64("rate_hz"), 50);
    assert_eq!(shell.param_f64("gain"), 2.5);
    // describe_parameters carries the declarations (issue 29, item 6), as `ros2 param describe` shows them
    let d = &r["param_descriptors"];
    assert_eq!((d[0]["name"].as_str(), d[0]["description"].as_str()), (Some("gain"), Some("a gain")), "{r}");
    assert_eq!((d[0]["type"].as_u64(), d[0]["read_only"].as_bool()), (Some(3), Some(false)), "{r}");
    let range = &d[0]["floating_point_range"][0];
    assert_eq!((range["from_value"].as_f64(), range["to_value"].as_f64()), (Some(0.0), Some(5.0)), "{r}");
    assert_eq!((d[1]["description"].as_str(), d[1]["read_only"].as_bool()), (Some("a rate"), Some(true)), "{r}");
    let range = &d[1]["integer_range"][0];
    assert_eq!(
        (range["from_value"].as_i64(), range["to_value"].as_i64(), range["step"].as_i64()),
        (Some(1), Some(100), Some(1))
    );
    assert_eq!(d[2]["description"].as_str(), Some("a label"), "{r}");
}

#[test]
fn use_sim_time_follows_an_rclpy_clock() {
    let domain = 23;
    let shell = NodeShell::start_on_domain(domain, "sim_time_node", vec![], ["--ros-args", "-p", "use_sim_time:=true"])
        .expect("node");
    assert!(shell.param_bool("use_sim_time"));
    assert_eq!(shell.now_ns(), 0, "no /clock yet: sim time is zero");
    let talker = Peer::spawn(
        domain,
        &[
            "talk",
            "/clock",
            "rosgraph_msgs/msg/Clock",
            "--rate",
            "200",
            "--duration",
            "4",
            "--warmup",
            "1",
            "--qos",
            "clock",
        ],
    );
    let deadline = Instant::now() + Duration::from_secs(20);
    let mut seen = 0;
    while Instant::now() < deadline {
        seen = shell.now_ns();
        if seen > 1_000_000_000_000 {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let sent = talker.result(Duration::from_secs(30))["sent"].as_i64().expect("sent");
    assert!(seen > 1_000_000_000_000, "sim time did not follow /clock: {seen}");
    assert!(seen <= 1_000_000_000_000 + sent * 1_000_000, "sim time ahead of the clock: {seen}");
}

/// Issue 12, item 1: a reliable rclpy publisher of 230 KB images (Fast DDS fragments each
/// into four DATA_FRAGs) reaches a reliable Rust subscriber under
/// `ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST` without loss, for longer than 128 images. With
/// RustDDS's own announcement (SUBNET, the default: loopback and LAN address) Fast DDS sends
/// every fragment to both locators, each duplicate of a last fragment leaves a reassembly
/// that never completes, and from the 129th image on the reader receives nothing (128 of 240
/// here; docs/upstream/rustdds_reliable_fragment_reassembly.md).
#[test]
fn reliable_images_from_rclpy_reach_a_localhost_rust_subscriber_without_loss() {
    let domain = 24;
    let listener = std::process::Command::new(env!("CARGO_BIN_EXE_cds_reach"))
        .args(["probe", "listen", "/interop/reliable_images", "image", "--qos", "reliable", "--duration", "17"])
        .env("ROS_DOMAIN_ID", domain.to_string())
        .env("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        .stdout(std::process::Stdio::piped())
        .spawn()
        .expect("probe listen");
    let talker = Peer::reliable_image_talker(domain, "/interop/reliable_images", 3);
    let sent = talker.result(Duration::from_secs(40))["sent"].as_u64().unwrap_or(0);
    let out = listener.wait_with_output().expect("probe output");
    let result = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .find_map(|v| v.get("result").cloned())
        .expect("the probe's result");
    let seqs: Vec<u64> = result["seqs"].as_array().expect("seqs").iter().filter_map(|s| s.as_u64()).collect();
    assert!(sent > 200, "the talker sent {sent} images");
    assert_eq!(result["take_errors"], 0, "images that did not deserialize");
    let expected: Vec<u64> = (0..sent).collect();
    let missing = expected.iter().filter(|s| !seqs.contains(s)).count();
    assert_eq!(missing, 0, "{missing} of {sent} reliable images never arrived (received {})", seqs.len());
    assert_eq!(seqs, expected, "every image once, in order");
}
