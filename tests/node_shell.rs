//! The node shell against real DDS: a message of
//! the wrong type on a topic is logged once and skipped while good ones keep coming;
//! a malformed parameter file stops a command with the file named, without a panic.

mod common;

use std::process::Command;
use std::time::{Duration, Instant};

use cds_reach::msgs::sensor_msgs::JointState;
use cds_reach::ros::raw::{RawCdr, RawCdrAdapter};
use cds_reach::ros::{NodeShell, QosPreset};
use rustdds::policy::{Durability, History, Reliability};
use rustdds::{QosPolicyBuilder, TopicKind};

#[test]
fn wrong_type_messages_are_skipped_and_counted() {
    let domain = 42;
    let mut shell = NodeShell::start_on_domain(domain, "careful", vec![], Vec::<String>::new()).expect("node");
    let mut inbox = shell.inbox::<JointState>("/shelltest/js", QosPreset::Command).expect("inbox");
    let good = shell.publisher::<JointState>("/shelltest/js", QosPreset::Command).expect("pub");
    // A second participant that writes raw bytes under the JointState type.
    let ctx = cds_reach::ros::domain::context_on(domain).expect("context");
    let dp = ctx.domain_participant();
    let qos = QosPolicyBuilder::new()
        .reliability(Reliability::Reliable { max_blocking_time: rustdds::Duration::from_millis(100) })
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 10 })
        .build();
    let topic = dp
        .create_topic("rt/shelltest/js".into(), "sensor_msgs::msg::dds_::JointState_".into(), &qos, TopicKind::NoKey)
        .expect("topic");
    let bad = dp
        .create_publisher(&qos)
        .expect("publisher")
        .create_datawriter_no_key::<RawCdr, RawCdrAdapter>(&topic, Some(qos.clone()))
        .expect("writer");
    let start = Instant::now();
    let mut got = 0;
    while start.elapsed() < Duration::from_secs(15) && (got < 5 || inbox.rejected() < 2) {
        let _ = bad.write(RawCdr(vec![0, 1, 0, 0, 0xff, 0xff, 0xff, 0x7f]), None);
        let _ = good.publish(JointState { name: vec!["r_elbow".into()], position: vec![0.5], ..Default::default() });
        got += inbox.drain(|m, _| assert_eq!(m.name, vec!["r_elbow".to_string()]));
        std::thread::sleep(Duration::from_millis(50));
    }
    assert!(got >= 5, "good messages received: {got}");
    assert!(inbox.rejected() >= 2, "bad messages rejected: {}", inbox.rejected());
}

#[test]
fn malformed_parameter_file_names_the_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let bad = dir.path().join("broken_params.yaml");
    std::fs::write(&bad, "recorder:\n  ros__parameters: [unclosed\n").expect("write");
    let out = Command::new(env!("CARGO_BIN_EXE_cds_reach"))
        .args(["bag", "record", "/x", "-o"])
        .arg(dir.path().join("bag"))
        .args(["--duration", "1", "--", "--ros-args", "--params-file"])
        .arg(&bad)
        .env("ROS_DOMAIN_ID", "43")
        .output()
        .expect("run");
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("broken_params.yaml"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!dir.path().join("bag").exists(), "no bag is made when the node cannot start");
}

/// A malformed hand-configurations file (issue 10's bad input) stops `forward_planner` at its
/// start with the file and the field named, without a panic.
#[test]
fn forward_planner_refuses_a_malformed_hand_configurations_file_naming_it() {
    let dir = tempfile::tempdir().expect("tempdir");
    let bad = dir.path().join("hands_bad.yaml");
    let committed = std::fs::read_to_string(cds_reach::paths::resolve("config/models/hand_configurations.yaml"))
        .expect("config/models/hand_configurations.yaml");
    // the grasp's first angle NaN
    let at = committed.find("grasp:\n- ").expect("a grasp list") + "grasp:\n- ".len();
    let end = at + committed[at..].find('\n').expect("a line");
    std::fs::write(&bad, format!("{}.nan{}", &committed[..at], &committed[end..])).expect("write");
    let out = Command::new(env!("CARGO_BIN_EXE_forward_planner"))
        .args(["--ros-args", "-p"])
        .arg(format!("hand_configurations:={}", bad.display()))
        .env("ROS_DOMAIN_ID", "44")
        .output()
        .expect("run");
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("hands_bad.yaml") && stderr.contains("grasp: 0"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// How `cds_reach demo` picks its domain (issue 28: two demos on one LAN judged each other's
/// robots on domain 0): a domain with a node on it is not quiet, one without is.
#[test]
fn a_domain_with_a_node_on_it_is_not_quiet_and_an_empty_one_is() {
    let (busy, empty) = (78, 79);
    let _shell = NodeShell::start_on_domain(busy, "occupant", vec![], Vec::<String>::new()).expect("node");
    let listen = Duration::from_millis(1500);
    assert!(!cds_reach::ros::domain::is_quiet(busy, listen).expect("probe"), "a node is on {busy}");
    assert!(cds_reach::ros::domain::is_quiet(empty, listen).expect("probe"), "nobody is on {empty}");
    let first = cds_reach::ros::domain::first_quiet([busy, empty], listen).expect("probe");
    assert_eq!(first, Some(empty));
}
