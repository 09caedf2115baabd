//! `cds_reach demos`: eye–arm–hand demonstration files (docs/demonstration_format.md).

use std::path::PathBuf;

use clap::{Args, Subcommand};

use super::values;
use crate::data::demonstration::synthesis::{synthesise, SynthesisConfig};
use crate::data::demonstration::{read_recordings, write_recording};

#[derive(Debug, Subcommand)]
pub enum DemosCommand {
    /// Human-like demonstrations of the iCub scene (seeded; every number's source in the code).
    Synth(SynthArgs),
    /// Bags recorded from the running suite as demonstrations (one trial per bag).
    Import {
        /// Bag folders (`bag record`, or the `bag/` of a `cds_reach demo` run).
        #[arg(long = "bag", num_args = 1.., required = true)]
        bags: Vec<PathBuf>,
        #[arg(long)]
        out: PathBuf,
    },
    /// Checks demonstration files and prints what each model would learn from them.
    Check {
        #[arg(num_args = 1.., required = true)]
        files: Vec<PathBuf>,
    },
}

#[derive(Debug, Args)]
pub struct SynthArgs {
    /// Output CSV file.
    #[arg(long)]
    pub out: PathBuf,
    /// Scene files (default: the human study's obs1–8, the scene without obstacle and the
    /// random-target scenes).
    #[arg(long, num_args = 1..)]
    pub scenes: Vec<PathBuf>,
    #[arg(long, default_value_t = 8, value_parser = values::count)]
    pub subjects: usize,
    /// Trials per subject and scene.
    #[arg(long, default_value_t = 1, value_parser = values::count)]
    pub trials: usize,
    /// Trials per subject in a random-target scene (each its own target).
    #[arg(long, default_value_t = 2, value_parser = values::count)]
    pub random_trials: usize,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

pub fn run(cmd: DemosCommand) -> anyhow::Result<()> {
    match cmd {
        DemosCommand::Synth(a) => {
            let mut cfg = SynthesisConfig::human_study_and_random_targets();
            if !a.scenes.is_empty() {
                cfg.scenes = a.scenes;
            }
            (cfg.subjects, cfg.trials, cfg.random_trials, cfg.seed) = (a.subjects, a.trials, a.random_trials, a.seed);
            let pb = super::progress::bar(cfg.n_trials() as u64, "synthesising trials");
            let recording = synthesise(&cfg, || pb.inc(1))?;
            pb.finish_and_clear();
            write_recording(&recording, &a.out)?;
            println!(
                "wrote {} ({} trials, {} samples)",
                a.out.display(),
                recording.trials.len(),
                recording.n_samples()
            );
            Ok(())
        }
        DemosCommand::Import { bags, out } => {
            let icub = crate::robot::Icub::load_default()?;
            let chain = icub.right_reach_chain()?;
            let mut recording = crate::data::demonstration::Recording::default();
            for bag in &bags {
                let r = crate::bag::demonstration::import_bag(bag, &chain)?;
                println!("{}: {} samples", bag.display(), r.n_samples());
                recording.extend(r);
            }
            write_recording(&recording, &out)?;
            println!("wrote {} ({} trials, {} samples)", out.display(), recording.trials.len(), recording.n_samples());
            Ok(())
        }
        DemosCommand::Check { files } => {
            use crate::data::demonstration::extract::{self, Level};
            let rec = read_recordings(&files)?;
            println!("{}: {} trials, {} samples", rec.source, rec.trials.len(), rec.n_samples());
            for level in [Level::Gaze, Level::Arm, Level::Hand] {
                let d = extract::ds_demos(&rec, level)?;
                println!("  {} DS: {} demonstrations, {} points", level.as_str(), d.demos.len(), d.n_points());
            }
            let ea = extract::eye_arm_demos(&rec)?;
            let ah = extract::arm_hand_demos(&rec)?;
            println!("  eye→arm coupling: {} run pairs", ea.master.demos.len());
            println!("  arm→hand coupling: {} target segments", ah.master.demos.len());
            Ok(())
        }
    }
}
