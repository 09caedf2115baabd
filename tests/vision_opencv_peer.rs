//! The Rust pipeline against the same pipeline composed from OpenCV
//! (`tests/peers/opencv_peer.py`: warpPolar, inRange, morphologyEx, connectedComponentsWithStats,
//! triangulatePoints) on the committed rendered pairs: the same blobs are found, centroids
//! agree within 0.1 px, Cartesian areas within 0.5 %, positions within 2 mm (the peer
//! triangulates by DLT, we by the midpoint of closest approach).
//!
//! Python: `$CDS_REACH_PYTHON`, else `<crate>/.venv/bin/python` (launch_scripts/setup.sh),
//! with numpy, opencv-python-headless, PyYAML.

#[path = "common_vision/mod.rs"]
mod common;

use std::path::PathBuf;
use std::process::Command;

use serde_json::Value;

fn python() -> PathBuf {
    let p = std::env::var_os("CDS_REACH_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python"));
    assert!(p.exists(), "{} missing: run launch_scripts/setup.sh or set CDS_REACH_PYTHON", p.display());
    p
}

#[test]
fn rust_and_opencv_pipelines_agree_on_every_rendered_pair() {
    let out = std::env::temp_dir().join(format!("cds_reach_opencv_peer_{}.json", std::process::id()));
    let status = Command::new(python())
        .arg(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/peers/opencv_peer.py"))
        .args(["--repeat", "1", "--json"])
        .arg(&out)
        .stdout(std::process::Stdio::null())
        .status()
        .expect("run tests/peers/opencv_peer.py");
    assert!(status.success(), "opencv_peer.py failed");
    let peer: Value = serde_json::from_str(&std::fs::read_to_string(&out).expect("peer json")).expect("json");
    let _ = std::fs::remove_file(&out);

    let (intr, pairs) = common::load_pairs();
    let (mut max_c, mut max_a, mut max_p, mut compared) = (0.0f64, 0.0f64, 0.0f64, 0);
    for pair in &pairs {
        let mut p = common::pipeline();
        let r = p.step(pair.left_view(), pair.right_view(), &pair.left_pose, &pair.right_pose, &intr);
        for est in &r.classes {
            let theirs = &peer["results"][&pair.name][&est.label];
            for (cam, ours) in [("left", est.left), ("right", est.right)] {
                let t = &theirs[cam];
                assert_eq!(
                    ours.is_some(),
                    !t.is_null(),
                    "{} {} {cam}: seen by one pipeline only",
                    pair.name,
                    est.label
                );
                if let Some(b) = ours {
                    let (tx, ty) = (t["centroid"][0].as_f64().expect("x"), t["centroid"][1].as_f64().expect("y"));
                    let dc = (b.centroid.x - tx).hypot(b.centroid.y - ty);
                    let da = (b.area_px2 / t["area_px2"].as_f64().expect("area") - 1.0).abs();
                    assert!(dc <= 0.1, "{} {} {cam}: centroid differs by {dc:.3} px", pair.name, est.label);
                    assert!(da <= 0.005, "{} {} {cam}: area differs by {:.2} %", pair.name, est.label, 100.0 * da);
                    max_c = max_c.max(dc);
                    max_a = max_a.max(da);
                }
            }
            // positions: whenever both triangulated (ours may refuse by status; compare the raw point)
            if let (Some(sp), Some(tp)) = (est.stereo, theirs["position"].as_array()) {
                let t = nalgebra::Point3::new(
                    tp[0].as_f64().expect("x"),
                    tp[1].as_f64().expect("y"),
                    tp[2].as_f64().expect("z"),
                );
                let d = (sp.position - t).norm();
                assert!(d <= 0.002, "{} {}: positions differ by {:.2} mm", pair.name, est.label, 1000.0 * d);
                max_p = max_p.max(d);
                compared += 1;
            }
        }
    }
    assert!(compared >= 20, "compared {compared} positions");
    println!(
        "Rust vs OpenCV over {} pairs: max centroid difference {max_c:.3} px, max area difference {:.2} %, max position difference {:.3} mm ({compared} positions)",
        pairs.len(),
        100.0 * max_a,
        1000.0 * max_p
    );
}
