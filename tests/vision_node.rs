//! `vision_segmentation` and `icub_sim` as separate processes over real DDS: with the
//! gaze on the target (gaze kinematics), the triangulated target lies within 1 cm of the
//! simulator's truth (the red volume's centroid), over raw or PNG-compressed images; when
//! the cameras fall silent, every
//! class is reported not seen instead of a stale position.

mod common;

use std::time::{Duration, Instant};

use cds_reach::msgs::cds_reach_msgs::{ObjectEstimate, ObjectEstimates, SimGroundTruth};
use cds_reach::msgs::sensor_msgs::JointState;
use cds_reach::robot::solve::gaze::{GazeKinematics, HeadJoints};
use cds_reach::robot::Icub;
use cds_reach::ros::{NodeShell, QosPreset};
use cds_reach::sim::Scene;
use common::{NodeProcess, Peer};
use nalgebra::Point3;

#[test]
fn fixated_target_is_triangulated_within_a_centimetre() {
    triangulates_the_fixated_target_within_a_centimetre(71, "raw");
}

/// The same over `image_raw/compressed` (issue 12, item 2): lossless PNG, the same claim.
#[test]
fn over_compressed_images_the_fixated_target_is_triangulated_within_a_centimetre() {
    triangulates_the_fixated_target_within_a_centimetre(75, "compressed");
}

/// Fixates the scene's target, checks ten fixated estimates from `image_transport`
/// (raw | compressed) against the truth, then silences the cameras.
fn triangulates_the_fixated_target_within_a_centimetre(domain: u16, image_transport: &str) {
    let repo = common::repo();
    let mut sim = Some(NodeProcess::spawn(env!("CARGO_BIN_EXE_icub_sim"), &[], domain));
    let params = repo.join("config/vision_segmentation.yaml");
    let transport = format!("image_transport:={image_transport}");
    let _vision = NodeProcess::spawn(
        env!("CARGO_BIN_EXE_vision_segmentation"),
        &["--ros-args", "--params-file", params.to_str().expect("utf8"), "-p", &transport],
        domain,
    );
    let mut shell = NodeShell::start_on_domain(domain, "vision_test", vec![], Vec::<String>::new()).expect("node");
    let mut js_in = shell.inbox::<JointState>("/icub/joint_states", QosPreset::SensorData).expect("sub");
    let mut objects_in = shell.inbox::<ObjectEstimates>("/vision/objects", QosPreset::Command).expect("sub");
    let mut gt_in = shell.inbox::<SimGroundTruth>("/icub/sim/ground_truth", QosPreset::Command).expect("sub");
    let head = shell.publisher::<JointState>("/icub/head/command", QosPreset::Command).expect("pub");

    // Point the gaze at the target as the scene file places it.
    let scene = Scene::load(&Scene::default_file()).expect("scene");
    let t = scene.object("target").expect("target");
    let aim = Point3::new(t.xy[0], t.xy[1], scene.table.top_z() + t.shape.volume_centroid_height());
    let deadline = Instant::now() + Duration::from_secs(30);
    let first = loop {
        if let Some(js) = js_in.latest() {
            break js;
        }
        assert!(Instant::now() < deadline, "no joint states");
        std::thread::sleep(Duration::from_millis(20));
    };
    let at = |n: &str| first.name.iter().position(|x| x == n).map(|i| first.position[i]).unwrap_or(0.0);
    let gaze = GazeKinematics::new(&Icub::load_default().expect("kin")).expect("gaze");
    let start_head = HeadJoints {
        neck_pitch: at("neck_pitch"),
        neck_roll: at("neck_roll"),
        neck_yaw: at("neck_yaw"),
        eyes_tilt: at("eyes_tilt"),
        eyes_version: at("eyes_version"),
        eyes_vergence: at("eyes_vergence"),
    };
    let look = gaze.fixate(&[at("torso_pitch"), at("torso_roll"), at("torso_yaw")], &aim, &start_head, 1e-3);
    assert!(look.fixated, "gaze solution {look:?}");
    let h = look.head;
    let cmd = JointState {
        name: ["neck_pitch", "neck_roll", "neck_yaw", "eyes_tilt", "eyes_version", "eyes_vergence"]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        position: vec![h.neck_pitch, h.neck_roll, h.neck_yaw, h.eyes_tilt, h.eyes_version, h.eyes_vergence],
        ..Default::default()
    };

    // Every fixated, fresh estimate counts (the worst must meet the claim, not the best).
    let mut worst: Option<(f64, ObjectEstimate)> = None;
    let mut errors: Vec<f64> = Vec::new();
    let mut truth: Option<Point3<f64>> = None;
    let start = Instant::now();
    let mut fresh_fixated = 0;
    let mut statuses = std::collections::BTreeMap::<String, u32>::new();
    while start.elapsed() < Duration::from_secs(40) && fresh_fixated < 10 {
        let _ = head.publish(cmd.clone());
        if let Some(g) = gt_in.latest() {
            let p = g.object_poses[0].position;
            truth = Some(Point3::new(p.x, p.y, p.z + t.shape.volume_centroid_height()));
        }
        objects_in.drain(|m, _| {
            let Some(target) = m.objects.iter().find(|o| o.label == "target") else { return };
            *statuses
                .entry(format!("{} fixated={}", target.status_text.split(':').next().unwrap_or(""), target.fixated))
                .or_insert(0) += 1;
            if target.status == ObjectEstimate::STATUS_OK && target.fixated {
                if let Some(gt) = truth {
                    let p = Point3::new(target.position.x, target.position.y, target.position.z);
                    let e = (p - gt).norm();
                    fresh_fixated += 1;
                    errors.push(e);
                    if worst.as_ref().is_none_or(|(w, _)| e > *w) {
                        worst = Some((e, target.clone()));
                    }
                }
            } else {
                // Nothing but fresh estimates may carry a position.
                assert!(target.status == ObjectEstimate::STATUS_OK || target.position.x.is_nan(), "{target:?}");
            }
        });
        std::thread::sleep(Duration::from_millis(50));
    }
    let (err, est) = worst.expect("no fixated, fresh target estimate");
    errors.sort_by(f64::total_cmp);
    eprintln!("target statuses: {statuses:?}");
    eprintln!(
        "fixated target: error median {:.2} mm, worst {:.2} mm over {fresh_fixated} estimates, after {:.1} s",
        errors[errors.len() / 2] * 1e3,
        err * 1e3,
        start.elapsed().as_secs_f64()
    );
    assert!(fresh_fixated >= 10, "only {fresh_fixated} fixated estimates");
    assert!(err <= 0.01, "worst target error {:.1} mm: {est:?} vs {truth:?}", err * 1e3);
    assert!(est.retinal_error[0].abs() <= 5.0 && est.retinal_error[1].abs() <= 5.0, "{est:?}");

    // The cameras fall silent: every class is reported not seen, no stale position.
    sim.take();
    let start = Instant::now();
    let mut silent_report = None;
    while start.elapsed() < Duration::from_secs(10) && silent_report.is_none() {
        objects_in.drain(|m, _| {
            if m.objects.iter().all(|o| o.status == ObjectEstimate::STATUS_NOT_SEEN && o.position.x.is_nan()) {
                silent_report = Some(m);
            }
        });
        std::thread::sleep(Duration::from_millis(50));
    }
    assert!(silent_report.is_some(), "no 'not seen' report after the cameras stopped");
}

/// Images that never make a stereo pair (one camera dead, or the two cameras' stamps never
/// equal) are reported as every class not seen after `image_timeout` (1 s), not left silent
/// (issue 11, item 5: the watchdog was fed by any single image, and nothing was published
/// before the first pair).
#[test]
fn a_dead_camera_or_stamps_that_never_pair_are_reported_not_seen() {
    use cds_reach::msgs::builtin_interfaces::Time;
    use cds_reach::msgs::sensor_msgs::Image;
    use cds_reach::msgs::std_msgs::Header;
    let domain = 72;
    let params = common::repo().join("config/vision_segmentation.yaml");
    let _vision = NodeProcess::spawn(
        env!("CARGO_BIN_EXE_vision_segmentation"),
        &["--ros-args", "--params-file", params.to_str().expect("utf8")],
        domain,
    );
    let mut shell = NodeShell::start_on_domain(domain, "dead_camera_test", vec![], Vec::<String>::new()).expect("node");
    let left = shell.publisher::<Image>("/icub/cam/left/image_raw", QosPreset::SensorData).expect("pub");
    let right = shell.publisher::<Image>("/icub/cam/right/image_raw", QosPreset::SensorData).expect("pub");
    let mut objects_in = shell.inbox::<ObjectEstimates>("/vision/objects", QosPreset::Command).expect("sub");
    let image = |sec: i32, nanosec: u32| Image {
        header: Header::new(Time { sec, nanosec }, "camera"),
        height: 240,
        width: 320,
        encoding: "rgb8".into(),
        is_bigendian: 0,
        step: 960,
        data: vec![40; 320 * 240 * 3],
    };
    // Sends images at 30 Hz until `until` holds for a report, for at most 8 s: the left
    // camera's, and the right one's `right_offset_ns` later (None: the right camera is dead).
    let mut k = 0u32;
    let mut send_until = |right_offset_ns: Option<u32>, until: &dyn Fn(&ObjectEstimates) -> bool| {
        let start = Instant::now();
        let mut met = None;
        while start.elapsed() < Duration::from_secs(8) && met.is_none() {
            let (sec, ns) = (k as i32 / 30, (k % 30) * 33_000_000);
            let _ = left.publish(image(sec, ns));
            if let Some(offset) = right_offset_ns {
                let _ = right.publish(image(sec, ns + offset));
            }
            k += 1;
            objects_in.drain(|m, _| {
                if met.is_none() && until(&m) {
                    met = Some(start.elapsed());
                }
            });
            std::thread::sleep(Duration::from_millis(33));
        }
        met
    };
    let not_seen = |m: &ObjectEstimates| {
        !m.objects.is_empty()
            && m.objects.iter().all(|o| o.status == ObjectEstimate::STATUS_NOT_SEEN && o.position.x.is_nan())
    };
    let dead = send_until(None, &not_seen).expect("the right camera dead: images flowed for 8 s, no 'not seen'");
    // pairs (no joint states: reported without a camera pose, but processed)
    let paired = |m: &ObjectEstimates| m.objects.iter().any(|o| o.status == ObjectEstimate::STATUS_NO_CAMERA_POSE);
    send_until(Some(0), &paired).expect("stereo pairs are processed");
    let unpaired =
        send_until(Some(5_000_000), &not_seen).expect("stamps 5 ms apart: images flowed for 8 s, no 'not seen'");
    eprintln!(
        "every class reported not seen {:.2} s after the start with one camera dead, {:.2} s after the pairs stopped",
        dead.as_secs_f64(),
        unpaired.as_secs_f64()
    );
    assert!(unpaired >= Duration::from_millis(900), "not before image_timeout (1 s): {unpaired:?}");
}

/// Bad input at the node: images of a wrong encoding or truncated, camera_info that is no
/// calibration, joint states with NaN or fewer positions than names. Each kind is named once
/// on /rosout, bad images are reported as such (no position), and the node goes on: good
/// images after it are processed (before: bad camera_info and joint states were dropped
/// without a word).
#[test]
fn bad_images_camera_info_and_joint_states_are_named_once_and_the_node_goes_on() {
    use cds_reach::msgs::builtin_interfaces::Time;
    use cds_reach::msgs::rcl_interfaces::Log;
    use cds_reach::msgs::sensor_msgs::{CameraInfo, Image};
    use cds_reach::msgs::std_msgs::Header;
    let domain = 73;
    let params = common::repo().join("config/vision_segmentation.yaml");
    let mut vision = NodeProcess::spawn(
        env!("CARGO_BIN_EXE_vision_segmentation"),
        &["--ros-args", "--params-file", params.to_str().expect("utf8")],
        domain,
    );
    let mut shell = NodeShell::start_on_domain(domain, "vision_adversary", vec![], Vec::<String>::new()).expect("node");
    let left = shell.publisher::<Image>("/icub/cam/left/image_raw", QosPreset::SensorData).expect("pub");
    let right = shell.publisher::<Image>("/icub/cam/right/image_raw", QosPreset::SensorData).expect("pub");
    let info = shell.publisher::<CameraInfo>("/icub/cam/left/camera_info", QosPreset::SensorData).expect("pub");
    let joints = shell.publisher::<JointState>("/icub/joint_states", QosPreset::SensorData).expect("pub");
    let mut objects_in = shell.inbox::<ObjectEstimates>("/vision/objects", QosPreset::Command).expect("sub");
    let mut log_in = shell.inbox::<Log>("/rosout", QosPreset::Rosout).expect("sub");
    let image = |k: u32, encoding: &str, bytes: usize| Image {
        header: Header::new(Time { sec: (k / 30) as i32, nanosec: (k % 30) * 33_000_000 }, "camera"),
        height: 240,
        width: 320,
        encoding: encoding.into(),
        is_bigendian: 0,
        step: 960,
        data: vec![40; bytes],
    };
    let head_names: Vec<String> = [
        "torso_pitch",
        "torso_roll",
        "torso_yaw",
        "neck_pitch",
        "neck_roll",
        "neck_yaw",
        "eyes_tilt",
        "eyes_version",
        "eyes_vergence",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let mut logs: Vec<String> = Vec::new();
    let full = 320 * 240 * 3;
    let mut k = 0u32;
    // Sends `frames` pairs (and bad camera_info and joint states), returns the statuses seen.
    let mut run = |frames: u32, encoding: &str, bytes: usize, bad_side_input: bool| {
        let mut statuses = std::collections::BTreeMap::<u8, u32>::new();
        for _ in 0..frames {
            let _ = left.publish(image(k, encoding, bytes));
            let _ = right.publish(image(k, encoding, bytes));
            if bad_side_input {
                let mut bad_k = CameraInfo { width: 320, height: 240, ..Default::default() };
                bad_k.k = [0.0, 0.0, 160.0, 0.0, f64::NAN, 120.0, 0.0, 0.0, 1.0];
                let _ = info.publish(bad_k);
                let stamp = Time { sec: (k / 30) as i32, nanosec: (k % 30) * 33_000_000 };
                let mut nan = vec![0.0; 9];
                nan[3] = f64::NAN;
                let _ = joints.publish(JointState {
                    header: Header::new(stamp, ""),
                    name: head_names.clone(),
                    position: if k % 2 == 0 { nan } else { vec![0.0; 4] },
                    ..Default::default()
                });
            }
            k += 1;
            objects_in.drain(|m, _| {
                if let Some(o) = m.objects.first() {
                    *statuses.entry(o.status).or_insert(0) += 1;
                }
            });
            log_in.drain(|m, _| logs.push(m.msg));
            std::thread::sleep(Duration::from_millis(33));
        }
        statuses
    };
    let bad_status = |s: &std::collections::BTreeMap<u8, u32>| s.get(&ObjectEstimate::STATUS_BAD_IMAGE).copied();
    let wrong_encoding = run(45, "mono16", full, true);
    let truncated = run(45, "rgb8", full / 2, true);
    let bad = bad_status(&wrong_encoding).unwrap_or(0) + bad_status(&truncated).unwrap_or(0);
    let statuses = run(45, "rgb8", full, false); // good images, no joint state near them
    std::thread::sleep(Duration::from_millis(300));
    drop(run);
    log_in.drain(|m, _| logs.push(m.msg));

    assert!(bad >= 30, "bad images reported as such: {bad} of 90");
    let good = statuses.get(&ObjectEstimate::STATUS_NO_CAMERA_POSE).copied().unwrap_or(0);
    assert!(good >= 20, "good images after the bad ones are processed: {statuses:?}");
    let count = |needle: &str| logs.iter().filter(|l| l.contains(needle)).count();
    assert_eq!(count("not used for the camera poses"), 1, "bad joint states named once: {logs:#?}");
    // whichever bad joint state came first: its joint named, with the value or the lengths
    assert!(
        logs.iter()
            .any(|l| l.contains("`neck_pitch` = NaN") || l.contains("9 names but 4 positions (none for `neck_roll`)")),
        "the joint and what is wrong with it named: {logs:#?}"
    );
    assert_eq!(count("camera_info 320×240 with fx 0"), 1, "bad camera_info named once: {logs:#?}");
    let image_lines = count("further images with this kind of fault not logged");
    assert!((2..=4).contains(&image_lines), "each kind of bad image named once per camera: {logs:#?}");
    assert!(vision.0.try_wait().expect("poll").is_none(), "vision_segmentation is still up");
}

/// The classes' thresholds are live parameters: set over the parameter services (by rclpy,
/// as `ros2 param set` does), `target.min_brightness` = 255 makes the red target invisible
/// within a moment, and set back it is seen again (before: read once at start; a set was
/// refused as read-only).
#[test]
fn a_class_threshold_set_while_running_takes_effect() {
    use cds_reach::msgs::rcl_interfaces::Log;
    let domain = 74;
    let params = common::repo().join("config/vision_segmentation.yaml");
    let _sim = NodeProcess::spawn(env!("CARGO_BIN_EXE_icub_sim"), &[], domain);
    let _vision = NodeProcess::spawn(
        env!("CARGO_BIN_EXE_vision_segmentation"),
        &["--ros-args", "--params-file", params.to_str().expect("utf8")],
        domain,
    );
    let mut shell = NodeShell::start_on_domain(domain, "live_vision_test", vec![], Vec::<String>::new()).expect("node");
    let mut objects_in = shell.inbox::<ObjectEstimates>("/vision/objects", QosPreset::Command).expect("sub");
    let mut log_in = shell.inbox::<Log>("/rosout", QosPreset::Rosout).expect("sub");
    // Whether the target is seen by the right camera in the next estimates (within `wait`).
    let mut target_seen = |want: bool, wait: Duration| -> Option<Duration> {
        let start = Instant::now();
        let mut streak = 0;
        while start.elapsed() < wait {
            objects_in.drain(|m, _| {
                if let Some(t) = m.objects.iter().find(|o| o.label == "target") {
                    streak = if t.seen_right == want { streak + 1 } else { 0 };
                }
            });
            if streak >= 5 {
                return Some(start.elapsed());
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        None
    };
    target_seen(true, Duration::from_secs(30)).expect("the target is seen at the default threshold");
    let set = |value: &str| {
        let peer = Peer::spawn(
            domain,
            &[
                "graph",
                "/vision_segmentation",
                "--duration",
                "20",
                "--set-name",
                "target.min_brightness",
                "--set-value",
                value,
            ],
        );
        peer.result(Duration::from_secs(40))
    };
    let r = set("255.0");
    assert_eq!(r["set_ok"][0]["successful"], true, "the set is taken: {r}");
    let hidden = target_seen(false, Duration::from_secs(5)).expect("min_brightness 255: the target is no longer seen");
    let r = set("12.0");
    assert_eq!(r["set_ok"][0]["successful"], true, "{r}");
    let back = target_seen(true, Duration::from_secs(5)).expect("min_brightness 12 again: the target is seen again");
    eprintln!(
        "the target vanished {:.2} s and came back {:.2} s after the sets returned",
        hidden.as_secs_f64(),
        back.as_secs_f64()
    );
    let mut logs = Vec::new();
    log_in.drain(|m, _| logs.push(m.msg));
    assert!(logs.iter().filter(|l| l.contains("colour classes updated")).count() >= 2, "{logs:#?}");
}

/// A PNG bomb on the compressed image topics (issue 28: a 74-byte PNG declaring
/// 100 000 × 100 000 pixels ended the node with "memory allocation of 30000000000 bytes
/// failed"): refused before decoding, named once per camera, and good frames after it are
/// processed.
#[test]
fn a_png_bomb_on_the_compressed_topics_is_refused_named_once_and_the_node_goes_on() {
    use cds_reach::msgs::builtin_interfaces::Time;
    use cds_reach::msgs::rcl_interfaces::Log;
    use cds_reach::msgs::sensor_msgs::{CompressedImage, Image};
    use cds_reach::msgs::std_msgs::Header;
    use cds_reach::ros::compressed_image::compress_png;
    let domain = 76;
    let params = common::repo().join("config/vision_segmentation.yaml");
    let mut vision = NodeProcess::spawn(
        env!("CARGO_BIN_EXE_vision_segmentation"),
        &["--ros-args", "--params-file", params.to_str().expect("utf8"), "-p", "image_transport:=compressed"],
        domain,
    );
    let mut shell = NodeShell::start_on_domain(domain, "png_bomber", vec![], Vec::<String>::new()).expect("node");
    let topic = |side: &str| format!("/icub/cam/{side}/image_raw/compressed");
    let left = shell.publisher::<CompressedImage>(&topic("left"), QosPreset::SensorData).expect("pub");
    let right = shell.publisher::<CompressedImage>(&topic("right"), QosPreset::SensorData).expect("pub");
    let mut objects_in = shell.inbox::<ObjectEstimates>("/vision/objects", QosPreset::Command).expect("sub");
    let mut log_in = shell.inbox::<Log>("/rosout", QosPreset::Rosout).expect("sub");
    let stamp = |k: u32| Header::new(Time { sec: (k / 30) as i32, nanosec: (k % 30) * 33_000_000 }, "camera");
    // the bomb: a PNG header of 100 000 × 100 000 colour pixels and one empty data chunk
    let mut bomb = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bomb, 100_000, 100_000);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().expect("header");
        writer.write_chunk(png::chunk::IDAT, &[0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01]).expect("chunk");
    }
    assert!(bomb.len() < 100, "a bomb of {} bytes", bomb.len());
    let good = compress_png(&Image {
        height: 240,
        width: 320,
        encoding: "rgb8".into(),
        step: 960,
        data: vec![40; 320 * 240 * 3],
        ..Default::default()
    })
    .expect("png");
    let mut logs: Vec<String> = Vec::new();
    let mut k = 0u32;
    let mut run = |frames: u32, bad: bool| {
        let mut statuses = std::collections::BTreeMap::<u8, u32>::new();
        for _ in 0..frames {
            let frame = if bad {
                CompressedImage { header: stamp(k), format: "rgb8; png compressed rgb8".into(), data: bomb.clone() }
            } else {
                CompressedImage { header: stamp(k), ..good.clone() }
            };
            let _ = left.publish(frame.clone());
            let _ = right.publish(frame);
            k += 1;
            objects_in.drain(|m, _| {
                if let Some(o) = m.objects.first() {
                    *statuses.entry(o.status).or_insert(0) += 1;
                }
            });
            log_in.drain(|m, _| logs.push(m.msg));
            std::thread::sleep(Duration::from_millis(33));
        }
        statuses
    };
    run(60, true);
    let after = run(45, false);
    std::thread::sleep(Duration::from_millis(300));
    drop(run);
    log_in.drain(|m, _| logs.push(m.msg));

    assert!(vision.0.try_wait().expect("poll").is_none(), "vision_segmentation is still up");
    let named = logs.iter().filter(|l| l.contains("declares 100000×100000 pixels")).count();
    assert!((1..=2).contains(&named), "the bomb named once per camera: {logs:#?}");
    let processed = after.get(&ObjectEstimate::STATUS_NO_CAMERA_POSE).copied().unwrap_or(0);
    assert!(processed >= 20, "good frames after the bombs are processed: {after:?}");
}
