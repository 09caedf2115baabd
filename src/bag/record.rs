//! `cds_reach bag record`: subscribes to live topics as raw CDR and writes them to a bag.
//!
//! Topics are chosen by exact name or regular expression and picked up as they are
//! discovered (a node that starts later is recorded from then on). Readers are best
//! effort and volatile, so they match every publisher; receive time is the log time,
//! as `ros2 bag record` does. Messages go through a channel to one writer thread, so
//! the DDS side never waits on the disk.

use std::collections::BTreeSet;
use std::path::Path;
use std::time::{Duration, Instant};

use futures::StreamExt;
use regex::Regex;
use ros2_client::Context;
use rustdds::policy::{Durability, History, Reliability};
use rustdds::{QosPolicyBuilder, TopicKind};

use super::error::BagError;
use super::metadata::{qos_entry, BagMetadata};
use super::writer::BagWriter;
use crate::msgs::builtin_interfaces::Time;
use crate::msgs::msg_def::split_type_name;
use crate::ros::raw::{RawCdr, RawCdrAdapter};
use crate::ros::shutdown::ShutdownFlag;

/// Which topics to record and for how long.
#[derive(Debug, Clone, Default)]
pub struct RecordOptions {
    /// Exact topic names (`/icub/joint_states`).
    pub topics: Vec<String>,
    /// A regular expression on topic names.
    pub regex: Option<Regex>,
    /// Record every topic (except `/rosout` and `/parameter_events`, unless named).
    pub all: bool,
    /// Stop after this long (else on SIGINT/SIGTERM).
    pub duration: Option<Duration>,
    /// Stop after this many messages.
    pub max_messages: Option<u64>,
}

impl RecordOptions {
    pub fn wants(&self, topic: &str) -> bool {
        if self.topics.iter().any(|t| t == topic) {
            return true;
        }
        if let Some(re) = &self.regex {
            if re.is_match(topic) {
                return true;
            }
        }
        self.all && topic != "/rosout" && topic != "/parameter_events"
    }
}

/// A discovered DDS topic in ROS terms, or None for non-topic traffic (services, discovery).
pub fn ros_topic_of(dds_name: &str, dds_type: &str) -> Option<(String, String)> {
    let topic = if let Some(rest) = dds_name.strip_prefix("rt/") {
        format!("/{rest}")
    } else if dds_name.starts_with('/') {
        dds_name.to_string()
    } else {
        return None;
    };
    let (pkg, name) = split_type_name(dds_type).ok()?;
    Some((topic, format!("{pkg}/msg/{name}")))
}

enum Event {
    NewTopic { topic: String, ros_type: String },
    Message { topic: String, time_ns: u64, raw: RawCdr },
}

/// How often the recorder looks for new topics.
const DISCOVERY_PERIOD: Duration = Duration::from_millis(100);

/// Records until the duration, the message budget or a shutdown signal; returns the
/// bag's metadata. `progress` is called with the message count about once a second.
pub fn record(
    context: &Context,
    folder: &Path,
    options: &RecordOptions,
    shutdown: &ShutdownFlag,
    mut progress: impl FnMut(u64),
) -> Result<BagMetadata, BagError> {
    let mut writer = BagWriter::create(folder)?;
    let (tx, rx) = crossbeam_channel::unbounded::<Event>();
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .enable_all()
        .build()
        .map_err(|e| BagError::Dds(e.to_string()))?;
    let participant = context.domain_participant();
    let subscriber =
        participant.create_subscriber(&QosPolicyBuilder::new().build()).map_err(|e| BagError::Dds(e.to_string()))?;
    let reader_qos = QosPolicyBuilder::new()
        .reliability(Reliability::BestEffort)
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 100 })
        .build();

    let started = Instant::now();
    let mut subscribed = BTreeSet::new();
    let mut last_discovery = None::<Instant>;
    let mut last_progress = Instant::now();
    loop {
        if shutdown.requested() || options.duration.is_some_and(|d| started.elapsed() >= d) {
            break;
        }
        if options.max_messages.is_some_and(|m| writer.message_count() >= m) {
            break;
        }
        if last_discovery.is_none_or(|t| t.elapsed() > DISCOVERY_PERIOD) {
            last_discovery = Some(Instant::now());
            for t in context.discovered_topics() {
                let Some((topic, ros_type)) = ros_topic_of(&t.name, &t.type_name) else {
                    continue;
                };
                if !options.wants(&topic) || subscribed.contains(&topic) {
                    continue;
                }
                let dds_topic = participant
                    .create_topic(t.name.clone(), t.type_name.clone(), &reader_qos, TopicKind::NoKey)
                    .map_err(|e| BagError::Dds(e.to_string()))?;
                let reader = subscriber
                    .create_simple_datareader_no_key::<RawCdr, RawCdrAdapter>(&dds_topic, Some(reader_qos.clone()))
                    .map_err(|e| BagError::Dds(e.to_string()))?;
                subscribed.insert(topic.clone());
                let _ = tx.send(Event::NewTopic { topic: topic.clone(), ros_type });
                let tx = tx.clone();
                runtime.spawn(async move {
                    let stream = reader.as_async_stream();
                    futures::pin_mut!(stream);
                    while let Some(sample) = stream.next().await {
                        if let Ok(change) = sample {
                            let time_ns = Time::now().to_nanos() as u64;
                            let raw = change.into_value();
                            if tx.send(Event::Message { topic: topic.clone(), time_ns, raw }).is_err() {
                                break;
                            }
                        }
                    }
                });
            }
        }
        // Drain for at most one discovery period: a busy topic (100 Hz /clock beside 100 Hz joint
        // states) never leaves a 10 ms gap, and an unbounded drain would starve discovery.
        let drain_until = Instant::now() + DISCOVERY_PERIOD;
        while let Ok(ev) = rx.recv_deadline(drain_until) {
            match ev {
                Event::NewTopic { topic, ros_type } => {
                    tracing::info!("recording {topic} [{ros_type}]");
                    writer.add_topic(&topic, &ros_type, qos_entry(false, false, 100))?;
                }
                Event::Message { topic, time_ns, raw } => writer.write(&topic, time_ns, &raw.0)?,
            }
            if options.max_messages.is_some_and(|m| writer.message_count() >= m) {
                break;
            }
        }
        if last_progress.elapsed() > Duration::from_secs(1) {
            last_progress = Instant::now();
            progress(writer.message_count());
        }
    }
    runtime.shutdown_background();
    // Drain what already arrived.
    while let Ok(ev) = rx.try_recv() {
        match ev {
            Event::NewTopic { topic, ros_type } => writer.add_topic(&topic, &ros_type, qos_entry(false, false, 100))?,
            Event::Message { topic, time_ns, raw } => {
                if options.max_messages.is_none_or(|m| writer.message_count() < m) {
                    writer.write(&topic, time_ns, &raw.0)?
                }
            }
        }
    }
    progress(writer.message_count());
    writer.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_dds_names() {
        assert_eq!(
            ros_topic_of("rt/icub/joint_states", "sensor_msgs::msg::dds_::JointState_"),
            Some(("/icub/joint_states".into(), "sensor_msgs/msg/JointState".into()))
        );
        assert_eq!(ros_topic_of("rq/x/get_parametersRequest", "a::srv::dds_::B_"), None);
        assert_eq!(ros_topic_of("ros_discovery_info", "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_"), None);
    }

    #[test]
    fn selection() {
        let o = RecordOptions {
            topics: vec!["/a".into()],
            regex: Some(Regex::new("^/cam/").unwrap()),
            ..Default::default()
        };
        assert!(o.wants("/a") && o.wants("/cam/left") && !o.wants("/b"));
        let all = RecordOptions { all: true, ..Default::default() };
        assert!(all.wants("/b") && !all.wants("/rosout"));
    }
}
