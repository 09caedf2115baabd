//! The simulated iCub with real MuJoCo physics: it holds its posture with no controller,
//! tracks position commands within limits, refuses NaN and unknown joints, renders both
//! eye cameras with the scene's colours where the kinematics say the objects are, and
//! perturbs objects by scene trigger or on demand.

use std::path::PathBuf;

use cds_reach::nodes::icub_sim::adapter;
use cds_reach::robot::names;
use cds_reach::robot::{Icub, IkSettings, IkSolver};
use cds_reach::sim::{IcubSim, Scene, SimConfig, SimError};
use cds_reach::types::Side;
use nalgebra::{Point3, SVector, Vector3};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn sim(scene: &str) -> (IcubSim, Scene) {
    let scene = Scene::load(&repo().join("config/scenes").join(scene)).expect("scene");
    let s = IcubSim::new(&repo().join("urdf/icub.urdf"), &scene, &SimConfig::default()).expect("sim");
    (s, scene)
}

fn position(s: &IcubSim, joint: &str) -> f64 {
    let js = adapter::joint_state(s.joint_readings(), 0);
    js.name.iter().position(|n| n == joint).map(|i| js.position[i]).expect("joint")
}

#[test]
fn holds_posture_without_a_controller() {
    let (mut s, scene) = sim("default.yaml");
    for _ in 0..2000 {
        s.step().expect("step");
    }
    for (joint, q) in &scene.posture {
        let got = position(&s, joint);
        assert!((got - q).abs() < 0.03, "{joint}: {got} vs posture {q}");
    }
    let target = s.object_pose("target").expect("target").translation.vector;
    let spec = scene.object("target").expect("target");
    assert!((target.x - spec.xy[0]).abs() < 0.005 && (target.y - spec.xy[1]).abs() < 0.005, "target moved: {target}");
    let truth = s.ground_truth();
    assert!(truth.target_upright && !truth.target_grasped && !truth.target_held, "resting on the table");
    // lifted off the table by no hand is not held either
    s.perturb("target", Vector3::new(0.0, 0.0, 0.03)).expect("perturb");
    s.step().expect("step");
    assert!(!s.ground_truth().target_held, "off the table but in no hand");
}

#[test]
fn tracks_commands_within_limits_and_refuses_bad_ones() {
    let (mut s, _) = sim("default.yaml");
    let used = s.command("r_elbow", 1.2).expect("command");
    assert_eq!(used, 1.2);
    let clamped = s.command("r_elbow", 99.0).expect("command");
    assert!(clamped < 2.0, "clamped to the limit: {clamped}");
    s.command("r_elbow", 0.7628).expect("command");
    s.command("r_wrist_prosup", 0.4).expect("command");
    s.command("neck_yaw", 0.3).expect("command");
    s.command("eyes_version", 0.1).expect("command");
    s.command("eyes_vergence", 0.2).expect("command");
    for _ in 0..3000 {
        s.step().expect("step");
    }
    for (joint, want) in [("r_wrist_prosup", 0.4), ("neck_yaw", 0.3), ("r_elbow", 0.7628)] {
        assert!((position(&s, joint) - want).abs() < 0.02, "{joint} {}", position(&s, joint));
    }
    assert!((position(&s, "eyes_version") - 0.1).abs() < 0.02);
    assert!((position(&s, "eyes_vergence") - 0.2).abs() < 0.02);
    assert!(matches!(s.command("r_elbow", f64::NAN), Err(SimError::NotFinite { .. })));
    assert!(matches!(s.command("r_elbw", 0.1), Err(SimError::UnknownJoint(_))));
    assert!(s.time_ns() >= 3_000_000_000);
}

#[test]
fn cameras_see_the_objects_where_the_kinematics_put_them() {
    let (mut s, _) = sim("default.yaml");
    s.step().expect("step");
    let k = s.intrinsics();
    for eye in Side::BOTH {
        let camera = s.intrinsics();
        let img = adapter::image(&camera, eye, s.render(eye), 0);
        assert_eq!((img.width, img.height, img.step, img.encoding.as_str()), (320, 240, 960, "rgb8"));
        assert_eq!(img.data.len(), 320 * 240 * 3);
        // Project the target's bowl centre with the camera pose and look at that pixel.
        let cam = s.camera_pose(eye);
        let bowl = s.object_pose("target").expect("target") * nalgebra::Point3::new(0.0, 0.0, 0.083);
        let p = cam.inverse() * bowl;
        assert!(p.z > 0.0, "target behind the {eye:?} camera: {p}");
        let (u, v) = (k.fx * p.x / p.z + k.cx, k.fy * p.y / p.z + k.cy);
        assert!((0.0..320.0).contains(&u) && (0.0..240.0).contains(&v), "target outside the {eye:?} image: {u},{v}");
        let i = 3 * (v.round() as usize * 320 + u.round() as usize);
        let (r, g, b) = (img.data[i], img.data[i + 1], img.data[i + 2]);
        assert!(
            r > 100 && r as u32 > 2 * g as u32 && r as u32 > 2 * b as u32,
            "{eye:?} pixel {u:.0},{v:.0} is {r},{g},{b}, not red"
        );
        let red =
            img.data.chunks_exact(3).filter(|p| p[0] > 100 && p[0] as u32 > 2 * (p[1] as u32 + p[2] as u32)).count();
        let green =
            img.data.chunks_exact(3).filter(|p| p[1] > 100 && p[1] as u32 > 2 * (p[0] as u32 + p[2] as u32)).count();
        assert!(red > 100 && green > 50, "{eye:?}: {red} red and {green} green pixels");
        let agree = s.raycast_agreement(eye).expect("ray-cast renderer");
        assert!(agree > 0.995, "{eye:?}: only {:.2} % of pixels agree with mj_multiRay", 100.0 * agree);
    }
}

#[test]
fn perturbations_by_request_and_by_trigger() {
    let (mut s, _) = sim("default.yaml");
    let before = s.object_pose("target").expect("target").translation.vector;
    s.perturb("target", Vector3::new(0.0, -0.04, 0.0)).expect("perturb");
    let after = s.object_pose("target").expect("target").translation.vector;
    assert!((after - before - Vector3::new(0.0, -0.04, 0.0)).norm() < 1e-9);
    assert!(matches!(s.perturb("teapot", Vector3::zeros()), Err(SimError::UnknownObject { .. })));
    assert_eq!(s.ground_truth().perturbations, 1);

    // The scene's trigger: drive the palm towards the target (IK) and it jumps once, at a
    // horizontal palm–axis distance within the scene's [0.09, 0.15] m (the palm stays 8 cm up).
    let (mut s, scene) = sim("default.yaml");
    let start = s.object_pose("target").expect("target").translation.vector;
    let icub = Icub::load_default().expect("kinematics");
    let solver = IkSolver::new(icub.right_reach_chain().expect("chain"), IkSettings::default());
    let reach: Vec<&str> = names::TORSO.iter().chain(names::RIGHT_ARM.iter()).copied().collect();
    let q0 = SVector::<f64, 10>::from_iterator(reach.iter().map(|j| scene.posture.get(*j).copied().unwrap_or(0.0)));
    let goal = Point3::new(start.x, start.y + 0.03, start.z + 0.08);
    let q = *solver.solve(&goal, &q0, &q0).q();
    let mut moved = false;
    let mut palm_at_jump = f64::NAN;
    for i in 0..3000 {
        let a = (i as f64 / 2000.0).min(1.0);
        for (k, j) in reach.iter().enumerate() {
            s.command(j, q0[k] + a * (q[k] - q0[k])).expect("cmd");
        }
        let before = s.palm_pose().translation.vector;
        s.step().expect("step");
        if (s.object_pose("target").expect("target").translation.vector - start).norm() > 0.03 {
            moved = true;
            palm_at_jump = (before.x - start.x).hypot(before.y - start.y);
            break;
        }
    }
    let gt = s.ground_truth();
    assert!(moved, "no jump; palm ended at {}", s.palm_pose().translation.vector);
    assert_eq!(gt.perturbations, 1);
    assert!((0.085..=0.155).contains(&palm_at_jump), "jumped at palm distance {palm_at_jump}");
}

#[test]
fn the_arm_obstacle_distance_is_the_gap_between_collision_shapes_and_negative_inside() {
    let (mut s, _) = sim("default.yaml");
    let palm = s.palm_pose().translation.vector;
    let obstacle = s.object_pose("obstacle").expect("obstacle").translation.vector;
    let apart = s.arm_obstacle_distance().expect("the scene has an obstacle");
    // the palm starts 12 cm from the obstacle's axis (radius 2 cm): the hand's shapes are
    // nearer than the palm centre, but not touching
    let palm_gap = (palm.x - obstacle.x).hypot(palm.y - obstacle.y) - 0.02;
    assert!(apart > 0.0 && apart < palm_gap, "arm–obstacle {apart:.3} m, palm centre gap {palm_gap:.3} m");
    assert_eq!(s.ground_truth().arm_obstacle_distance, Some(apart));
    // the obstacle moved onto the palm (its flute spans the palm's height): interpenetration
    s.perturb("obstacle", Vector3::new(palm.x - obstacle.x, palm.y - obstacle.y, 0.0)).expect("perturb");
    let inside = s.arm_obstacle_distance().expect("obstacle");
    assert!(inside < 0.0, "obstacle on the palm: {inside:.3} m");
    let (mut s, _) = sim("no_obstacle.yaml");
    assert_eq!(s.arm_obstacle_distance(), None);
}

/// A perturbation that would carry an object off the table (or 1e12 m away) is refused
/// with the workspace named, and the object stays; within the table it is made.
#[test]
fn perturbations_outside_the_workspace_are_refused_and_the_object_stays() {
    let (mut s, _) = sim("default.yaml");
    for _ in 0..50 {
        s.step().expect("step");
    }
    let before = s.object_pose("target").expect("target").translation.vector;
    for d in [Vector3::new(1e12, 0.0, 0.0), Vector3::new(0.0, 3.0, 0.0), Vector3::new(0.0, 0.0, -0.5)] {
        let e = s.perturb("target", d).err().expect("refused");
        assert!(matches!(e, SimError::OutsideWorkspace { .. }), "{e}");
        assert!(e.to_string().contains("outside the workspace (x "), "{e}");
    }
    s.step().expect("step");
    let after = s.object_pose("target").expect("target").translation.vector;
    assert!((after - before).norm() < 1e-3, "moved {}", (after - before).norm());
    assert_eq!(s.ground_truth().perturbations, 0);
    s.perturb("target", Vector3::new(0.0, -0.04, 0.0)).expect("on the table");
    assert_eq!(s.ground_truth().perturbations, 1);
}

/// A step MuJoCo cannot take (here: an object moved 1e12 m, with the workspace bound off)
/// is undone and reported, and the physics holds the last good state: time and posture do
/// not jump back (before: MuJoCo reset itself to time 0 and the default posture, silently).
#[test]
fn a_diverging_step_is_undone_and_reported_and_the_physics_holds() {
    let scene = Scene::load(&repo().join("config/scenes/default.yaml")).expect("scene");
    let config = SimConfig { bound_perturbations: false, ..SimConfig::default() };
    let mut s = IcubSim::new(&repo().join("urdf/icub.urdf"), &scene, &config).expect("sim");
    for _ in 0..100 {
        s.step().expect("step");
    }
    let (t, elbow, palm) = (s.time_ns(), position(&s, "r_elbow"), s.palm_pose().translation.vector);
    s.perturb("target", Vector3::new(1e12, 0.0, 0.0)).expect("unbounded");
    let e = s.step().err().expect("the step diverges");
    assert!(matches!(e, SimError::Diverged(_)), "{e}");
    let after = format!("after sim time {:.3} s", t as f64 * 1e-9);
    assert!(e.to_string().contains("bad qpos") && e.to_string().contains(&after), "{e}");
    assert_eq!(s.time_ns(), t, "time held");
    assert!((position(&s, "r_elbow") - elbow).abs() < 1e-9, "posture held");
    assert!((s.palm_pose().translation.vector - palm).norm() < 1e-4, "the palm where it was");
    assert!(s.step().is_err(), "further steps are refused");
    assert_eq!(s.time_ns(), t);
    let gt = s.ground_truth();
    assert!(gt.divergence.as_deref().is_some_and(|d| d.contains("bad qpos")), "{:?}", gt.divergence);
}

/// The ray-cast cameras cast each geom only over the pixels its bounding sphere and its
/// enclosing box can cover: the images are the same, byte for byte, as casting every geom
/// over every pixel, with the arm held out in front of the eyes (long capsules near the
/// cameras, where the bounds matter most) and at rest.
#[test]
fn tight_camera_bounds_give_the_images_of_casting_every_pixel() {
    use cds_reach::sim::raycast_camera::Bounds;
    let (mut s, _) = sim("default.yaml");
    for (elbow, shoulder_pitch) in [(0.3, -0.2), (1.2, -1.0), (0.8, -1.4)] {
        s.command("r_elbow", elbow).expect("command");
        s.command("r_shoulder_pitch", shoulder_pitch).expect("command");
        for _ in 0..600 {
            s.step().expect("step");
        }
        for eye in Side::BOTH {
            s.set_camera_bounds(Bounds::Tight);
            let tight = s.render(eye).to_vec();
            s.set_camera_bounds(Bounds::WholeImage);
            let every = s.render(eye).to_vec();
            let differ = tight.chunks_exact(3).zip(every.chunks_exact(3)).filter(|(a, b)| a != b).count();
            assert_eq!(differ, 0, "{eye:?}, elbow {elbow}, shoulder {shoulder_pitch}: {differ} pixels differ");
        }
    }
}

/// The simulator node casts its frames on another thread from views captured at the frame's
/// sim time while the physics steps on: a view cast later, elsewhere, is the frame of then.
#[test]
fn a_view_cast_on_another_thread_after_the_arm_moved_is_the_frame_of_its_capture() {
    let (mut s, _) = sim("default.yaml");
    s.command("r_elbow", 1.2).expect("command");
    s.command("r_shoulder_pitch", -1.0).expect("command");
    for _ in 0..100 {
        s.step().expect("step");
    }
    let views = Side::BOTH.map(|eye| s.camera_view(eye).expect("ray-cast renderer"));
    let frames = Side::BOTH.map(|eye| s.render(eye).to_vec());
    for _ in 0..200 {
        s.step().expect("step");
    }
    let later = s.render(Side::Right).to_vec();
    let moved = later.chunks_exact(3).zip(frames[1].chunks_exact(3)).filter(|(a, b)| a != b).count();
    assert!(moved > 500, "the arm moved in view: {moved} pixels changed");
    let mut camera = s.detached_camera().expect("ray-cast renderer");
    let cast = std::thread::spawn(move || views.map(|v| camera.render_view(&v).to_vec())).join().expect("thread");
    for (k, eye) in Side::BOTH.into_iter().enumerate() {
        let differ = cast[k].chunks_exact(3).zip(frames[k].chunks_exact(3)).filter(|(a, b)| a != b).count();
        assert_eq!(differ, 0, "{eye:?}: {differ} pixels differ from the frame rendered at the capture");
    }
}
