//! One GMR query, K = 7, 2-D → 2-D: dynamic path, fixed-size path, and in the
//! same run the `gmr` Python package's per-query time (tests/peers/gmr_timing.py).

use std::hint::black_box;
use std::process::Command;

use cds_reach::data::random_models::random_stable_dynamics;
use cds_reach::ds::gmr::{FixedGmr, Gmr};
use criterion::{criterion_group, Criterion};
use nalgebra::SVector;

fn gmr_query(c: &mut Criterion) {
    let gmm = random_stable_dynamics(2, 7, 11).expect("model");
    let gmr = Gmr::new(&gmm, &[0, 1], &[2, 3]).expect("gmr");
    let fixed = FixedGmr::<2, 2>::from_gmr(&gmr).expect("fixed");
    let x = [0.7, -1.3];
    let mut out = [0.0; 2];
    c.bench_function("gmr_query_k7_2d_dynamic", |b| {
        b.iter(|| {
            gmr.predict_into(black_box(&x), &mut out);
            black_box(out)
        })
    });
    let xs = SVector::<f64, 2>::from(x);
    c.bench_function("gmr_query_k7_2d_fixed", |b| b.iter(|| black_box(fixed.predict(black_box(&xs)))));
}

fn python_peer() {
    let python = concat!(env!("CARGO_MANIFEST_DIR"), "/.venv/bin/python").to_string();
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/peers/gmr_timing.py");
    match Command::new(&python).arg(script).arg("7").output() {
        Ok(o) if o.status.success() => {
            println!("gmr (Python) peer, K = 7, 2-D -> 2-D: {}", String::from_utf8_lossy(&o.stdout).trim())
        }
        Ok(o) => println!("gmr peer failed: {}", String::from_utf8_lossy(&o.stderr)),
        Err(e) => println!("gmr peer not run ({python}): {e}"),
    }
}

criterion_group! {
    name = benches;
    // Criterion's own plots need system fonts through plotters/ab_glyph; the numbers are what matter.
    config = Criterion::default().without_plots();
    targets = gmr_query
}

fn main() {
    benches();
    python_peer();
    Criterion::default().without_plots().configure_from_args().final_summary();
}
