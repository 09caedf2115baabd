//! `cds_reach train models`: regenerates config/models/ from demonstrations.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;

use super::values;
use crate::data::demonstration::{read_recordings, write_recording};
use crate::data::synthesis::{synthesise, SynthesisConfig};
use crate::learn::model_set::{n_steps, train_model_set, ModelSetConfig};

#[derive(Debug, Args)]
pub struct TrainModelsArgs {
    /// Demonstration files or directories (docs/demonstration_format.md); none: the human
    /// study's scenes synthesised with --seed.
    #[arg(long, num_args = 1..)]
    pub demos: Vec<PathBuf>,
    #[arg(long, default_value = "config/models")]
    pub out: PathBuf,
    /// Also write the synthesised demonstrations here.
    #[arg(long)]
    pub save_demos: Option<PathBuf>,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Cross-validation folds of the grid searches (seed 002 §4.1: 10).
    #[arg(long, default_value_t = 10, value_parser = values::count)]
    pub folds: usize,
    /// K of the DS grid.
    #[arg(long, value_delimiter = ',', default_value = "2,3,4", value_parser = values::components)]
    pub k: Vec<usize>,
    /// SEDS iteration budgets of the DS grid.
    #[arg(long, value_delimiter = ',', default_value = "100,300", value_parser = values::iterations)]
    pub max_iter: Vec<u64>,
}

pub fn run(a: &TrainModelsArgs) -> anyhow::Result<()> {
    let recording = if a.demos.is_empty() {
        let cfg = SynthesisConfig { seed: a.seed, ..SynthesisConfig::human_study() };
        let pb = super::progress::bar(cfg.n_trials() as u64, "synthesising demonstrations");
        let r = synthesise(&cfg, || pb.inc(1))?;
        pb.finish_and_clear();
        r
    } else {
        read_recordings(&a.demos)?
    };
    if let Some(path) = &a.save_demos {
        write_recording(&recording, path)?;
        println!("wrote {}", path.display());
    }
    let cfg = ModelSetConfig { ds_ks: a.k.clone(), max_iters: a.max_iter.clone(), folds: a.folds, seed: a.seed, ..Default::default() };
    let pb = super::progress::bar(n_steps(&cfg, &recording), "training");
    let set = train_model_set(&recording, &cfg, &mut |what| {
        pb.set_message(format!("training {what}"));
        pb.inc(1);
    })?;
    pb.finish_and_clear();
    // every file must load before any is written: a failed set leaves the old one whole
    for (file, model) in &set.files {
        model.to_model().with_context(|| format!("{file} would not load"))?;
    }
    std::fs::create_dir_all(&a.out).with_context(|| format!("cannot create {}", a.out.display()))?;
    for (file, model) in &set.files {
        model.save(&a.out.join(file))?;
    }
    println!("{}: {} trials, {} samples\n", recording.source, recording.trials.len(), recording.n_samples());
    println!("| model | demonstrations | points | K | setting | error | time [s] |");
    println!("|---|---|---|---|---|---|---|");
    for r in &set.reports {
        println!("| {} | {} | {} | {} | {} | {:.4} | {:.1} |", r.file, r.n_demos, r.n_points, r.k, r.setting, r.error, r.seconds);
    }
    let fmt = |h: &Option<[f64; 9]>| h.map(|h| format!("{:.3?}", h)).unwrap_or_else(|| "none".into());
    println!("\nhand configuration passing an obstacle: {}\nhand configuration of the grasp:        {}", fmt(&set.hand_passing), fmt(&set.hand_grasp));
    println!("\nwrote {} models to {}", set.files.len(), a.out.display());
    Ok(())
}
