//! `cds_reach bag record`: subscribes to live topics as raw CDR and writes them to a bag.
//!
//! Topics are chosen by exact name or regular expression and picked up once a publisher
//! of theirs is discovered (a node that starts later is recorded from then on). Each
//! reader's QoS is adapted to the publishers it finds, as `ros2 bag record` does
//! ([`ReaderQos::adapted_to`]): a latched topic (reliable, transient local, such as
//! `/planner/segment`) is read reliable and transient local, so its last sample reaches
//! the bag even when it was published before the recorder matched. Receive time is the
//! log time. Messages go through a channel to one writer thread, so the DDS side never
//! waits on the disk.

use std::collections::{BTreeMap, BTreeSet};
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

/// The reliability and durability of a reader or of a publisher's offer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReaderQos {
    pub reliable: bool,
    pub transient_local: bool,
}

impl ReaderQos {
    /// rosbag2's rule: reliable only when every publisher offers reliable, transient local
    /// only when every publisher offers transient local (else best effort / volatile, which
    /// any publisher matches). None without a publisher: nothing to adapt to yet.
    pub fn adapted_to(offers: &[ReaderQos]) -> Option<ReaderQos> {
        if offers.is_empty() {
            return None;
        }
        Some(ReaderQos {
            reliable: offers.iter().all(|o| o.reliable),
            transient_local: offers.iter().all(|o| o.transient_local),
        })
    }

    /// What a discovered publisher offers (DDS defaults for absent policies: a writer is
    /// reliable and volatile by default).
    fn offered_by(writer: &rustdds::discovery::DiscoveredWriterData) -> ReaderQos {
        let data = &writer.publication_topic_data;
        ReaderQos {
            reliable: !matches!(data.reliability, Some(Reliability::BestEffort)),
            transient_local: matches!(
                data.durability,
                Some(Durability::TransientLocal | Durability::Transient | Durability::Persistent)
            ),
        }
    }

    fn policies(self) -> rustdds::QosPolicies {
        QosPolicyBuilder::new()
            .reliability(if self.reliable {
                Reliability::Reliable { max_blocking_time: rustdds::Duration::from_millis(100) }
            } else {
                Reliability::BestEffort
            })
            .durability(if self.transient_local { Durability::TransientLocal } else { Durability::Volatile })
            .history(History::KeepLast { depth: READER_DEPTH })
            .build()
    }
}

/// The offers of the discovered publishers, by DDS topic name.
fn offers_by_topic(context: &Context) -> BTreeMap<String, Vec<ReaderQos>> {
    let mut offers: BTreeMap<String, Vec<ReaderQos>> = BTreeMap::new();
    for w in context.domain_participant().discovered_writers() {
        offers.entry(w.publication_topic_data.topic_name.clone()).or_default().push(ReaderQos::offered_by(&w));
    }
    offers
}

/// History depth of every recording reader.
const READER_DEPTH: i32 = 100;

enum Event {
    NewTopic { topic: String, ros_type: String, qos: ReaderQos },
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
            let offers = offers_by_topic(context);
            for t in context.discovered_topics() {
                let Some((topic, ros_type)) = ros_topic_of(&t.name, &t.type_name) else {
                    continue;
                };
                if !options.wants(&topic) || subscribed.contains(&topic) {
                    continue;
                }
                // a topic known only from its subscribers waits for a publisher to adapt to
                let Some(qos) = ReaderQos::adapted_to(offers.get(&t.name).map_or(&[][..], Vec::as_slice)) else {
                    continue;
                };
                let reader_qos = qos.policies();
                let dds_topic = participant
                    .create_topic(t.name.clone(), t.type_name.clone(), &reader_qos, TopicKind::NoKey)
                    .map_err(|e| BagError::Dds(e.to_string()))?;
                let reader = subscriber
                    .create_simple_datareader_no_key::<RawCdr, RawCdrAdapter>(&dds_topic, Some(reader_qos.clone()))
                    .map_err(|e| BagError::Dds(e.to_string()))?;
                subscribed.insert(topic.clone());
                let _ = tx.send(Event::NewTopic { topic: topic.clone(), ros_type, qos });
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
                Event::NewTopic { topic, ros_type, qos } => {
                    tracing::info!("recording {topic} [{ros_type}] {qos:?}");
                    writer.add_topic(
                        &topic,
                        &ros_type,
                        qos_entry(qos.reliable, qos.transient_local, READER_DEPTH as u32),
                    )?;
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
            Event::NewTopic { topic, ros_type, qos } => writer.add_topic(
                &topic,
                &ros_type,
                qos_entry(qos.reliable, qos.transient_local, READER_DEPTH as u32),
            )?,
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
    fn the_reader_adapts_to_the_publishers_offers() {
        let latched = ReaderQos { reliable: true, transient_local: true };
        let sensor = ReaderQos { reliable: false, transient_local: false };
        let command = ReaderQos { reliable: true, transient_local: false };
        assert_eq!(ReaderQos::adapted_to(&[]), None);
        assert_eq!(ReaderQos::adapted_to(&[latched]), Some(latched));
        assert_eq!(ReaderQos::adapted_to(&[latched, command]), Some(command));
        assert_eq!(ReaderQos::adapted_to(&[command, sensor]), Some(sensor));
        assert_eq!(ReaderQos::adapted_to(&[sensor]), Some(sensor));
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
