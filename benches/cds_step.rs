//! One full three-level CDS step (Algorithm 1 of seed 002): eye 2-D, arm 3-D,
//! hand 9-D, two norm couplings; every model K = 7.

use std::hint::black_box;

use cds_reach::data::random_models::{random_gmm, random_stable_dynamics};
use cds_reach::ds::cascade::{CdsChain, CdsState, SlaveLevel};
use cds_reach::ds::coupling::{Coupling, CouplingFn};
use cds_reach::ds::dynamics::DynamicsModel;
use cds_reach::types::{Gains, HandOffset, PalmOffset, RetinalError};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{DVector, SVector};

fn chain() -> CdsChain {
    let ds = |d, seed| {
        DynamicsModel::new(random_stable_dynamics(d, 7, seed).expect("ds"), DVector::zeros(d), "bench").expect("ds")
    };
    let coupling = |m, s, seed| {
        Coupling::new(random_gmm(1 + s, 7, seed).expect("gmm"), CouplingFn::Norm, m, "bench").expect("coupling")
    };
    let level = |m, s, seed| SlaveLevel {
        coupling: coupling(m, s, seed),
        ds: ds(s, seed + 1),
        gains: Gains::default(),
        tolerance: 1e-9,
    };
    CdsChain::new(ds(2, 1), 1e-9, vec![level(2, 3, 10), level(3, 9, 20)]).expect("chain")
}

fn cds_step(c: &mut Criterion) {
    let chain = chain();
    let fixed = chain.to_eye_arm_hand::<1, 1>().expect("fixed");
    let start = CdsState {
        eye: RetinalError::new(SVector::from([30.0, -40.0])),
        arm: PalmOffset::new(SVector::from([0.1, -0.05, 0.2])),
        hand: HandOffset::new(SVector::from_element(0.3)),
    };
    c.bench_function("cds_step_3level_fixed", |b| {
        b.iter(|| {
            let mut s = start;
            black_box(fixed.step(black_box(&mut s), 0.01));
            s
        })
    });
    let mut state = chain.zero_state();
    c.bench_function("cds_step_3level_dynamic", |b| {
        b.iter(|| {
            state[0].copy_from_slice(start.eye.px.as_slice());
            state[1].copy_from_slice(start.arm.m.as_slice());
            state[2].copy_from_slice(start.hand.rad.as_slice());
            black_box(chain.step(black_box(&mut state), 0.01))
        })
    });
}

criterion_group! {
    name = benches;
    // Criterion's own plots need system fonts through plotters/ab_glyph; the numbers are what matter.
    config = Criterion::default().without_plots();
    targets = cds_step
}
criterion_main!(benches);
