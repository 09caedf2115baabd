//! `cds_reach suite`: the eight nodes started together on a scene until Ctrl-C, each its own
//! process with its `config/<node>.yaml` (the process list of [`crate::launch::nodes`], which
//! `launch_scripts/run_suite.sh` and `launch/cds_reach.launch.py` start too).

use std::path::PathBuf;
use std::time::Duration;

use clap::Args;

use super::values;
use crate::launch::{nodes, Suite, SuiteOptions};

#[derive(Debug, Args)]
pub struct SuiteArgs {
    /// Scene file.
    #[arg(default_value = "config/scenes/default.yaml")]
    pub scene: PathBuf,
    /// The planner's margin (default: the scene's `planner_margin`, else the parameter's).
    #[arg(long, value_parser = values::metres)]
    pub margin: Option<f64>,
    /// Folder of the five CDS model files (default: config/models/).
    #[arg(long)]
    pub models: Option<PathBuf>,
    /// Every node under this namespace, its simulator's `/clock` too (two suites in one domain).
    #[arg(long)]
    pub namespace: Option<String>,
    /// Simulator real-time factor (0.5 lets two suites share two cores).
    #[arg(long, default_value_t = 1.0, value_parser = values::speed)]
    pub real_time_factor: f64,
    /// Prints each node's command line (JSON: [[binary, args…], …]) instead of starting them.
    #[arg(long)]
    pub print_commands: bool,
    /// More `--ros-args` of the planner, after `--` (e.g. `-- -p replan_distance:=0.02`).
    #[arg(last = true)]
    pub planner_args: Vec<String>,
}

pub fn run(args: SuiteArgs) -> anyhow::Result<()> {
    let mut opts = SuiteOptions::for_scene(&args.scene)?;
    opts.margin = args.margin.or(opts.margin);
    opts.models = args.models;
    opts.planner_args = args.planner_args;
    opts.namespace = args.namespace;
    opts.real_time_factor = args.real_time_factor;
    if args.print_commands {
        let commands: Vec<Vec<String>> = nodes(&opts)
            .into_iter()
            .map(|(name, node_args)| {
                std::iter::once(opts.bin_dir.join(name).display().to_string()).chain(node_args).collect()
            })
            .collect();
        println!("{}", serde_json::to_string_pretty(&commands)?);
        return Ok(());
    }
    let stop = crate::ros::shutdown::ShutdownFlag::install()?;
    let mut suite = Suite::start(&opts)?;
    eprintln!("the suite runs on {} (Ctrl-C stops it)", args.scene.display());
    let mut reported = Vec::new();
    while !stop.requested() {
        for (node, status) in suite.exited() {
            if !reported.contains(&node) {
                reported.push(node);
                eprintln!("{node} exited ({status})");
            }
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    let killed = suite.stop(Duration::from_secs(3));
    if !killed.is_empty() {
        eprintln!("killed after SIGINT: {killed:?}");
    }
    Ok(())
}
