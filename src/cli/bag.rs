//! `cds_reach bag record | info | play`.

use std::path::PathBuf;
use std::time::Duration;

use super::values;
use clap::{Args, Subcommand};
use regex::Regex;

use crate::bag::play::{parse_remap, play, PlayOptions, PlayReliability};
use crate::bag::record::{record, RecordOptions};
use crate::bag::BagReader;
use crate::bag::ChunkCompression;
use crate::ros::shell::NodeShell;

#[derive(Debug, Subcommand)]
pub enum BagCommand {
    /// Record live topics into a rosbag2 (MCAP) folder.
    Record(RecordArgs),
    /// Summarise a bag.
    Info { bag: PathBuf },
    /// Republish a bag with its recorded timing.
    Play(PlayArgs),
}

#[derive(Debug, Args)]
pub struct RecordArgs {
    /// Topics to record (exact names).
    pub topics: Vec<String>,
    /// Output folder (must not exist).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Also record topics matching this regular expression.
    #[arg(short = 'e', long)]
    pub regex: Option<String>,
    /// Record all topics.
    #[arg(short, long)]
    pub all: bool,
    /// Stop after this many seconds (default: on Ctrl-C).
    #[arg(short, long, value_parser = values::seconds)]
    pub duration: Option<f64>,
    /// Stop after this many messages.
    #[arg(long)]
    pub max_messages: Option<u64>,
    /// Compress each MCAP chunk: zstd, lz4 or none (rosbag2's MCAP storage presets).
    #[arg(long, default_value = "none")]
    pub compression: ChunkCompression,
    /// ROS arguments for the recorder node (`--ros-args …`).
    #[arg(last = true)]
    pub ros_args: Vec<String>,
}

#[derive(Debug, Args)]
pub struct PlayArgs {
    pub bag: PathBuf,
    /// Speed factor.
    #[arg(short, long, default_value_t = 1.0, value_parser = values::speed)]
    pub rate: f64,
    /// Publish /clock at this rate [Hz] with the bag's time.
    #[arg(long, value_parser = values::rate_hz)]
    pub clock: Option<f64>,
    /// Seconds to wait for subscribers before the first message.
    #[arg(long, default_value_t = 1.0, value_parser = values::wait_seconds)]
    pub wait: f64,
    /// Best-effort writers on every topic (default: each topic with the QoS it was recorded with).
    #[arg(long, conflicts_with = "reliable")]
    pub best_effort: bool,
    /// Reliable writers on every topic: they reach reliable subscribers of topics recorded best effort.
    #[arg(long)]
    pub reliable: bool,
    /// Play only these topics (as recorded, before any remapping).
    #[arg(long, num_args = 1..)]
    pub topics: Vec<String>,
    /// Play the bag again and again until stopped.
    #[arg(long = "loop")]
    pub loop_playback: bool,
    /// Publish a recorded topic under another name: `/from:=/to` (repeatable).
    #[arg(long = "remap", value_name = "FROM:=TO")]
    pub remaps: Vec<String>,
    #[arg(last = true)]
    pub ros_args: Vec<String>,
}

fn ros_argv(extra: &[String]) -> Vec<String> {
    if extra.is_empty() || extra[0] == "--ros-args" {
        extra.to_vec()
    } else {
        std::iter::once("--ros-args".to_string()).chain(extra.iter().cloned()).collect()
    }
}

pub fn run(cmd: BagCommand) -> anyhow::Result<()> {
    match cmd {
        BagCommand::Info { bag } => {
            let r = BagReader::open(&bag)?;
            print!("{}", r.info());
            Ok(())
        }
        BagCommand::Record(a) => {
            if a.topics.is_empty() && a.regex.is_none() && !a.all {
                anyhow::bail!("name topics, or give --regex or --all");
            }
            let regex = a.regex.as_deref().map(Regex::new).transpose()?;
            let shell = NodeShell::start_with_args("cds_reach_bag_recorder", vec![], ros_argv(&a.ros_args))?;
            let options = RecordOptions {
                topics: a.topics,
                regex,
                all: a.all,
                duration: a.duration.map(Duration::from_secs_f64),
                max_messages: a.max_messages,
                compression: a.compression,
            };
            let bar = indicatif::ProgressBar::new_spinner();
            bar.set_message(format!("recording into {}", a.output.display()));
            let meta = record(shell.context(), &a.output, &options, &shell.shutdown, |n| {
                bar.set_message(format!("{n} messages into {}", a.output.display()));
                bar.tick();
            })?;
            bar.finish_and_clear();
            println!(
                "recorded {} messages on {} topics into {}",
                meta.message_count,
                meta.topics_with_message_count.len(),
                a.output.display()
            );
            Ok(())
        }
        BagCommand::Play(a) => {
            let reader = BagReader::open(&a.bag)?;
            let shell = NodeShell::start_with_args("cds_reach_bag_player", vec![], ros_argv(&a.ros_args))?;
            let options = PlayOptions {
                rate: a.rate,
                clock_hz: a.clock,
                discovery_wait: Duration::from_secs_f64(a.wait.max(0.0)),
                reliability: match (a.best_effort, a.reliable) {
                    (true, _) => PlayReliability::BestEffort,
                    (_, true) => PlayReliability::Reliable,
                    _ => PlayReliability::AsRecorded,
                },
                topics: (!a.topics.is_empty()).then_some(a.topics),
                loop_playback: a.loop_playback,
                remaps: a.remaps.iter().map(|r| parse_remap(r)).collect::<Result<_, _>>()?,
            };
            let n = play(shell.context(), &reader, &options, &shell.shutdown)?;
            println!("published {n} messages from {}", a.bag.display());
            Ok(())
        }
    }
}
