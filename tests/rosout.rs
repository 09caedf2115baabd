//! Logs reach /rosout, where a real rclpy subscriber reads them. Alone in its test
//! binary: the log sink is per process (one node per process, as the nodes run).

mod common;

use std::time::{Duration, Instant};

use cds_reach::ros::NodeShell;
use common::Peer;

#[test]
fn logs_reach_rosout() {
    let domain = 41;
    let _shell = NodeShell::start_on_domain(domain, "talkative", vec![], Vec::<String>::new()).expect("node");
    let peer =
        Peer::spawn(domain, &["listen", "/rosout", "rcl_interfaces/msg/Log", "--duration", "6", "--qos", "latched"]);
    peer.wait_ready(Duration::from_secs(30));
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(4) {
        tracing::info!("hello rosout {}", start.elapsed().as_millis());
        std::thread::sleep(Duration::from_millis(200));
    }
    let r = peer.result(Duration::from_secs(30));
    let texts: Vec<&str> = r["texts"].as_array().expect("texts").iter().filter_map(|t| t.as_str()).collect();
    assert!(texts.iter().any(|t| t.starts_with("hello rosout")), "{r}");
}
