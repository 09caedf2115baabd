//! `cds_reach bag play`: republishes a bag's messages with their recorded timing.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use ros2_client::Context;
use rustdds::no_key::DataWriter;
use rustdds::policy::{Durability, History, Reliability};
use rustdds::{QosPolicyBuilder, TopicKind};

use super::error::BagError;
use super::reader::BagReader;
use crate::msgs::builtin_interfaces::Time;
use crate::msgs::msg_def::split_type_name;
use crate::msgs::rosgraph_msgs::Clock;
use crate::ros::raw::{to_raw, RawCdr, RawCdrAdapter};
use crate::ros::shutdown::ShutdownFlag;

/// How to play.
#[derive(Debug, Clone)]
pub struct PlayOptions {
    /// Speed factor: 2.0 plays twice as fast.
    pub rate: f64,
    /// Publish `/clock` with the bag's time (at least every `1/clock_hz`).
    pub clock_hz: Option<f64>,
    /// Wait this long after creating the writers, so subscribers can match.
    pub discovery_wait: Duration,
    /// Reliable writers (default: as recorded, best effort).
    pub reliable: bool,
}

impl Default for PlayOptions {
    fn default() -> Self {
        PlayOptions { rate: 1.0, clock_hz: None, discovery_wait: Duration::from_secs(1), reliable: true }
    }
}

/// Plays the whole bag once; returns the number of messages published.
pub fn play(
    context: &Context,
    reader: &BagReader,
    options: &PlayOptions,
    shutdown: &ShutdownFlag,
) -> Result<u64, BagError> {
    if !(options.rate.is_finite() && options.rate > 0.0) {
        return Err(BagError::Dds(format!("rate must be > 0, got {}", options.rate)));
    }
    let mut stream = reader.stream()?;
    let Some(first) = stream.next().transpose()? else {
        return Ok(0);
    };
    let bag_start = first.log_time_ns;
    let participant = context.domain_participant();
    let publisher =
        participant.create_publisher(&QosPolicyBuilder::new().build()).map_err(|e| BagError::Dds(e.to_string()))?;
    let qos = QosPolicyBuilder::new()
        .reliability(if options.reliable {
            Reliability::Reliable { max_blocking_time: rustdds::Duration::from_millis(100) }
        } else {
            Reliability::BestEffort
        })
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 100 })
        .build();
    let mut writers: BTreeMap<String, DataWriter<RawCdr, RawCdrAdapter>> = BTreeMap::new();
    for t in &reader.metadata.topics_with_message_count {
        let name = &t.topic_metadata.name;
        let (pkg, ty) = split_type_name(&t.topic_metadata.type_name)?;
        let dds_topic = participant
            .create_topic(format!("rt{name}"), format!("{pkg}::msg::dds_::{ty}_"), &qos, TopicKind::NoKey)
            .map_err(|e| BagError::Dds(e.to_string()))?;
        let w = publisher
            .create_datawriter_no_key::<RawCdr, RawCdrAdapter>(&dds_topic, Some(qos.clone()))
            .map_err(|e| BagError::Dds(e.to_string()))?;
        writers.insert(name.clone(), w);
    }
    let clock_writer = match options.clock_hz {
        Some(_) => {
            let clock_qos = QosPolicyBuilder::new()
                .reliability(Reliability::BestEffort)
                .history(History::KeepLast { depth: 1 })
                .build();
            let t = participant
                .create_topic(
                    "rt/clock".into(),
                    "rosgraph_msgs::msg::dds_::Clock_".into(),
                    &clock_qos,
                    TopicKind::NoKey,
                )
                .map_err(|e| BagError::Dds(e.to_string()))?;
            Some(
                publisher
                    .create_datawriter_no_key::<RawCdr, RawCdrAdapter>(&t, Some(clock_qos))
                    .map_err(|e| BagError::Dds(e.to_string()))?,
            )
        }
        None => None,
    };
    std::thread::sleep(options.discovery_wait);

    let wall_start = Instant::now();
    let clock_period_ns = options.clock_hz.map(|hz| (1e9 / hz.max(1e-3)) as u64);
    let mut last_clock_ns: Option<u64> = None;
    let mut published = 0;
    let publish_clock = |t_ns: u64, last: &mut Option<u64>| {
        if let (Some(w), Some(period)) = (&clock_writer, clock_period_ns) {
            if last.is_none_or(|l| t_ns >= l.saturating_add(period)) {
                *last = Some(t_ns);
                if let Ok(raw) = to_raw(&Clock { clock: Time::from_nanos(t_ns as i64) }) {
                    let _ = w.write(raw, None);
                }
            }
        }
    };
    for m in std::iter::once(Ok(first)).chain(stream) {
        let m = m?;
        if shutdown.requested() {
            break;
        }
        let offset = Duration::from_nanos((m.log_time_ns.saturating_sub(bag_start) as f64 / options.rate) as u64);
        // Sleep in slices so that /clock keeps ticking and a shutdown is heard between sparse
        // messages.
        loop {
            let elapsed = wall_start.elapsed();
            if elapsed >= offset || shutdown.requested() {
                break;
            }
            let bag_now = bag_start.saturating_add((elapsed.as_nanos() as f64 * options.rate) as u64);
            publish_clock(bag_now, &mut last_clock_ns);
            std::thread::sleep((offset - elapsed).min(Duration::from_millis(5)));
        }
        if shutdown.requested() {
            break;
        }
        publish_clock(m.log_time_ns, &mut last_clock_ns);
        if let Some(w) = writers.get(&m.topic) {
            match w.write(RawCdr(m.data), None) {
                Ok(()) => published += 1,
                Err(e) => tracing::warn!("{}: not published: {e:?}", m.topic),
            }
        }
    }
    // Let reliable writers deliver before they are dropped.
    for w in writers.values() {
        let _ = w.wait_for_acknowledgments(Duration::from_secs(2));
    }
    Ok(published)
}
