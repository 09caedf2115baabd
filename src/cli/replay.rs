//! `cds_reach replay planner <bag>`: the forward planner's core on a recorded bag, without
//! DDS (see [`crate::nodes::forward_planner::replay`]): the segments it makes for the bag's
//! inputs beside the ones the node sent. Two replays of one bag are equal, so comparing the
//! JSON of two builds shows whether a change kept the planner's behaviour.

use std::path::PathBuf;

use clap::{Args, Subcommand};

use crate::nodes::forward_planner::{params, replay};
use crate::ros::{shell::resolve_parameters, ParamTable, RosArgs};

#[derive(Debug, Subcommand)]
pub enum ReplayCommand {
    /// The planner's segments for a bag's recorded inputs.
    Planner(ReplayPlannerArgs),
}

#[derive(Debug, Args)]
pub struct ReplayPlannerArgs {
    /// The bag folder (a rosbag2 MCAP bag, e.g. out/demo/<run>/bag).
    pub bag: PathBuf,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// The planner's `--ros-args` after `--`, over config/forward_planner.yaml
    /// (e.g. `-- -p margin:=0.03` for a scene with its own `planner_margin`).
    #[arg(last = true)]
    pub ros_args: Vec<String>,
}

pub fn run(cmd: ReplayCommand) -> anyhow::Result<()> {
    match cmd {
        ReplayCommand::Planner(a) => planner(&a),
    }
}

fn planner(args: &ReplayPlannerArgs) -> anyhow::Result<()> {
    let file = crate::paths::resolve("config/forward_planner.yaml");
    let argv = ["--ros-args".to_string(), "--params-file".into(), file.display().to_string()]
        .into_iter()
        .chain(args.ros_args.iter().filter(|a| *a != "--ros-args").cloned());
    let ros_args = RosArgs::parse(argv)?;
    let table = ParamTable::new(resolve_parameters(&params::specs(), &ros_args, "/", "forward_planner")?);
    let r = replay::replay(&args.bag, &table)?;
    if args.json {
        let list = |v: &[replay::TimedSegment]| -> Vec<serde_json::Value> {
            v.iter()
                .map(|t| {
                    let s = &t.segment;
                    serde_json::json!({
                        "time": t.time,
                        "index": s.index,
                        "kind": format!("{:?}", s.kind),
                        "visual_target": s.visual_target,
                        "palm_goal": [s.palm_goal.x, s.palm_goal.y, s.palm_goal.z],
                        "reason": s.reason,
                    })
                })
                .collect()
        };
        let json =
            serde_json::json!({"cycles": r.cycles, "replayed": list(&r.replayed), "recorded": list(&r.recorded)});
        println!("{}", serde_json::to_string_pretty(&json)?);
        return Ok(());
    }
    println!("{} planner cycles on {}", r.cycles, args.bag.display());
    for (title, list) in [("replayed", &r.replayed), ("recorded (with resends)", &r.recorded)] {
        println!("\n{title}:\n{:>8}  {:>3}  {:<9} {:<10} palm goal (m)", "time (s)", "#", "kind", "gaze on");
        let mut last = None;
        for t in list.iter() {
            let s = &t.segment;
            // a resend is the segment before, sent again
            if last.as_ref() == Some(s) {
                continue;
            }
            let p = s.palm_goal;
            println!(
                "{:>8.2}  {:>3}  {:<9} {:<10} ({:.3}, {:.3}, {:.3}) {}",
                t.time,
                s.index,
                format!("{:?}", s.kind),
                s.visual_target,
                p.x,
                p.y,
                p.z,
                s.reason
            );
            last = Some(s.clone());
        }
    }
    Ok(())
}
