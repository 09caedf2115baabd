//! IK timing: palm position over torso + right arm (10 DoF) with the rest posture, on
//! reachable targets (FK of random configurations), from the rest posture; and one control
//! cycle of arm_ds (warm start, 2 mm step) without and with the hand-orientation task.
use cds_reach::robot::{Icub, IkSettings, IkSolver, NamedChain, OrientationTask};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Point3, SVector};
use rand::{Rng, SeedableRng};

fn bench_ik(c: &mut Criterion) {
    let icub = Icub::load_default().expect("urdf/icub.urdf");
    let chain = icub.chain(NamedChain::RightArm).expect("right_arm");
    let solver = IkSolver::new(icub.right_reach_chain().expect("chain"), IkSettings::default());
    let rest = cds_reach::robot::rest_posture::default_rest();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(42);
    // workspace of the reaching task: random postures near the rest (±0.5 rad)
    let targets: Vec<Point3<f64>> = (0..64)
        .map(|_| {
            let q: Vec<f64> = chain
                .active
                .iter()
                .zip(rest.iter())
                .map(|(a, r)| (r + rng.random_range(-0.5..0.5)).clamp(a.lower, a.upper))
                .collect();
            Point3::from(chain.fk(&q).expect("fk").translation.vector)
        })
        .collect();
    let mut k = 0;
    c.bench_function("ik_palm_position_10dof_workspace", |b| {
        b.iter(|| {
            k = (k + 1) % targets.len();
            std::hint::black_box(solver.solve(&targets[k], &rest, &rest))
        })
    });
    let wide: Vec<Point3<f64>> = (0..64)
        .map(|_| {
            let q: Vec<f64> = chain.active.iter().map(|a| rng.random_range(a.lower..=a.upper)).collect();
            Point3::from(chain.fk(&q).expect("fk").translation.vector)
        })
        .collect();
    c.bench_function("ik_palm_position_10dof_full_range", |b| {
        b.iter(|| {
            k = (k + 1) % wide.len();
            std::hint::black_box(solver.solve(&wide[k], &rest, &rest))
        })
    });
    // one arm_ds control cycle: the palm target moves 2 mm from the last solution, warm start,
    // without and with the hand-orientation task (arm_ds's `hand_orientation`)
    let steps: Vec<(Point3<f64>, SVector<f64, 10>)> = (0..64)
        .map(|i| {
            let q = *solver.solve(&targets[i], &rest, &rest).q();
            let p = solver.chain.fk(&q).translation.vector + nalgebra::Vector3::new(0.002, -0.001, 0.001);
            (Point3::from(p), q)
        })
        .collect();
    c.bench_function("ik_control_cycle_warm_position_only", |b| {
        b.iter(|| {
            k = (k + 1) % steps.len();
            std::hint::black_box(solver.solve(&steps[k].0, &steps[k].1, &rest))
        })
    });
    let mut oriented = solver.clone();
    oriented.orientation = Some(OrientationTask::new(solver.chain.fk(&steps[0].1).rotation));
    c.bench_function("ik_control_cycle_warm_with_hand_orientation", |b| {
        b.iter(|| {
            k = (k + 1) % steps.len();
            std::hint::black_box(oriented.solve(&steps[k].0, &steps[k].1, &rest))
        })
    });
}

criterion_group!(benches, bench_ik);
criterion_main!(benches);
