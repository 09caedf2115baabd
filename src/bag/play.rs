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
    /// Each topic's recorded reliability, or one for every topic.
    pub reliability: PlayReliability,
    /// Only these recorded topics (`None`: all).
    pub topics: Option<Vec<String>>,
    /// Play again from the start until shut down.
    pub loop_playback: bool,
    /// Recorded topic → published topic.
    pub remaps: Vec<(String, String)>,
}

impl Default for PlayOptions {
    fn default() -> Self {
        PlayOptions {
            rate: 1.0,
            clock_hz: None,
            discovery_wait: Duration::from_secs(1),
            reliability: PlayReliability::AsRecorded,
            topics: None,
            loop_playback: false,
            remaps: Vec::new(),
        }
    }
}

/// The reliability of the player's writers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlayReliability {
    /// As each topic was recorded (a best-effort topic matches no reliable subscriber, as in rosbag2).
    AsRecorded,
    BestEffort,
    /// Reliable everywhere: reaches reliable and best-effort subscribers alike.
    Reliable,
}

/// `from:=to`, both absolute topic names.
pub fn parse_remap(text: &str) -> Result<(String, String), BagError> {
    let bad = |why: &str| BagError::Options(format!("remap `{text}`: {why}"));
    let (from, to) = text.split_once(":=").ok_or_else(|| bad("expected /from:=/to"))?;
    for name in [from, to] {
        if !name.starts_with('/') {
            return Err(bad(&format!("`{name}` is not an absolute topic name")));
        }
        ros2_client::Name::parse(name).map_err(|e| bad(&format!("`{name}` is not a valid topic name: {e}")))?;
    }
    Ok((from.to_string(), to.to_string()))
}

/// The QoS a topic was recorded with, as a player offers it again: reliable if a recorded
/// publisher was, transient local (latched) if one was, the largest depth (≥ 1). A topic
/// without profiles is offered reliable and volatile, depth 100.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RecordedQos {
    pub reliable: bool,
    pub transient_local: bool,
    pub depth: i32,
}

impl RecordedQos {
    /// From `offered_qos_profiles` (version 9: a list; version 8: the list as YAML text;
    /// enum values as names or as rmw's numbers).
    pub fn from_profiles(profiles: &serde_yaml::Value) -> Self {
        let parsed;
        let list = match profiles {
            serde_yaml::Value::String(text) => {
                parsed = serde_yaml::from_str::<serde_yaml::Value>(text).unwrap_or(serde_yaml::Value::Null);
                &parsed
            }
            other => other,
        };
        let Some(list) = list.as_sequence().filter(|l| !l.is_empty()) else {
            return RecordedQos { reliable: true, transient_local: false, depth: 100 };
        };
        let is = |p: &serde_yaml::Value, key: &str, name: &str, number: u64| match &p[key] {
            serde_yaml::Value::String(s) => s == name,
            serde_yaml::Value::Number(n) => n.as_u64() == Some(number),
            _ => false,
        };
        RecordedQos {
            reliable: list.iter().any(|p| is(p, "reliability", "reliable", 1)),
            transient_local: list.iter().any(|p| is(p, "durability", "transient_local", 1)),
            depth: list.iter().filter_map(|p| p["depth"].as_u64()).max().unwrap_or(1).clamp(1, 10_000) as i32,
        }
    }

    fn policies(self, reliability: PlayReliability) -> rustdds::QosPolicies {
        let reliable = match reliability {
            PlayReliability::AsRecorded => self.reliable,
            PlayReliability::BestEffort => false,
            PlayReliability::Reliable => true,
        };
        QosPolicyBuilder::new()
            .reliability(if reliable {
                Reliability::Reliable { max_blocking_time: rustdds::Duration::from_millis(100) }
            } else {
                Reliability::BestEffort
            })
            .durability(if self.transient_local { Durability::TransientLocal } else { Durability::Volatile })
            .history(History::KeepLast { depth: self.depth })
            .build()
    }
}

/// Plays the bag (once, or until shut down with `loop_playback`); returns the number of
/// messages published. Each topic is offered with the QoS it was recorded with, so a latched
/// topic (`/planner/segment`) is latched again: a subscriber that joins later still gets it.
pub fn play(
    context: &Context,
    reader: &BagReader,
    options: &PlayOptions,
    shutdown: &ShutdownFlag,
) -> Result<u64, BagError> {
    if !(options.rate.is_finite() && options.rate > 0.0) {
        return Err(BagError::Options(format!("rate must be > 0, got {}", options.rate)));
    }
    let recorded: Vec<&str> =
        reader.metadata.topics_with_message_count.iter().map(|t| t.topic_metadata.name.as_str()).collect();
    for name in options.topics.iter().flatten().chain(options.remaps.iter().map(|(from, _)| from)) {
        if !recorded.contains(&name.as_str()) {
            return Err(BagError::Options(format!("{name} is not in the bag (it has {})", recorded.join(", "))));
        }
    }
    let participant = context.domain_participant();
    let publisher =
        participant.create_publisher(&QosPolicyBuilder::new().build()).map_err(|e| BagError::Dds(e.to_string()))?;
    let mut writers: BTreeMap<String, DataWriter<RawCdr, RawCdrAdapter>> = BTreeMap::new();
    for t in &reader.metadata.topics_with_message_count {
        let name = &t.topic_metadata.name;
        if options.topics.as_ref().is_some_and(|only| !only.contains(name)) {
            continue;
        }
        let published = options.remaps.iter().find(|(from, _)| from == name).map_or(name, |(_, to)| to);
        let (pkg, ty) = split_type_name(&t.topic_metadata.type_name)?;
        let qos = RecordedQos::from_profiles(&t.topic_metadata.offered_qos_profiles).policies(options.reliability);
        let dds_topic = participant
            .create_topic(format!("rt{published}"), format!("{pkg}::msg::dds_::{ty}_"), &qos, TopicKind::NoKey)
            .map_err(|e| BagError::Dds(e.to_string()))?;
        let w = publisher
            .create_datawriter_no_key::<RawCdr, RawCdrAdapter>(&dds_topic, Some(qos))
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
    let clock = ClockOut { writer: clock_writer, period_ns: options.clock_hz.map(|hz| (1e9 / hz.max(1e-3)) as u64) };
    let mut published = 0;
    loop {
        let pass = play_once(reader, &writers, &clock, options.rate, shutdown)?;
        published += pass;
        if !options.loop_playback || shutdown.requested() || pass == 0 {
            break;
        }
    }
    // Let reliable writers deliver before they are dropped.
    for w in writers.values() {
        let _ = w.wait_for_acknowledgments(Duration::from_secs(2));
    }
    Ok(published)
}

/// `/clock` with the bag's time, at least every `period_ns` of it.
struct ClockOut {
    writer: Option<DataWriter<RawCdr, RawCdrAdapter>>,
    period_ns: Option<u64>,
}

impl ClockOut {
    /// Publishes `t_ns` if a period has passed since `last` (or time went back: a new pass).
    fn tick(&self, t_ns: u64, last: &mut Option<u64>) {
        if let (Some(w), Some(period)) = (&self.writer, self.period_ns) {
            if last.is_none_or(|l| t_ns >= l.saturating_add(period) || t_ns < l) {
                *last = Some(t_ns);
                if let Ok(raw) = to_raw(&Clock { clock: Time::from_nanos(t_ns as i64) }) {
                    let _ = w.write(raw, None);
                }
            }
        }
    }
}

/// One pass through the bag with its recorded timing (divided by `rate`); the messages of
/// topics without a writer are skipped.
fn play_once(
    reader: &BagReader,
    writers: &BTreeMap<String, DataWriter<RawCdr, RawCdrAdapter>>,
    clock: &ClockOut,
    rate: f64,
    shutdown: &ShutdownFlag,
) -> Result<u64, BagError> {
    let mut stream = reader.stream()?;
    let Some(first) = stream.next().transpose()? else {
        return Ok(0);
    };
    let bag_start = first.log_time_ns;
    let wall_start = Instant::now();
    let mut last_clock_ns: Option<u64> = None;
    let mut published = 0;
    for m in std::iter::once(Ok(first)).chain(stream) {
        let m = m?;
        if shutdown.requested() {
            break;
        }
        let Some(w) = writers.get(&m.topic) else {
            continue;
        };
        let offset = Duration::from_nanos((m.log_time_ns.saturating_sub(bag_start) as f64 / rate) as u64);
        // Sleep in slices so that /clock keeps ticking and a shutdown is heard between sparse
        // messages.
        loop {
            let elapsed = wall_start.elapsed();
            if elapsed >= offset || shutdown.requested() {
                break;
            }
            let bag_now = bag_start.saturating_add((elapsed.as_nanos() as f64 * rate) as u64);
            clock.tick(bag_now, &mut last_clock_ns);
            std::thread::sleep((offset - elapsed).min(Duration::from_millis(5)));
        }
        if shutdown.requested() {
            break;
        }
        clock.tick(m.log_time_ns, &mut last_clock_ns);
        match w.write(RawCdr(m.data), None) {
            Ok(()) => published += 1,
            Err(e) => tracing::warn!("{}: not published: {e:?}", m.topic),
        }
    }
    Ok(published)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bag::metadata::qos_entry;

    #[test]
    fn a_latched_topic_is_offered_latched_again_and_a_sensor_topic_best_effort() {
        let latched = RecordedQos::from_profiles(&serde_yaml::Value::Sequence(vec![qos_entry(true, true, 1)]));
        assert_eq!(latched, RecordedQos { reliable: true, transient_local: true, depth: 1 });
        let sensor = RecordedQos::from_profiles(&serde_yaml::Value::Sequence(vec![qos_entry(false, false, 5)]));
        assert_eq!(sensor, RecordedQos { reliable: false, transient_local: false, depth: 5 });
        // version 8: the list as text, rmw's numbers (1 = reliable / transient local)
        let v8 = serde_yaml::Value::String("- {history: 3, depth: 0, reliability: 1, durability: 1}\n".into());
        assert_eq!(RecordedQos::from_profiles(&v8), RecordedQos { reliable: true, transient_local: true, depth: 1 });
        let none = RecordedQos::from_profiles(&serde_yaml::Value::Null);
        assert!(none.reliable && !none.transient_local);
    }

    #[test]
    fn a_remap_names_two_absolute_topics() {
        assert_eq!(parse_remap("/a/b:=/c").unwrap(), ("/a/b".to_string(), "/c".to_string()));
        for bad in ["/a", "a:=/b", "/a:=b", "/a:=/b c", "/a:=/1b"] {
            assert!(parse_remap(bad).is_err(), "{bad} was taken");
        }
    }
}
