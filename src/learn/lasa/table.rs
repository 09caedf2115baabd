//! The markdown table of `cds_reach lasa`: a row per shape (SEDS, the CV choice, the
//! unconstrained baseline, our GMR against the `gmr` package, the Lyapunov bound), a mean row.

use super::benchmark::{LearnerScores, ShapeScores};

/// Running sums of one learner's scores over the shapes.
#[derive(Debug, Clone, Copy, Default)]
pub struct Totals {
    pub rmse: f64,
    pub vel: f64,
    pub dtw: f64,
    pub reach: f64,
    pub seconds: f64,
    /// The V = |ξ|² lower bound (shape scores only).
    pub bound: f64,
}

impl Totals {
    pub fn add(&mut self, s: &LearnerScores) {
        self.rmse += s.reproduction.rmse;
        self.vel += s.reproduction.velocity_rms;
        self.dtw += s.reproduction.dtw;
        self.reach += s.reach;
        self.seconds += s.train_seconds;
    }
    pub fn mean(&self, n: f64) -> Totals {
        Totals {
            rmse: self.rmse / n,
            vel: self.vel / n,
            dtw: self.dtw / n,
            reach: self.reach / n,
            seconds: self.seconds / n,
            bound: self.bound / n,
        }
    }
}

/// The table's header, with the CV columns or without.
pub fn table_header(cv: bool) -> &'static str {
    if cv {
        "| shape | SEDS RMSE | vel. err | DTW | reach | train [s] | CV K/obj | CV-choice RMSE | CV-choice reach | baseline RMSE | baseline vel. | baseline DTW | baseline reach | GMR vs gmr (rel.) | Lyapunov bound |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    } else {
        "| shape | SEDS RMSE | vel. err | DTW | reach | train [s] | baseline RMSE | baseline vel. | baseline DTW | baseline reach | GMR vs gmr (rel.) | Lyapunov bound |\n|---|---|---|---|---|---|---|---|---|---|---|---|"
    }
}

/// One shape's row.
pub fn shape_line(shape: &str, r: &ShapeScores, peer: f64) -> String {
    let (s, b) = (&r.seds, &r.baseline);
    let seds = format!(
        "| {shape} | {:.2} | {:.2} | {:.2} | {:.0} % | {:.2} |",
        s.reproduction.rmse,
        s.reproduction.velocity_rms,
        s.reproduction.dtw,
        100.0 * s.reach,
        s.train_seconds
    );
    let cv = match &r.cv {
        Some(c) => {
            format!(" {}/{} | {:.2} | {:.0} % |", c.k, c.objective, c.scores.reproduction.rmse, 100.0 * c.scores.reach)
        }
        None => String::new(),
    };
    let baseline = format!(
        " {:.2} | {:.2} | {:.2} | {:.0} % | {:.1e} | {:.2} |",
        b.reproduction.rmse,
        b.reproduction.velocity_rms,
        b.reproduction.dtw,
        100.0 * b.reach,
        peer,
        r.lyapunov_bound
    );
    seds + &cv + &baseline
}

/// The mean row over the shapes.
pub fn mean_line(cv: bool, s: &Totals, c: &Totals, b: &Totals, worst_peer: f64) -> String {
    let seds = format!(
        "| **mean** | {:.2} | {:.2} | {:.2} | {:.1} % | {:.2} |",
        s.rmse,
        s.vel,
        s.dtw,
        100.0 * s.reach,
        s.seconds
    );
    let cv = if cv { format!(" | {:.2} | {:.1} % |", c.rmse, 100.0 * c.reach) } else { String::new() };
    let baseline = format!(
        " {:.2} | {:.2} | {:.2} | {:.1} % | {:.1e} (max) | {:.2} |",
        b.rmse,
        b.vel,
        b.dtw,
        100.0 * b.reach,
        worst_peer,
        s.bound
    );
    seds + &cv + &baseline
}
