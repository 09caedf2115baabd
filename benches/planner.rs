//! The forward planner's plan (eye–arm prediction + tagging) for 1 and 10 objects, with no
//! arm model (`plan_*`) and with the node's arm model (`plan_with_arm_*`: the grasp side
//! chosen by palm IK + collision shapes, the way down from a via point judged), and one
//! control cycle of a DS node core (arm: DS level + palm IK; hand: DS level), with the
//! starter models; the plans also with the models of config/models/ (`*_learned`: K = 4 gaze
//! and arm DS and eye→arm coupling). Goals (issue 9): plan ≤ 0.5 ms, one CDS node cycle ≤ 10 µs
//! of compute (the arm's IK is reported beside it).

use std::hint::black_box;

use cds_reach::data::model_file::{load_model, LoadedModel};
use cds_reach::data::starter_models::starter_set;
use cds_reach::ds::coupling::Coupling;
use cds_reach::ds::dynamics::DynamicsModel;
use cds_reach::nodes::ds_node::hand::{HandCore, HandInputs, RestCriterion};
use cds_reach::nodes::ds_node::level::DsLevel;
use cds_reach::nodes::forward_planner::core::{PlannerCore, PlannerInputs, PlannerSettings, SeenObject};
use cds_reach::nodes::forward_planner::prediction::{PredictionSettings, ReachPredictor};
use cds_reach::plan::ArmModel;
use cds_reach::plan::IkArm;
use cds_reach::robot::grasp::Grasp;
use cds_reach::robot::grasp::{HAND_GRASP, HAND_OPEN};
use cds_reach::robot::Icub;
use cds_reach::types::Gains;
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Point3, SVector, Vector3};

struct Reachable;
impl ArmModel for Reachable {
    fn check(&self, _: &Point3<f64>) -> Result<(), f64> {
        Ok(())
    }
}

/// Which model set a benchmark runs with.
#[derive(Clone, Copy)]
enum ModelSet {
    Starter,
    /// The files of config/models/.
    Committed,
}

fn models(set: ModelSet) -> (DynamicsModel, Coupling, DynamicsModel, DynamicsModel) {
    let mut m = std::collections::HashMap::new();
    for (name, file) in starter_set().expect("starter") {
        let model = match set {
            ModelSet::Starter => file.to_model().expect("model"),
            ModelSet::Committed => {
                let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("config/models").join(name);
                load_model(&path).unwrap_or_else(|e| panic!("{e}")).1
            }
        };
        m.insert(name, model);
    }
    let dynamics = |n: &str| match m.get(n) {
        Some(LoadedModel::Dynamics(d)) => d.clone(),
        _ => panic!("{n}"),
    };
    let Some(LoadedModel::Coupling(c)) = m.get("eye_arm_coupling.yaml") else { panic!("coupling") };
    (dynamics("gaze_ds.yaml"), c.clone(), dynamics("arm_ds.yaml"), dynamics("hand_ds.yaml"))
}

fn planner<A: ArmModel>(set: ModelSet, arm_model: A, grasp: Grasp) -> PlannerCore<A> {
    let (gaze, coupling, arm, _) = models(set);
    let predictor =
        ReachPredictor::new(gaze, coupling, arm, Gains::default(), PredictionSettings::default()).expect("predictor");
    let settings = PlannerSettings { grasp, ..Default::default() };
    PlannerCore::new(settings, predictor, arm_model)
}

fn scene(n_obstacles: usize) -> Vec<SeenObject> {
    let mut objects = vec![SeenObject {
        label: "target".into(),
        centre: Point3::new(-0.25, -0.1, -0.045),
        radius: 0.03,
        height: 0.11,
    }];
    for k in 0..n_obstacles {
        objects.push(SeenObject {
            label: format!("obstacle{k}"),
            centre: Point3::new(-0.2 - 0.02 * k as f64, 0.1 - 0.02 * k as f64, -0.04),
            radius: 0.02,
            height: 0.12,
        });
    }
    objects
}

fn bench(c: &mut Criterion) {
    let point_grasp = Grasp { offset: Vector3::zeros(), ..Grasp::default() };
    let icub = Icub::load_default().expect("urdf");
    for (set, suffix) in [(ModelSet::Starter, ""), (ModelSet::Committed, "_learned")] {
        for n in [0usize, 9] {
            plan_bench(c, &format!("plan_{}_objects{suffix}", n + 1), scene(n), || {
                planner(set, Reachable, point_grasp)
            });
        }
        for n in [0usize, 9] {
            plan_bench(c, &format!("plan_with_arm_{}_objects{suffix}", n + 1), scene(n), || {
                planner(set, IkArm::new(&icub).expect("arm"), Grasp::default())
            });
        }
    }
    hand_cycle(c);
}

/// Re-plans every iteration (the target moves by more than the re-plan distance).
fn plan_bench<A: ArmModel>(c: &mut Criterion, name: &str, objects: Vec<SeenObject>, make: impl Fn() -> PlannerCore<A>) {
    let mut moved = objects;
    c.bench_function(name, |b| {
        let mut p = make();
        let mut k = 0u64;
        b.iter(|| {
            k += 1;
            moved[0].centre.y = -0.1 + 0.02 * (k % 2) as f64;
            let inputs =
                PlannerInputs { objects: &moved, palm: Some(Point3::new(-0.25, 0.22, -0.01)), ..Default::default() };
            black_box(p.step(black_box(&inputs)).expect("plan"))
        })
    });
}

fn hand_cycle(c: &mut Criterion) {
    let (_, _, _, hand) = models(ModelSet::Starter);
    let mut core = HandCore::new(
        DsLevel::new(hand.to_fixed().expect("fixed"), Gains::default(), 1e-9),
        SVector::zeros(),
        SVector::repeat(1.6),
        RestCriterion::default(),
    );
    let inputs = HandInputs {
        goal: Some(SVector::from(HAND_GRASP)),
        desired: Some(SVector::repeat(0.1)),
        joints: Some(SVector::from(HAND_OPEN)),
    };
    c.bench_function("hand_ds_cycle", |b| b.iter(|| black_box(core.step(black_box(&inputs), 0.01))));
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
