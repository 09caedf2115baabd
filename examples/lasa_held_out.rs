//! Leave-one-demonstration-out reproduction on LASA shapes: each of a shape's 7 demos is
//! reproduced by models trained on the other 6, for the unconstrained EM fit (baseline), SEDS
//! under the estimated `V = ξᵀPξ` with `--select-starts 3`, and the same refined on the
//! training demos' reproduction (`--refine-iterations`). The refinement optimises the training
//! demos' roll-outs; this says whether it also reproduces a demonstration it has not seen.
//!
//! ```text
//! .venv/bin/python tests/peers/lasa_to_csv.py --out data/lasa
//! cargo run --release --example lasa_held_out -- data/lasa 300 BendedLine,Leaf_2,... 0.0
//! ```
//!
//! Arguments: data folder, refinement iterations, shapes, velocity weight μ, `early` for the
//! refinement's early stopping (anything else: none), and the translations of the warp
//! (`--warp-translations`, src/learn/warp.rs; 0 or absent: none) both SEDS columns learn
//! under.

use cds_reach::data::lasa::{lasa_shapes, load_lasa_shape};
use cds_reach::ds::rollout::ShiftedGmr;
use cds_reach::learn::evaluate::score_reproduction;
use cds_reach::learn::lasa::benchmark::unconstrained_gmr;
use cds_reach::learn::lasa::warp::WarpSettings;
use cds_reach::learn::seds::lyapunov::MetricConfig;
use cds_reach::learn::seds::objective::Objective;
use cds_reach::learn::train::{train_dynamics_selected, CandidateGrid, DsTrainConfig, LyapunovChoice, Refinement};

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let dir = std::path::PathBuf::from(args.get(1).map_or("data/lasa", String::as_str));
    let refine: u64 = args.get(2).map_or(Ok(300), |s| s.parse())?;
    let velocity_weight: f64 = args.get(4).map_or(Ok(0.0), |s| s.parse())?;
    let early_stopping = args.get(5).is_some_and(|s| s == "early");
    let shapes = match args.get(3) {
        Some(list) => list.split(',').map(str::to_owned).collect(),
        None => lasa_shapes(&dir)?,
    };
    let warp: usize = args.get(6).map_or(Ok(0), |s| s.parse())?;
    let cfg = DsTrainConfig {
        lyapunov: LyapunovChoice::Estimated(MetricConfig::default()),
        warp: (warp > 0).then(|| WarpSettings { translations: warp, ..Default::default() }),
        ..Default::default()
    };
    let grid = |iterations| CandidateGrid {
        objectives: vec![Objective::Mse, Objective::Likelihood],
        seeds: vec![1, 2, 3],
        refine: (iterations > 0).then_some(Refinement { iterations, velocity_weight, early_stopping }),
    };
    println!("| shape | baseline held out [mm] | SEDS held out | SEDS refined held out |\n|---|---|---|---|");
    let mut sums = [0.0; 3];
    for shape in &shapes {
        let demos = load_lasa_shape(&dir, shape)?;
        let mut rmse = [0.0; 3];
        let n = demos.demos.len();
        for out in 0..n {
            let train = demos.subset(&(0..n).filter(|&i| i != out).collect::<Vec<_>>());
            let held = demos.subset(&[out]);
            let attractor = train.common_attractor(cfg.attractor_tolerance)?;
            let baseline = unconstrained_gmr(&train, &attractor, &cfg)?;
            rmse[0] += score_reproduction(&ShiftedGmr::new(&baseline, attractor), &held, usize::MAX)?.rmse;
            for (slot, iterations) in [(1, 0), (2, refine)] {
                let (model, _) = train_dynamics_selected(&train, &cfg, &grid(iterations))?;
                rmse[slot] += score_reproduction(&model.model, &held, usize::MAX)?.rmse;
            }
        }
        let rmse = rmse.map(|r| r / n as f64);
        println!("| {shape} | {:.2} | {:.2} | {:.2} |", rmse[0], rmse[1], rmse[2]);
        for (s, r) in sums.iter_mut().zip(rmse) {
            *s += r;
        }
    }
    let m = shapes.len() as f64;
    println!("| **mean** | {:.2} | {:.2} | {:.2} |", sums[0] / m, sums[1] / m, sums[2] / m);
    Ok(())
}
