//! Logs reach /rosout, where a real rclpy subscriber reads them. Alone in its test
//! binary: the log sink is per process (one node per process, as the nodes run).

mod common;

use std::time::{Duration, Instant};

use cds_reach::msgs::rcl_interfaces::Log;
use cds_reach::ros::{NodeShell, QosPreset};
use common::Peer;

/// Records reach a real rclpy subscriber with rcl's /rosout QoS, and, as from an rcl node,
/// a subscriber that joins late still gets the records logged before it (transient local,
/// keep last 1000), and records that several threads log at once all arrive.
#[test]
fn logs_of_every_thread_reach_rosout_and_a_late_joiner_gets_the_earlier_records() {
    let domain = 41;
    let mut shell = NodeShell::start_on_domain(domain, "talkative", vec![], Vec::<String>::new()).expect("node");
    const EARLY: usize = 30;
    for i in 0..EARLY {
        tracing::info!("early record {i}");
    }
    let peer =
        Peer::spawn(domain, &["listen", "/rosout", "rcl_interfaces/msg/Log", "--duration", "6", "--qos", "rosout"]);
    peer.wait_ready(Duration::from_secs(30));
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(4) {
        tracing::info!("hello rosout {}", start.elapsed().as_millis());
        std::thread::sleep(Duration::from_millis(200));
    }
    let r = peer.result(Duration::from_secs(30));
    let texts: Vec<&str> = r["texts"].as_array().expect("texts").iter().filter_map(|t| t.as_str()).collect();
    assert!(texts.iter().any(|t| t.starts_with("hello rosout")), "{r}");
    for i in 0..EARLY {
        let early = format!("early record {i}");
        assert!(texts.iter().any(|t| *t == early), "`{early}` logged before the subscriber joined is missing: {r}");
    }

    // A burst of records logged within microseconds by four threads at once, read
    // between two takes by a Rust subscriber: every record arrives (before, a record
    // logged while another thread published one was dropped).
    let mut log_in = shell.inbox::<Log>("/rosout", QosPreset::Rosout).expect("sub");
    // Wait until this subscription hears the node's own records.
    let start = Instant::now();
    let mut heard = false;
    while start.elapsed() < Duration::from_secs(20) && !heard {
        tracing::info!("are you there");
        std::thread::sleep(Duration::from_millis(100));
        log_in.drain(|m, _| heard |= m.msg == "are you there");
    }
    assert!(heard, "the node's /rosout was never heard");
    const THREADS: usize = 4;
    const PER_THREAD: usize = 25;
    let barrier = std::sync::Barrier::new(THREADS);
    std::thread::scope(|scope| {
        for t in 0..THREADS {
            let barrier = &barrier;
            scope.spawn(move || {
                barrier.wait();
                for i in 0..PER_THREAD {
                    tracing::warn!("burst record {t}.{i}");
                }
            });
        }
    });
    std::thread::sleep(Duration::from_millis(1000));
    let mut got = Vec::new();
    log_in.drain(|m, _| got.push(m.msg));
    let burst: Vec<&String> = got.iter().filter(|t| t.starts_with("burst record")).collect();
    assert_eq!(burst.len(), THREADS * PER_THREAD, "{got:#?}");
}
