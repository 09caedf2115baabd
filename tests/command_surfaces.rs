//! `icub_sim` takes the commands a ros2_control user sends (issue 29, item 4), from a real
//! rclpy Jazzy publisher: a forward controller's `std_msgs/Float64MultiArray` on
//! `/icub/<part>/commands` (one value per joint of the part, in its order) and a
//! `trajectory_msgs/JointTrajectory` on `/icub/<part>/joint_trajectory`, followed in sim time
//! through its points (interpolated, not jumped to the end). A wrong-length array and
//! trajectories with an unknown joint, times that do not increase or NaN are refused and move
//! nothing. Joint states also reach a default (reliable) rclpy subscriber on `/joint_states`.

mod common;

use std::time::{Duration, Instant};

use cds_reach::msgs::sensor_msgs::JointState;
use cds_reach::ros::{NodeShell, QosPreset};
use common::{NodeProcess, Peer};
use serde_json::json;

fn position(js: &JointState, joint: &str) -> f64 {
    js.name.iter().position(|n| n == joint).map(|i| js.position[i]).unwrap_or(f64::NAN)
}

fn trajectory(names: &[&str], points: &[(f64, &[f64])]) -> serde_json::Value {
    let points: Vec<_> = points
        .iter()
        .map(|(t, q)| {
            let (sec, nanosec) = (t.trunc() as i64, ((t.fract()) * 1e9).round() as i64);
            json!({"positions": q, "time_from_start": {"sec": sec, "nanosec": nanosec}})
        })
        .collect();
    json!({"joint_names": names, "points": points})
}

#[test]
fn forward_commands_and_joint_trajectories_from_rclpy_move_the_arm_and_bad_ones_move_nothing() {
    let domain = 25;
    let _sim = NodeProcess::spawn(
        env!("CARGO_BIN_EXE_icub_sim"),
        &["--ros-args", "-p", "cameras:=false", "-p", "max_duration:=60.0"],
        domain,
    );
    let mut shell = NodeShell::start_on_domain(domain, "surfaces_test", vec![], Vec::<String>::new()).expect("node");
    let mut js_in = shell.inbox::<JointState>("/icub/joint_states", QosPreset::SensorData).expect("sub");
    let reliable_js = Peer::spawn(
        domain,
        &["listen", "/joint_states", "sensor_msgs/msg/JointState", "--duration", "4", "--qos", "reliable"],
    );

    const ARRAY: &str = "std_msgs/msg/Float64MultiArray";
    const TRAJ: &str = "trajectory_msgs/msg/JointTrajectory";
    let entries = [
        json!({"at": 2.0, "topic": "/icub/torso/commands", "type": ARRAY, "value": {"data": [0.15, 0.0, 0.1]}}),
        json!({"at": 2.5, "topic": "/icub/torso/commands", "type": ARRAY, "value": {"data": [0.3]}}),
        json!({"at": 3.0, "topic": "/icub/right_arm/joint_trajectory", "type": TRAJ,
               "value": trajectory(&["r_elbow", "neck_pitch"], &[(1.0, &[1.0, 0.0])])}),
        json!({"at": 3.1, "topic": "/icub/right_arm/joint_trajectory", "type": TRAJ,
               "value": trajectory(&["r_elbow"], &[(1.0, &[1.0]), (1.0, &[1.1])])}),
        json!({"at": 3.2, "topic": "/icub/right_arm/joint_trajectory", "type": TRAJ,
               "value": trajectory(&["r_elbow"], &[(1.0, &[-9.0])])}),
        json!({"at": 5.0, "topic": "/icub/right_arm/joint_trajectory", "type": TRAJ,
               "value": trajectory(&["r_elbow"], &[(1.0, &[0.9]), (2.0, &[1.4])])}),
    ];
    // JSON has no NaN; Python's json reads the literal
    let spec = serde_json::to_string(&entries).expect("spec").replace("-9.0", "NaN");
    let dir = tempfile::tempdir().expect("tempdir");
    let spec_file = dir.path().join("send.json");
    std::fs::write(&spec_file, spec).expect("write spec");
    let sender = Peer::spawn(domain, &["send", spec_file.to_str().expect("path"), "--duration", "9"]);

    let mut series: Vec<(f64, f64, f64)> = Vec::new(); // sim time, torso_pitch, r_elbow
    let started = Instant::now();
    while started.elapsed() < Duration::from_secs(40) && series.last().is_none_or(|s| s.0 < 12.0) {
        js_in.drain(|m, _| {
            series.push((m.header.stamp.to_nanos() as f64 * 1e-9, position(&m, "torso_pitch"), position(&m, "r_elbow")))
        });
        std::thread::sleep(Duration::from_millis(5));
    }
    let _ = sender.result(Duration::from_secs(30));
    let reliable = reliable_js.result(Duration::from_secs(30));
    assert!(reliable["count"].as_u64().unwrap_or(0) >= 100, "a reliable rclpy subscriber on /joint_states: {reliable}");

    let first = *series.first().expect("joint states");
    let at = |t: f64| *series.iter().find(|s| s.0 >= t).unwrap_or(series.last().expect("series"));
    let torso_at = series.iter().find(|s| (s.1 - first.1).abs() > 0.02).expect("the forward command moved the torso").0;
    // the array's values arrive; the wrong-length one after it changes nothing
    let torso = at(torso_at + 2.0).1;
    assert!((torso - 0.15).abs() < 0.02, "torso_pitch {torso:.3} after [0.15, 0.0, 0.1] (then a refused [0.3])");
    // the bad trajectories (sent 1–1.2 s after the array, to 1.0, 1.1 and NaN) moved nothing:
    // 2.4 s after the torso moved, before the good one (3 s after), the elbow is near where it was
    let before = at(torso_at + 2.4).2;
    // (the torso's move bends it by ~0.03 under gravity; a bad one would have taken it to ≥ 1.0)
    assert!((before - first.2).abs() < 0.06, "r_elbow {before:.3} from {:.3} before the good trajectory", first.2);
    let elbow_at =
        series.iter().find(|s| s.0 > torso_at + 2.4 && s.2 - before > 0.04).expect("the trajectory moved the elbow").0;
    eprintln!("torso moved at {torso_at:.2} s, elbow at {elbow_at:.2} s (sim time); elbow from {:.3}", first.2);
    // through its points, not jumped to the end: near the first point (0.9) when its time
    // comes (the ramp reaches +0.04 after ~0.3 s of its 1 s), at the last (1.4) after 2 s
    let mid = at(elbow_at + 0.7).2;
    assert!((mid - 0.9).abs() < 0.1, "r_elbow {mid:.3} at the first point's time (0.9; the end 1.4)");
    let end = at(elbow_at + 2.3).2;
    assert!((end - 1.4).abs() < 0.03, "r_elbow {end:.3} after the trajectory's 2 s (its last point 1.4)");
}
