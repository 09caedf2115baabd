//! `icub_sim` publishes the robot as robot_state_publisher would: an rclpy Jazzy subscriber
//! that joins late gets `/robot_description` and `/tf_static` (latched), and `/tf` with
//! every joint state; `root_link → r_hand` composed from what it received is where
//! `cds_reach kin fk` puts the palm at the joint values of the same stamp (≤ 1 mm), with a
//! non-trivial posture commanded first (issue 29, item 1).

mod common;

use std::process::Command;
use std::time::{Duration, Instant};

use cds_reach::msgs::sensor_msgs::JointState;
use cds_reach::robot::{names, Part};
use cds_reach::ros::{NodeShell, QosPreset};
use common::{NodeProcess, Peer};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

#[test]
fn the_palm_composed_from_the_tf_rclpy_receives_is_where_forward_kinematics_puts_it() {
    let domain = 26;
    let _sim = NodeProcess::spawn(
        env!("CARGO_BIN_EXE_icub_sim"),
        &["--ros-args", "-p", "cameras:=false", "-p", "max_duration:=60.0"],
        domain,
    );
    // a posture away from zero in every joint of the chain, held by the servos
    let mut shell = NodeShell::start_on_domain(domain, "tf_test", vec![], Vec::<String>::new()).expect("node");
    let torso = shell.publisher::<JointState>(&Part::Torso.command_topic(), QosPreset::Command).expect("pub");
    let arm = shell.publisher::<JointState>(&Part::RightArm.command_topic(), QosPreset::Command).expect("pub");
    let cmd = |names: &[&str], q: &[f64]| JointState {
        name: names.iter().map(|s| s.to_string()).collect(),
        position: q.to_vec(),
        ..Default::default()
    };
    let started = Instant::now();
    while started.elapsed() < Duration::from_secs(3) {
        let _ = torso.publish(cmd(&names::TORSO, &[0.1, -0.05, 0.15]));
        let _ = arm.publish(cmd(&names::RIGHT_ARM, &[-0.7, 0.5, 0.3, 1.0, -0.4, 0.2, 0.1]));
        std::thread::sleep(Duration::from_millis(50));
    }
    let peer = Peer::spawn(domain, &["tf", names::ROOT, names::RIGHT_PALM, "--duration", "4"]);
    let r = peer.result(Duration::from_secs(40));
    eprintln!(
        "tf: {} messages at {:.1} Hz sim time; {} static frames; description {} links",
        r["tf_count"],
        r["tf_rate_hz_sim"].as_f64().unwrap_or(f64::NAN),
        r["static_frames"].as_array().map_or(0, |a| a.len()),
        r["description_links"]
    );

    let urdf = std::fs::read_to_string(common::repo().join("urdf/icub.urdf")).expect("urdf");
    let links_in_urdf = urdf.matches("<link ").count() as u64;
    assert_eq!(r["description_links"].as_u64(), Some(links_in_urdf), "the latched description is the URDF");
    let statics: Vec<(String, String)> = r["static_frames"]
        .as_array()
        .expect("static frames")
        .iter()
        .map(|p| (p[0].as_str().unwrap_or("").to_string(), p[1].as_str().unwrap_or("").to_string()))
        .collect();
    for (parent, child) in [("world", names::ROOT), ("r_eye", names::RIGHT_CAMERA), ("l_eye", names::LEFT_CAMERA)] {
        assert!(statics.contains(&(parent.to_string(), child.to_string())), "{parent} → {child} not in {statics:?}");
    }
    let moving: Vec<&str> = r["moving_frames"]
        .as_array()
        .expect("a /tf matched to a joint state")
        .iter()
        .filter_map(|f| f.as_str())
        .collect();
    for frame in ["r_forearm", "r_hand", "target", "obstacle"] {
        assert!(moving.contains(&frame) || statics.iter().any(|(_, c)| c == frame), "{frame} not in /tf: {moving:?}");
    }
    let rate = r["tf_rate_hz_sim"].as_f64().expect("rate");
    assert!(rate >= 95.0, "/tf at {rate:.1} Hz of sim time (joint states at 100 Hz)");

    // the palm as tf composes it, and as forward kinematics puts it at the same joint values
    let joints = r["joints"].as_object().expect("joint values");
    let q: serde_json::Map<String, serde_json::Value> =
        names::right_reach().iter().map(|n| (n.to_string(), joints[*n].clone())).collect();
    assert!((q["r_elbow"].as_f64().unwrap_or(0.0) - 1.0).abs() < 0.1, "the commanded posture was reached: {q:?}");
    let out = Command::new(env!("CARGO_BIN_EXE_cds_reach"))
        .args(["kin", "fk", "--chain", "right_arm", "--q"])
        .arg(serde_json::Value::Object(q).to_string())
        .output()
        .expect("cds_reach kin fk");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let fk: serde_json::Value = serde_json::from_slice(&out.stdout).expect("fk json");
    let v = |x: &serde_json::Value, i: usize| x[i].as_f64().expect("number");
    let composed = &r["composed"];
    let p_tf = Vector3::new(v(&composed["position"], 0), v(&composed["position"], 1), v(&composed["position"], 2));
    let p_fk =
        Vector3::new(v(&fk["pose"]["position"], 0), v(&fk["pose"]["position"], 1), v(&fk["pose"]["position"], 2));
    let (qt, qf) = (&composed["quaternion_xyzw"], &fk["pose"]["quaternion_wxyz"]);
    let r_tf = UnitQuaternion::from_quaternion(Quaternion::new(v(qt, 3), v(qt, 0), v(qt, 1), v(qt, 2)));
    let r_fk = UnitQuaternion::from_quaternion(Quaternion::new(v(qf, 0), v(qf, 1), v(qf, 2), v(qf, 3)));
    let (dp, da) = ((p_tf - p_fk).norm(), r_tf.angle_to(&r_fk).to_degrees());
    eprintln!("root_link → r_hand: tf {p_tf:?}, fk {p_fk:?}: {:.3} mm, {da:.4}°", dp * 1e3);
    assert!(dp <= 1e-3, "tf and fk differ by {:.3} mm", dp * 1e3);
    assert!(da <= 0.1, "tf and fk differ by {da:.3}°");
    let ages: Vec<f64> = r["ages_ms"].as_array().expect("ages").iter().filter_map(|a| a.as_f64()).collect();
    if !ages.is_empty() {
        let mut sorted = ages.clone();
        sorted.sort_by(f64::total_cmp);
        eprintln!(
            "/tf age at the subscriber (its latest /clock − stamp): median {:.1} ms sim time",
            sorted[sorted.len() / 2]
        );
    }
}
