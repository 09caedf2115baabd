//! How well a dynamics model reproduces demonstrations (seed 002 §4.1 uses the
//! RMSE between recorded and retrieved trajectories).

use super::demos::DemoSet;
use super::dynamics::DynamicsModel;
use super::error::Result;
use super::metrics::{dtw, rmse_resampled};
use super::simulate::{simulate, SimConfig};

/// Mean scores over the demonstrations of a set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReproductionScore {
    /// Time-aligned position RMSE of the trajectory retrieved from each demo's start.
    pub rmse: f64,
    /// RMS of `|f̂(ξₙ) − ξ̇ₙ|` over the demonstrated points.
    pub velocity_rms: f64,
    /// DTW distance (per aligned pair) between retrieved and demonstrated paths.
    pub dtw: f64,
}

/// Retrieves each demo from its first point with its own time step and compares.
/// `dtw_stride` thins both paths for the O(n²) DTW.
pub fn score_reproduction(model: &DynamicsModel, demos: &DemoSet, dtw_stride: usize) -> Result<ReproductionScore> {
    let dim = demos.dim;
    let (mut rmse, mut vel, mut dt_sum, mut n_vel) = (0.0, 0.0, 0.0, 0usize);
    for (n, d) in demos.demos.iter().enumerate() {
        let dt = (d.t[d.len() - 1] - d.t[0]) / (d.len() - 1) as f64;
        let tr = simulate(model, d.point(0, dim), &SimConfig { dt, max_steps: d.len() - 1, tolerance: 0.0 })?;
        rmse += rmse_resampled(&d.x, &tr.x, dim);
        let thin = |v: &[f64]| -> Vec<f64> { v.chunks(dim).step_by(dtw_stride.max(1)).flatten().copied().collect() };
        dt_sum += dtw(&thin(&tr.x), &thin(&d.x), dim);
        let v = demos.velocities(n);
        let mut f = vec![0.0; dim];
        for i in 0..d.len() {
            model.velocity_into(d.point(i, dim), &mut f);
            vel += (0..dim).map(|j| (f[j] - v[i * dim + j]).powi(2)).sum::<f64>();
            n_vel += 1;
        }
    }
    let m = demos.demos.len() as f64;
    Ok(ReproductionScore { rmse: rmse / m, velocity_rms: (vel / n_vel as f64).sqrt(), dtw: dt_sum / m })
}
