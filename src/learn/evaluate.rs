//! How well a velocity field reproduces demonstrations (seed 002 §4.1 uses the RMSE
//! between recorded and retrieved trajectories), and how often it reaches its attractor.

use crate::data::demonstration::trajectory::DemoSet;
use crate::ds::error::Result;
use crate::ds::rollout::{rollout, RolloutConfig, VelocityField};
use crate::learn::metrics::{dtw, rmse_resampled};

/// Mean scores over the demonstrations of a set.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReproductionScore {
    /// Time-aligned position RMSE of the trajectory retrieved from each demo's start.
    pub rmse: f64,
    /// RMS of `|f̂(ξₙ) − ξ̇ₙ|` over the demonstrated points.
    pub velocity_rms: f64,
    /// DTW distance (per aligned pair) between retrieved and demonstrated paths.
    pub dtw: f64,
}

/// Retrieves each demo from its first point with its own time step and compares.
/// `dtw_stride` thins both paths for the O(n²) DTW. A retrieval that diverges is held at
/// its last finite state for the rest of the demo's duration.
pub fn score_reproduction(field: &impl VelocityField, demos: &DemoSet, dtw_stride: usize) -> Result<ReproductionScore> {
    let dim = demos.dim;
    let (mut rmse, mut vel, mut dt_sum, mut n_vel) = (0.0, 0.0, 0.0, 0usize);
    for (n, d) in demos.demos.iter().enumerate() {
        let dt = (d.t[d.len() - 1] - d.t[0]) / (d.len() - 1) as f64;
        let tr = rollout(field, d.point(0, dim), &RolloutConfig { dt, max_steps: d.len() - 1, tolerance: 0.0 })?;
        let mut x = tr.x;
        while x.len() < d.x.len() {
            let last: Vec<f64> = x[x.len() - dim..].to_vec();
            x.extend_from_slice(&last);
        }
        rmse += rmse_resampled(&d.x, &x, dim);
        let thin = |v: &[f64]| -> Vec<f64> { v.chunks(dim).step_by(dtw_stride.max(1)).flatten().copied().collect() };
        dt_sum += dtw(&thin(&x), &thin(&d.x), dim);
        let v = demos.velocities(n);
        let mut f = vec![0.0; dim];
        for i in 0..d.len() {
            field.velocity_into(d.point(i, dim), &mut f);
            vel += (0..dim).map(|j| (f[j] - v[i * dim + j]).powi(2)).sum::<f64>();
            n_vel += 1;
        }
    }
    let m = demos.demos.len() as f64;
    Ok(ReproductionScore { rmse: rmse / m, velocity_rms: (vel / n_vel as f64).sqrt(), dtw: dt_sum / m })
}

/// Share of `starts` from which the field reaches its attractor within `cfg`.
pub fn reach_fraction(field: &impl VelocityField, starts: &[Vec<f64>], cfg: &RolloutConfig) -> Result<f64> {
    let mut reached = 0usize;
    for s in starts {
        if rollout(field, s, cfg)?.reached {
            reached += 1;
        }
    }
    Ok(reached as f64 / starts.len().max(1) as f64)
}
