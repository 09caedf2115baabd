//! What a quadratic Lyapunov function `V = ξᵀPξ` leaves of a LASA shape, for P = I (SEDS as
//! published), P estimated (`--weighted-lyapunov`, src/learn/seds/lyapunov.rs) and the best
//! P of a grid (P = R(φ) diag(1, eˡ) R(φ)ᵀ, φ in 1° steps, l ∈ [−4, 4] in steps of 0.1; the
//! scale of P does not matter; 2-D shapes only):
//!
//! * the share of the demonstrated velocities (every sample, ξ̇ ≠ 0) that point down V: a DS
//!   stable under V moves down V everywhere, so where a demonstration climbs V the DS cannot
//!   follow it (best: the P with the largest share);
//! * the lower bound on the reproduction RMSE of any DS stable under V
//!   (`learn::lasa::benchmark::quadratic_lyapunov_bound`; best: the P with the lowest bound).
//!
//! ```text
//! .venv/bin/python tests/peers/lasa_to_csv.py --out data/lasa
//! cargo run --release --example lasa_lyapunov_bound -- data/lasa [Shape,Shape,...]
//! ```

use cds_reach::data::lasa::{lasa_shapes, load_lasa_shape};
use cds_reach::ds::lyapunov::LyapunovMetric;
use cds_reach::learn::lasa::benchmark::quadratic_lyapunov_bound;
use cds_reach::learn::seds::lyapunov::{estimate_metric, MetricConfig};
use nalgebra::{DMatrix, Matrix2, Rotation2};

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let dir = std::path::PathBuf::from(args.get(1).map_or("data/lasa", String::as_str));
    let shapes = match args.get(2) {
        Some(list) => list.split(',').map(str::to_owned).collect(),
        None => lasa_shapes(&dir)?,
    };
    println!(
        "| shape | descending, P = I [%] | P estimated | best P | RMSE bound, P = I [mm] | P estimated | best P |\n\
         |---|---|---|---|---|---|---|"
    );
    for shape in shapes {
        let demos = load_lasa_shape(&dir, &shape)?;
        let attractor = demos.common_attractor(0.05)?;
        let (x, v) = demos.training_data(&attractor, 1);
        let descending = |metric: &LyapunovMetric| 100.0 * (1.0 - metric.rising_share(&x, &v));
        let bound = |metric: &LyapunovMetric| quadratic_lyapunov_bound(&demos, attractor.as_slice(), metric);
        let euclidean = LyapunovMetric::euclidean(demos.dim);
        let estimated = estimate_metric(&x, &v, &MetricConfig::default())?;
        let grid = grid_metrics(demos.dim);
        let best_share = grid.iter().map(descending).fold(f64::NAN, f64::max);
        let best_bound = grid.iter().map(bound).fold(f64::NAN, f64::min);
        println!(
            "| {shape} | {:.1} | {:.1} | {best_share:.1} | {:.2} | {:.2} | {best_bound:.2} |",
            descending(&euclidean),
            descending(&estimated),
            bound(&euclidean),
            bound(&estimated)
        );
    }
    Ok(())
}

/// The grid of P of the module documentation (empty unless 2-D).
fn grid_metrics(dim: usize) -> Vec<LyapunovMetric> {
    if dim != 2 {
        return Vec::new();
    }
    let mut metrics = Vec::new();
    for degrees in 0..180 {
        let r = Rotation2::new(f64::from(degrees).to_radians()).into_inner();
        for l in -40..=40 {
            let p = r * Matrix2::new(1.0, 0.0, 0.0, (f64::from(l) * 0.1).exp()) * r.transpose();
            if let Ok(metric) = LyapunovMetric::from_matrix(&DMatrix::from_column_slice(2, 2, p.as_slice()), "grid") {
                metrics.push(metric);
            }
        }
    }
    metrics
}
