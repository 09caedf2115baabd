//! `cds_reach models`: the model files of `config/models/`.

use std::path::PathBuf;

use clap::Subcommand;

use crate::data::starter_models::starter_set;

#[derive(Debug, Subcommand)]
pub enum ModelsCommand {
    /// Writes the hand-written starter models (linear DS, couplings through the origin).
    Starter {
        #[arg(long, default_value = "config/models")]
        out: PathBuf,
    },
}

pub fn run(cmd: ModelsCommand) -> anyhow::Result<()> {
    match cmd {
        ModelsCommand::Starter { out } => {
            std::fs::create_dir_all(&out)?;
            for (file, model) in starter_set()? {
                let path = out.join(file);
                model.save(&path)?;
                println!("wrote {}", path.display());
            }
            Ok(())
        }
    }
}
