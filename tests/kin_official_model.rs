//! Our URDF against the official iCub model (icub-models, iCubGazeboV2_5) and against
//! MuJoCo's reading of our URDF. Reference poses are computed at test time by the Python
//! scripts in `tests/peers/` (official file read from the installed package, never copied).
//!
//! Python: the checkout's `.venv` (launch_scripts/setup.sh). Needs numpy, icub-models, mujoco.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use cds_reach::robot::{names, Chain, Icub, NamedChain};
use nalgebra::{Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{json, Value};

fn python() -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python");
    assert!(p.exists(), "{} missing: run launch_scripts/setup.sh", p.display());
    p
}

fn run_peer(script: &str, request: &Value) -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/peers").join(script);
    let mut child = Command::new(python())
        .arg(&path)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("python for the reference scripts (set CDS_REACH_PYTHON)");
    child.stdin.take().expect("stdin").write_all(request.to_string().as_bytes()).expect("write request");
    let out = child.wait_with_output().expect("reference script");
    assert!(out.status.success(), "{script} failed: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("reference JSON")
}

fn random_configs(chain: &Chain, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n).map(|_| chain.active.iter().map(|a| rng.random_range(a.lower..=a.upper)).collect()).collect()
}

fn as_map(chain: &Chain, q: &[f64]) -> Value {
    let m: serde_json::Map<String, Value> =
        chain.active.iter().zip(q).map(|(a, v)| (a.name.clone(), json!(v))).collect();
    Value::Object(m)
}

fn vec3(v: &Value) -> Vector3<f64> {
    Vector3::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap(), v[2].as_f64().unwrap())
}

fn mat3(v: &Value) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| v[i][j].as_f64().unwrap())
}

fn angle_deg(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    let r = a.transpose() * b;
    ((r.trace() - 1.0) / 2.0).clamp(-1.0, 1.0).acos().to_degrees()
}

/// Angle (deg) between two joint axes and distance (m) of a point of one from the other line.
fn axis_mismatch(p_a: &Vector3<f64>, d_a: &Vector3<f64>, p_b: &Vector3<f64>, d_b: &Vector3<f64>) -> (f64, f64) {
    let cos = d_a.normalize().dot(&d_b.normalize());
    let w = p_a - p_b;
    let d = d_b.normalize();
    (cos.clamp(-1.0, 1.0).acos().to_degrees(), (w - d * w.dot(&d)).norm())
}

#[test]
fn palm_pose_matches_official_model_over_random_torso_arm_configurations() {
    let icub = Icub::load_default().expect("our URDF");
    // docs/results/sim.md's claim: the right palm within 1 mm (measured 0.998), the left within 1.04 mm
    for (chain_name, official_frame, seed, claim_m) in [
        (NamedChain::RightArm, "r_hand_dh_frame", 11u64, 1.0e-3),
        (NamedChain::LeftArm, "l_hand_dh_frame", 12, 1.04e-3),
    ] {
        let chain = icub.chain(chain_name).unwrap();
        assert_eq!(chain.dof(), 10, "torso 3 + arm 7");
        let configs = random_configs(&chain, 60, seed);
        let request = json!({
            "frames": [official_frame],
            "configs": configs.iter().map(|q| as_map(&chain, q)).collect::<Vec<_>>(),
        });
        let reply = run_peer("official_fk.py", &request);
        let (mut max_pos, mut max_rot) = (0.0f64, 0.0f64);
        for (q, reference) in configs.iter().zip(reply["poses"].as_array().unwrap()) {
            let ours = chain.fk(q).unwrap();
            let pos = (ours.translation.vector - vec3(&reference[official_frame]["p"])).norm();
            let rot = angle_deg(ours.rotation.to_rotation_matrix().matrix(), &mat3(&reference[official_frame]["R"]));
            max_pos = max_pos.max(pos);
            max_rot = max_rot.max(rot);
        }
        eprintln!(
            "{chain_name}: palm vs official {official_frame}: max {:.3} mm, {:.5} deg over {} configs",
            max_pos * 1e3,
            max_rot,
            configs.len()
        );
        assert!(max_pos <= claim_m, "{chain_name}: palm off by {max_pos} m (docs/results/sim.md: {claim_m} m)");
        assert!(max_rot <= 0.1, "{chain_name}: palm orientation off by {max_rot} deg");
    }
}

#[test]
fn joint_axes_of_torso_arms_and_neck_match_official_model() {
    let icub = Icub::load_default().unwrap();
    let model = &icub.model;
    let chains = [NamedChain::RightArm, NamedChain::LeftArm, NamedChain::RightEye].map(|n| icub.chain(n).unwrap());
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut worst_angle = 0.0f64;
    let mut worst_dist = 0.0f64;
    for chain in &chains {
        let configs = random_configs(chain, 20, rng.random());
        // joints the official model has (it has no eyes)
        let joints: Vec<String> = chain
            .active
            .iter()
            .map(|a| a.name.clone())
            .filter(|n| n != names::EYES_TILT && n != names::RIGHT_EYE_PAN)
            .collect();
        let reply = run_peer(
            "official_fk.py",
            &json!({
                "axes": joints,
                "configs": configs.iter().map(|q| as_map(chain, q)).collect::<Vec<_>>(),
            }),
        );
        for (q, reference) in configs.iter().zip(reply["axes"].as_array().unwrap()) {
            let mut frames = Vec::new();
            chain.fk_frames(q, &mut frames);
            for (joint, frame) in chain.joints.iter().zip(&frames) {
                let Some(r) = reference.get(&joint.name) else {
                    continue;
                };
                let d_ours = frame.rotation * joint.axis.into_inner();
                let (angle, dist) =
                    axis_mismatch(&frame.translation.vector, &d_ours, &vec3(&r["point"]), &vec3(&r["dir"]));
                assert!(angle <= 0.1, "{}: axis direction off by {angle} deg", joint.name);
                assert!(dist <= 1.5e-3, "{}: axis line off by {dist} m", joint.name);
                worst_angle = worst_angle.max(angle);
                worst_dist = worst_dist.max(dist);
            }
        }
    }
    assert!(model.joint("neck_yaw").is_some());
    eprintln!("joint axes vs official: max {:.4} deg, {:.3} mm", worst_angle, worst_dist * 1e3);
}

/// The published iKin v2 eye chain (iCubEye "right_v2" / "left_v2"): H0 then links
/// `(a, d, alpha, offset)`; its end frame is the camera frame.
fn ikin_eye(q: &[f64; 8], left: bool) -> nalgebra::Isometry3<f64> {
    use std::f64::consts::FRAC_PI_2 as H;
    let tilt_d = if left { -0.034 } else { 0.034 };
    let links = [
        (0.032, 0.0, H, 0.0),
        (0.0, -0.0055, H, -H),
        (0.0, -0.2233, -H, -H),
        (0.0095, 0.0, H, H),
        (0.0, 0.0, -H, -H),
        (-0.0509, 0.08205, -H, H),
        (0.0, tilt_d, -H, 0.0),
        (0.0, 0.0, H, -H),
    ];
    let h0 = nalgebra::Isometry3::from_parts(
        nalgebra::Translation3::identity(),
        nalgebra::UnitQuaternion::from_matrix(&Matrix3::new(0.0, -1.0, 0.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0)),
    );
    let mut t = h0;
    for (k, (a, d, alpha, off)) in links.iter().enumerate() {
        t = t
            * nalgebra::Isometry3::rotation(Vector3::z() * (q[k] + off))
            * nalgebra::Isometry3::translation(*a, 0.0, *d)
            * nalgebra::Isometry3::rotation(Vector3::x() * *alpha);
    }
    t
}

#[test]
fn camera_frames_match_published_ikin_eye_chain() {
    let icub = Icub::load_default().unwrap();
    let mut worst_root = 0.0f64;
    for (name, left) in [(NamedChain::RightEye, false), (NamedChain::LeftEye, true)] {
        let chain = icub.chain(name).unwrap();
        assert_eq!(chain.tip, if left { names::LEFT_CAMERA } else { names::RIGHT_CAMERA });
        for q in random_configs(&chain, 50, 99) {
            let q8: [f64; 8] = q.clone().try_into().unwrap();
            let ikin = ikin_eye(&q8, left);
            let ours = chain.fk(&q).unwrap();
            let rot =
                angle_deg(ours.rotation.to_rotation_matrix().matrix(), ikin.rotation.to_rotation_matrix().matrix());
            assert!(rot < 1e-4, "{name}: camera orientation differs from iKin by {rot} deg");
            let pos = (ours.translation.vector - ikin.translation.vector).norm();
            // our neck base is refined to the v2.5 geometry (<= 5.4 mm from the iKin v2 table)
            assert!(pos < 6e-3, "{name}: camera position differs from iKin by {pos} m");
            worst_root = worst_root.max(pos);
            // the eye part itself (head -> camera) is exactly the published one
            let head = Chain::new(&icub.model, names::HEAD, chain.tip.as_str()).unwrap();
            let ours_rel = head.fk(&q[6..8]).unwrap();
            let yaw_frame = ikin_eye(&q8, left) * ikin_eye_tail_inverse(&q8, left);
            let ikin_rel = yaw_frame.inverse() * ikin;
            assert!(
                (ours_rel.translation.vector - ikin_rel.translation.vector).norm() < 1e-7,
                "{ours_rel} vs {ikin_rel}"
            );
        }
    }
    eprintln!("camera frames vs iKin v2 table: max {:.3} mm (neck base refinement)", worst_root * 1e3);
}

/// Inverse of the eye part of the iKin chain (from the neck-yaw frame after its rotation to
/// the camera), so that `ikin_eye * this` is the neck-yaw frame.
fn ikin_eye_tail_inverse(q: &[f64; 8], left: bool) -> nalgebra::Isometry3<f64> {
    use std::f64::consts::FRAC_PI_2 as H;
    let tilt_d = if left { -0.034 } else { 0.034 };
    let links = [(-0.0509, 0.08205, -H, H, 0.0), (0.0, tilt_d, -H, 0.0, q[6]), (0.0, 0.0, H, -H, q[7])];
    let mut t = nalgebra::Isometry3::identity();
    for (a, d, alpha, off, qq) in links {
        t = t
            * nalgebra::Isometry3::rotation(Vector3::z() * (qq + off))
            * nalgebra::Isometry3::translation(a, 0.0, d)
            * nalgebra::Isometry3::rotation(Vector3::x() * alpha);
    }
    t.inverse()
}

#[test]
fn mujoco_loads_our_urdf_with_the_expected_joints_and_the_same_kinematics() {
    let icub = Icub::load_default().unwrap();
    let chain = icub.chain(NamedChain::RightArm).unwrap();
    let configs = random_configs(&chain, 20, 3);
    let reply = run_peer(
        "mujoco_check.py",
        &json!({
            "urdf": Icub::default_urdf_path(),
            "bodies": [names::RIGHT_PALM, names::RIGHT_CAMERA],
            "configs": configs.iter().map(|q| as_map(&chain, q)).collect::<Vec<_>>(),
        }),
    );
    let joints: Vec<&str> = reply["joints"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    let ours: Vec<&str> = icub.model.joints.iter().filter(|j| j.limits.is_some()).map(|j| j.name.as_str()).collect();
    assert_eq!(joints.len(), ours.len(), "MuJoCo joints {joints:?}");
    for name in names::TORSO.iter().chain(&names::RIGHT_ARM).chain(&names::RIGHT_HAND).chain(&names::NECK) {
        assert!(joints.contains(name), "MuJoCo lacks joint {name}");
    }
    assert_eq!(reply["equalities"].as_u64(), Some(names::RIGHT_HAND_MIMIC.len() as u64), "mimic -> equality");
    assert_eq!(reply["contacts_at_zero"].as_array().map(|c| c.len()), Some(0), "self-contacts at zero posture");
    let eye = icub.chain(NamedChain::RightEye).unwrap();
    for ((q, bodies), cams) in
        configs.iter().zip(reply["poses"].as_array().unwrap()).zip(reply["cameras"].as_array().unwrap())
    {
        let p = chain.fk(q).unwrap().translation.vector;
        let m = vec3(&bodies[names::RIGHT_PALM]["p"]);
        assert!((p - m).norm() < 1e-6, "MuJoCo palm {m:?} vs ours {p:?}");
        // the MuJoCo camera (xyaxes "1 0 0 0 -1 0" in r_eye_camera) looks along our optical z
        let cam = eye.fk(&q[..3].iter().copied().chain([0.0; 5]).collect::<Vec<_>>()).unwrap();
        let view = cam.rotation * Vector3::z();
        let up = cam.rotation * -Vector3::y();
        assert!((vec3(&cams["r_cam"]["view"]) - view).norm() < 1e-6);
        assert!((vec3(&cams["r_cam"]["up"]) - up).norm() < 1e-6);
        assert!((vec3(&cams["r_cam"]["p"]) - cam.translation.vector).norm() < 1e-6);
    }
}
