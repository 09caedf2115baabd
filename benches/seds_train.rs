//! SEDS training on one LASA shape (Angle: 7 demos × 1000 points, K = 7, MSE,
//! every 10th sample). Needs `python tests/peers/lasa_to_csv.py --out data/lasa`.

use std::path::Path;

use cds_reach::data::lasa::load_lasa_shape;
use cds_reach::learn::seds::fit::SedsConfig;
use cds_reach::learn::seds::objective::Objective;
use cds_reach::learn::train::{train_dynamics, DsTrainConfig};
use criterion::{criterion_group, criterion_main, Criterion};

fn seds_train(c: &mut Criterion) {
    let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/data/lasa"));
    let demos = match load_lasa_shape(dir, "Angle") {
        Ok(d) => d,
        Err(e) => {
            eprintln!("skipping seds_train: {e} (run python tests/peers/lasa_to_csv.py --out data/lasa)");
            return;
        }
    };
    let mut group = c.benchmark_group("seds_train");
    group.sample_size(10);
    for objective in [Objective::Mse, Objective::Likelihood] {
        let cfg = DsTrainConfig {
            seds: SedsConfig { k: 7, objective, max_iter: 500, ..Default::default() },
            stride: 10,
            ..Default::default()
        };
        group.bench_function(format!("lasa_angle_k7_{objective}"), |b| {
            b.iter(|| train_dynamics(&demos, &cfg).expect("training"))
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    // Criterion's own plots need system fonts through plotters/ab_glyph; the numbers are what matter.
    config = Criterion::default().without_plots();
    targets = seds_train
}
criterion_main!(benches);
