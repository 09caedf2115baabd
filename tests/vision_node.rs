//! `vision_segmentation` and `icub_sim` as separate processes over real DDS: with the
//! gaze on the target (gaze kinematics), the triangulated target lies within 1 cm of the
//! simulator's truth (the red volume's centroid); when the cameras fall silent, every
//! class is reported not seen instead of a stale position.

mod common;

use std::time::{Duration, Instant};

use cds_reach::msgs::cds_reach_msgs::{ObjectEstimate, ObjectEstimates, SimGroundTruth};
use cds_reach::msgs::sensor_msgs::JointState;
use cds_reach::robot::solve::gaze::{GazeKinematics, HeadJoints};
use cds_reach::robot::Icub;
use cds_reach::ros::{NodeShell, QosPreset};
use cds_reach::sim::Scene;
use common::NodeProcess;
use nalgebra::Point3;

#[test]
fn fixated_target_is_triangulated_within_a_centimetre() {
    let domain = 71;
    let repo = common::repo();
    let mut sim = Some(NodeProcess::spawn(env!("CARGO_BIN_EXE_icub_sim"), &[], domain));
    let params = repo.join("config/vision_segmentation.yaml");
    let _vision = NodeProcess::spawn(
        env!("CARGO_BIN_EXE_vision_segmentation"),
        &["--ros-args", "--params-file", params.to_str().expect("utf8")],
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

    let mut best: Option<(f64, ObjectEstimate)> = None;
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
                    if best.as_ref().is_none_or(|(b, _)| e < *b) {
                        best = Some((e, target.clone()));
                    }
                }
            } else {
                // Nothing but fresh estimates may carry a position.
                assert!(target.status == ObjectEstimate::STATUS_OK || target.position.x.is_nan(), "{target:?}");
            }
        });
        std::thread::sleep(Duration::from_millis(50));
    }
    let (err, est) = best.expect("no fixated, fresh target estimate");
    eprintln!("target statuses: {statuses:?}");
    eprintln!(
        "fixated target: best error {:.2} mm over {fresh_fixated} estimates, after {:.1} s",
        err * 1e3,
        start.elapsed().as_secs_f64()
    );
    assert!(fresh_fixated >= 10, "only {fresh_fixated} fixated estimates");
    assert!(err <= 0.01, "target error {:.1} mm: {est:?} vs {truth:?}", err * 1e3);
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
