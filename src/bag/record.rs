//! `cds_reach bag record`: subscribes to live topics as raw CDR and writes them to a bag.
//!
//! Topics are chosen by exact name or regular expression and picked up once a publisher
//! of theirs is discovered (a node that starts later is recorded from then on). Each
//! reader's QoS is adapted to the publishers it finds, as `ros2 bag record` does
//! ([`ReaderQos::adapted_to`]): a latched topic (reliable, transient local, such as
//! `/planner/segment`) is read reliable and transient local, so its last sample reaches
//! the bag even when it was published before the recorder matched. Receive time is the
//! log time. Messages go through a channel to one writer thread, so the DDS side never
//! waits on the disk; the bytes waiting there are bounded ([`MAX_QUEUED_BYTES`]): beyond
//! it a message is dropped and counted (the disk fell behind), and the count per topic is
//! logged and kept in the bag's metadata (`custom_data`, `cds_reach.dropped:<topic>`).
//! A topic that cannot be recorded (its message definition not found, a reader refused)
//! is skipped and named in the log and in the metadata (`cds_reach.skipped:<topic>`); the
//! rest of the recording goes on.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use futures::StreamExt;
use regex::Regex;
use ros2_client::Context;
use rustdds::policy::{Durability, History, Reliability};
use rustdds::{QosPolicyBuilder, TopicKind};

use super::error::BagError;
use super::metadata::{qos_entry, BagMetadata};
use super::writer::{BagWriter, ChunkCompression};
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
    /// How the bag's chunks are compressed.
    pub compression: ChunkCompression,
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

/// One received message on its way to the writer.
struct Received {
    topic: String,
    time_ns: u64,
    raw: RawCdr,
}

/// Most bytes of received messages waiting for the writer (about 1100 camera images).
pub const MAX_QUEUED_BYTES: usize = 256 << 20;

/// The bytes waiting for the writer, shared by every reader task: a message is admitted
/// while they stay within the budget.
#[derive(Debug, Clone)]
struct QueueBudget {
    queued: Arc<AtomicUsize>,
    budget: usize,
}

impl QueueBudget {
    fn new(budget: usize) -> Self {
        QueueBudget { queued: Arc::new(AtomicUsize::new(0)), budget }
    }

    /// Whether a message of `len` bytes may wait (then it counts until [`Self::release`]).
    fn admit(&self, len: usize) -> bool {
        let before = self.queued.fetch_add(len, Ordering::AcqRel);
        if before.saturating_add(len) > self.budget {
            self.queued.fetch_sub(len, Ordering::AcqRel);
            return false;
        }
        true
    }

    /// A message of `len` bytes left the queue.
    fn release(&self, len: usize) {
        self.queued.fetch_sub(len, Ordering::AcqRel);
    }
}

/// Why a topic is not recorded.
#[derive(Debug, thiserror::Error)]
enum NotRecorded {
    #[error(transparent)]
    Bag(#[from] BagError),
    #[error("DDS: {0}")]
    Dds(#[from] rustdds::dds::CreateError),
}

/// Subscribes to the DDS topic `(dds_name, dds_type)` for the bag: its ROS type is resolved
/// and added to the writer first, so that a topic that cannot be written gets no reader (one
/// whose reader is refused stays in the bag with no messages).
fn subscribe(
    participant: &rustdds::DomainParticipant,
    subscriber: &rustdds::Subscriber,
    writer: &mut BagWriter,
    (dds_name, dds_type): (&str, &str),
    (topic, ros_type): (&str, &str),
    qos: ReaderQos,
) -> Result<rustdds::no_key::SimpleDataReader<RawCdr, RawCdrAdapter>, NotRecorded> {
    writer.add_topic(topic, ros_type, qos_entry(qos.reliable, qos.transient_local, READER_DEPTH as u32))?;
    let reader_qos = qos.policies();
    let dds_topic =
        participant.create_topic(dds_name.to_string(), dds_type.to_string(), &reader_qos, TopicKind::NoKey)?;
    Ok(subscriber.create_simple_datareader_no_key::<RawCdr, RawCdrAdapter>(&dds_topic, Some(reader_qos))?)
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
    let mut writer = BagWriter::create_compressed(folder, options.compression)?;
    let (tx, rx) = crossbeam_channel::unbounded::<Received>();
    let budget = QueueBudget::new(MAX_QUEUED_BYTES);
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .enable_all()
        .build()
        .map_err(|e| BagError::Dds(e.to_string()))?;
    let participant = context.domain_participant();
    let subscriber =
        participant.create_subscriber(&QosPolicyBuilder::new().build()).map_err(|e| BagError::Dds(e.to_string()))?;

    let started = Instant::now();
    // topics looked at (recorded or skipped), messages dropped per topic, topics skipped
    let mut subscribed = BTreeSet::new();
    let mut dropped: BTreeMap<String, Arc<AtomicU64>> = BTreeMap::new();
    let mut skipped: BTreeMap<String, String> = BTreeMap::new();
    let mut last_discovery = None::<Instant>;
    let mut last_progress = Instant::now();
    let write = |writer: &mut BagWriter, m: Received| {
        budget.release(m.raw.0.len());
        writer.write(&m.topic, m.time_ns, &m.raw.0)
    };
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
                subscribed.insert(topic.clone());
                let reader = match subscribe(
                    &participant,
                    &subscriber,
                    &mut writer,
                    (&t.name, &t.type_name),
                    (&topic, &ros_type),
                    qos,
                ) {
                    Ok(r) => r,
                    Err(reason) => {
                        tracing::warn!("not recording {topic} [{ros_type}]: {reason}");
                        skipped.insert(topic, reason.to_string());
                        continue;
                    }
                };
                tracing::info!("recording {topic} [{ros_type}] {qos:?}");
                let lost = Arc::new(AtomicU64::new(0));
                dropped.insert(topic.clone(), lost.clone());
                let (tx, budget) = (tx.clone(), budget.clone());
                runtime.spawn(async move {
                    let stream = reader.as_async_stream();
                    futures::pin_mut!(stream);
                    while let Some(sample) = stream.next().await {
                        if let Ok(change) = sample {
                            let time_ns = Time::now().to_nanos() as u64;
                            let raw = change.into_value();
                            if !budget.admit(raw.0.len()) {
                                lost.fetch_add(1, Ordering::Relaxed);
                                continue;
                            }
                            if tx.send(Received { topic: topic.clone(), time_ns, raw }).is_err() {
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
        while let Ok(m) = rx.recv_deadline(drain_until) {
            write(&mut writer, m)?;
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
    while let Ok(m) = rx.try_recv() {
        if options.max_messages.is_none_or(|max| writer.message_count() < max) {
            write(&mut writer, m)?;
        }
    }
    for (topic, lost) in &dropped {
        let n = lost.load(Ordering::Relaxed);
        if n > 0 {
            tracing::warn!("{topic}: {n} messages dropped (the writer fell behind; {MAX_QUEUED_BYTES} bytes waiting)");
            writer.set_custom_data(&format!("cds_reach.dropped:{topic}"), &n.to_string());
        }
    }
    for (topic, reason) in &skipped {
        writer.set_custom_data(&format!("cds_reach.skipped:{topic}"), reason);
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
    fn the_queue_admits_messages_within_its_byte_budget() {
        let budget = QueueBudget::new(1000);
        assert!(budget.admit(600));
        assert!(!budget.admit(600), "1200 bytes would wait");
        assert!(budget.admit(400), "the refused message does not count");
        budget.release(600);
        assert!(budget.admit(500));
        assert_eq!(budget.queued.load(Ordering::Relaxed), 900);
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
