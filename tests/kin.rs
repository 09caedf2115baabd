//! Jacobians against finite differences, IK (reach, rest posture, limits, unreachable), gaze.

use cds_reach::robot::icub::REACH_DOF;
use cds_reach::robot::solve::gaze::{Fixation, GazeKinematics, HeadJoints};
use cds_reach::robot::{names, Chain, FixedChain, Icub, IkOutcome, IkSettings, IkSolver, NamedChain, OrientationTask};
use nalgebra::{Point3, SVector, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_q(chain: &Chain, rng: &mut ChaCha8Rng) -> Vec<f64> {
    chain.active.iter().map(|a| rng.random_range(a.lower..=a.upper)).collect()
}

fn rest() -> SVector<f64, REACH_DOF> {
    cds_reach::robot::rest_posture::default_rest()
}

#[test]
fn geometric_jacobian_matches_finite_differences_on_every_named_chain() {
    let icub = Icub::load_default().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for name in NamedChain::ALL {
        let chain = icub.chain(name).unwrap();
        for _ in 0..10 {
            let q = random_q(&chain, &mut rng);
            let (tip, jac) = chain.jacobian(&q).unwrap();
            let h = 1e-6;
            for k in 0..chain.dof() {
                let mut qp = q.clone();
                qp[k] += h;
                let tp = chain.fk(&qp).unwrap();
                let lin = (tp.translation.vector - tip.translation.vector) / h;
                let ang = (tp.rotation * tip.rotation.inverse()).scaled_axis() / h;
                let col = jac.column(k);
                assert!((lin - col.fixed_rows::<3>(0)).norm() < 1e-4, "{name} joint {k} linear");
                assert!((ang - col.fixed_rows::<3>(3)).norm() < 1e-4, "{name} joint {k} angular");
            }
        }
    }
}

#[test]
fn jacobian_of_a_chain_with_mimic_joints_sums_the_coupled_columns() {
    let icub = Icub::load_default().unwrap();
    // palm -> index tip: r_hand_finger, r_index_proximal, r_index_distal (+ its mimic)
    let chain = Chain::new(&icub.model, names::RIGHT_PALM, "r_index_distal_2_link").unwrap();
    assert_eq!(chain.active_names(), vec!["r_hand_finger", "r_index_proximal", "r_index_distal"]);
    let q = vec![0.1, 0.4, 0.6];
    let (tip, jac) = chain.jacobian(&q).unwrap();
    let mut qp = q.clone();
    qp[2] += 1e-6;
    let lin = (chain.fk(&qp).unwrap().translation.vector - tip.translation.vector) / 1e-6;
    assert!((lin - jac.column(2).fixed_rows::<3>(0)).norm() < 1e-4);
}

#[test]
fn fixed_size_chain_agrees_with_dynamic_chain() {
    let icub = Icub::load_default().unwrap();
    let chain = icub.chain(NamedChain::RightArm).unwrap();
    let fixed: FixedChain<10> = icub.right_reach_chain().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for _ in 0..20 {
        let q = random_q(&chain, &mut rng);
        let qs = SVector::<f64, 10>::from_column_slice(&q);
        let (a, ja) = chain.jacobian(&q).unwrap();
        let (b, jb) = fixed.jacobian(&qs);
        assert!((a.translation.vector - b.translation.vector).norm() < 1e-12);
        assert!((ja - jb).norm() < 1e-10);
    }
    assert!(FixedChain::<9>::from_chain(&chain).is_err());
}

#[test]
fn ik_reaches_random_reachable_palm_positions_within_a_millimetre_and_the_limits() {
    let icub = Icub::load_default().unwrap();
    let chain = icub.chain(NamedChain::RightArm).unwrap();
    let solver = IkSolver::new(icub.right_reach_chain().unwrap(), IkSettings::default());
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let (mut reached, mut worst, n) = (0, 0.0f64, 100);
    for _ in 0..n {
        let q_goal = random_q(&chain, &mut rng);
        let target = Point3::from(chain.fk(&q_goal).unwrap().translation.vector);
        let outcome = solver.solve(&target, &rest(), &rest());
        let q = outcome.q();
        for i in 0..REACH_DOF {
            assert!(q[i] >= solver.chain.lower[i] - 1e-12 && q[i] <= solver.chain.upper[i] + 1e-12);
        }
        if let IkOutcome::Reached { error, .. } = outcome {
            reached += 1;
            worst = worst.max(error);
            let p = chain.fk(q.as_slice()).unwrap().translation.vector;
            assert!((p - target.coords).norm() <= 1e-3);
        }
    }
    eprintln!("IK: {reached}/{n} random reachable targets reached, worst error {:.3} mm", worst * 1e3);
    assert!(reached >= 95, "only {reached}/{n} reached");
}

#[test]
fn ik_on_the_reaching_workspace_stays_near_the_rest_posture() {
    let icub = Icub::load_default().unwrap();
    let solver = IkSolver::new(icub.right_reach_chain().unwrap(), IkSettings::default());
    let target = Point3::new(-0.25, 0.12, 0.05);
    let mut rest_a = rest();
    let mut rest_b = rest();
    rest_a[4] = 0.3; // shoulder roll low (elbow close to the body)
    rest_b[4] = 1.2; // elbow out
    let qa = *solver.solve(&target, &rest(), &rest_a).q();
    let qb = *solver.solve(&target, &rest(), &rest_b).q();
    assert!(qa[4] < qb[4] - 0.2, "rest posture should steer shoulder roll: {} vs {}", qa[4], qb[4]);
    // both reach
    for q in [qa, qb] {
        let p = solver.chain.fk(&q).translation.vector;
        assert!((p - target.coords).norm() < 1e-3);
    }
}

#[test]
fn ik_with_a_hand_orientation_turns_the_hand_and_keeps_the_position() {
    let icub = Icub::load_default().unwrap();
    let mut solver = IkSolver::new(icub.right_reach_chain().unwrap(), IkSettings::default());
    // a posture the CDS reaches beside a glass: its palm pose is the goal
    let q_goal = nalgebra::SVector::<f64, 10>::from_column_slice(&[
        -0.26, 0.03, 0.08, -0.21, 0.0, 0.28, 0.86, -0.02, 0.21, -0.05,
    ]);
    let goal = solver.chain.fk(&q_goal);
    let target = Point3::from(goal.translation.vector);
    let angle_to_goal = |q| (solver.chain.fk(q).rotation.inverse() * goal.rotation).angle();
    let plain = *solver.solve(&target, &rest(), &rest()).q();
    solver.orientation = Some(OrientationTask::new(goal.rotation));
    // warm-started from the last solution, as the arm node does every cycle
    let mut q = rest();
    for _ in 0..20 {
        let out = solver.solve(&target, &q, &rest());
        assert!(out.reached(), "{out:?}");
        q = *out.q();
    }
    let (without, with) = (angle_to_goal(&plain), angle_to_goal(&q));
    eprintln!("hand orientation error: {without:.3} rad without the task, {with:.3} rad with it");
    assert!(with < 0.05 && with < 0.5 * without, "{with} vs {without}");
    assert!((solver.chain.fk(&q).translation.vector - target.coords).norm() < 1e-3);
}

#[test]
fn unreachable_target_reports_the_nearest_reachable_point() {
    let icub = Icub::load_default().unwrap();
    let solver = IkSolver::new(icub.right_reach_chain().unwrap(), IkSettings::default());
    let target = Point3::new(-1.0, 0.2, 0.1); // a metre in front of the waist
    match solver.solve(&target, &rest(), &rest()) {
        IkOutcome::Unreachable { q, nearest, distance, .. } => {
            let p = solver.chain.fk(&q).translation.vector;
            assert!((p - nearest.coords).norm() < 1e-9);
            assert!((distance - (target - nearest).norm()).abs() < 1e-9);
            assert!(distance > 0.3 && distance < 0.7, "distance {distance}");
            // nearest point is at the edge of the workspace, toward the target
            assert!(nearest.x < -0.3, "nearest {nearest}");
        }
        other => panic!("expected unreachable, got {other:?}"),
    }
}

#[test]
fn fixation_point_of_converged_eyes_lies_in_front_and_its_inverse_fixates_it() {
    let icub = Icub::load_default().unwrap();
    let gaze = GazeKinematics::new(&icub).unwrap();
    let torso = [0.0; 3];
    let head = HeadJoints { eyes_vergence: 0.2, ..Default::default() };
    let Fixation::Point { point, gap } = gaze.fixation(&torso, &head) else {
        panic!("positive vergence must converge the axes")
    };
    assert!(gap < 1e-6, "symmetric eyes intersect, gap {gap}");
    assert!(point.x < -0.1, "fixation in front of the face (−x): {point}");
    assert!(point.y.abs() < 1e-6);
    let cameras = gaze.cameras(&torso, &head);
    let (cr, cl) = (cameras.right, cameras.left);
    assert!(cr.translation.y > cl.translation.y, "right camera on the robot's right (+y)");
    // zero vergence: parallel axes
    assert!(matches!(gaze.fixation(&torso, &HeadJoints::default()), Fixation::AtInfinity { .. }));

    // inverse over random targets in front of the robot
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for _ in 0..30 {
        let target =
            Point3::new(rng.random_range(-0.45..-0.2), rng.random_range(-0.15..0.25), rng.random_range(-0.05..0.3));
        let torso = [rng.random_range(-0.1..0.3), 0.0, rng.random_range(-0.2..0.2)];
        let sol = gaze.fixate(&torso, &target, &HeadJoints::default(), 1e-3);
        assert!(sol.fixated, "target {target}: retinal error {}", sol.retinal_error);
        let Fixation::Point { point, .. } = gaze.fixation(&torso, &sol.head) else { panic!("no fixation") };
        assert!((point - target).norm() < 5e-3, "fixation {point} vs target {target}");
        let pan = names::eye_pans(sol.head.eyes_version, sol.head.eyes_vergence);
        let (r, l) = (pan.right, pan.left);
        assert!(r.abs() <= 50f64.to_radians() + 1e-9 && l.abs() <= 50f64.to_radians() + 1e-9);
        assert!(sol.head.eyes_vergence > 0.0);
    }
}

#[test]
fn version_vergence_mapping_round_trips() {
    let pan = names::eye_pans(0.1, 0.3);
    let (r, l) = (pan.right, pan.left);
    assert!((r - (-0.05)).abs() < 1e-15 && (l - 0.25).abs() < 1e-15);
    let (v, g) = names::version_vergence(pan);
    assert!((v - 0.1).abs() < 1e-15 && (g - 0.3).abs() < 1e-15);
    let motor = names::hand_motor_from_joint(&[0.1; 9]);
    assert!((motor[0] - 0.3).abs() < 1e-15 && (motor[3] - 0.2).abs() < 1e-15);
    for v in names::hand_joint_from_motor(&motor) {
        assert!((v - 0.1).abs() < 1e-15);
    }
    let _ = Vector3::<f64>::zeros();
}

#[test]
fn model_has_the_icub_joint_set_and_frames() {
    let icub = Icub::load_default().unwrap();
    let actuated = icub.model.actuated_joint_names();
    for n in names::TORSO
        .iter()
        .chain(&names::NECK)
        .chain(&names::RIGHT_ARM)
        .chain(&names::LEFT_ARM)
        .chain(&names::RIGHT_HAND)
    {
        assert!(actuated.contains(n), "missing {n}");
    }
    for n in [names::EYES_TILT, names::RIGHT_EYE_PAN, names::LEFT_EYE_PAN] {
        assert!(actuated.contains(&n));
    }
    assert_eq!(actuated.len(), 3 + 3 + 3 + 7 + 7 + 9);
    for (joint, leader, mult) in names::RIGHT_HAND_MIMIC {
        let m = icub.model.joint(joint).and_then(|j| j.mimic.clone()).unwrap_or_else(|| panic!("{joint} mimic"));
        assert_eq!((m.leader.as_str(), m.multiplier), (leader, mult));
    }
    for f in [names::ROOT, names::RIGHT_PALM, names::LEFT_PALM, names::RIGHT_CAMERA, names::LEFT_CAMERA, names::HEAD] {
        assert!(icub.model.has_link(f), "missing frame {f}");
    }
    assert!(icub.model.collisions.len() > 20);
}
