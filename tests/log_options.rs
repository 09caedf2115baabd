//! The logging arguments of rcl, on a node process (issue 29, item 6): the console prints
//! rcutils' format `[LEVEL] [seconds.nanoseconds] [node]: message`; `--disable-rosout-logs`
//! keeps records off `/rosout` (a real rclpy subscriber hears none, where it hears them
//! without the flag); `--log-level <node>:=warn` silences the node's INFO records, under its
//! remapped name too; `--disable-stdout-logs` leaves the console empty.

mod common;

use std::process::{Command, Stdio};
use std::time::Duration;

use common::Peer;

/// Runs `icub_sim` for `seconds` of sim time with `ros_args`; its console output.
fn sim_console(domain: u16, seconds: &str, ros_args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_icub_sim"))
        .args(["--ros-args", "-p", "cameras:=false", "-p", &format!("max_duration:={seconds}")])
        .args(ros_args)
        .env("ROS_DOMAIN_ID", domain.to_string())
        .env_remove("RUST_LOG")
        .stdout(Stdio::null())
        .output()
        .expect("icub_sim");
    assert!(out.status.success(), "icub_sim {ros_args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// What an rclpy `/rosout` subscriber heard while `icub_sim` ran with `ros_args`.
fn rosout_texts(domain: u16, ros_args: &[&str]) -> (Vec<String>, String) {
    let peer =
        Peer::spawn(domain, &["listen", "/rosout", "rcl_interfaces/msg/Log", "--duration", "7", "--qos", "rosout"]);
    peer.wait_ready(Duration::from_secs(30));
    let console = sim_console(domain, "4.0", ros_args);
    let r = peer.result(Duration::from_secs(30));
    let texts = r["texts"].as_array().expect("texts").iter().filter_map(|t| t.as_str().map(str::to_string)).collect();
    (texts, console)
}

#[test]
fn rcl_logging_arguments_reach_the_console_and_rosout_as_rcl_nodes_honour_them() {
    let domain = 27;
    let loaded = |texts: &[String]| texts.iter().any(|t| t.starts_with("scene default loaded"));
    let (texts, console) = rosout_texts(domain, &[]);
    assert!(loaded(&texts), "without the flag, /rosout carries the node's records: {texts:?}");
    let format = regex::Regex::new(r"^\[(DEBUG|INFO|WARN|ERROR)\] \[\d+\.\d{9}\] \[icub_sim\]: \S").unwrap();
    let lines: Vec<&str> = console.lines().collect();
    assert!(lines.iter().any(|l| l.contains("scene default loaded")), "{console}");
    assert!(lines.iter().all(|l| format.is_match(l)), "not rcutils' format:\n{console}");

    let (texts, _) = rosout_texts(domain, &["--disable-rosout-logs"]);
    assert!(!loaded(&texts), "--disable-rosout-logs, yet /rosout carried {texts:?}");

    let quiet = sim_console(domain, "0.5", &["-r", "__node:=renamed_sim", "--log-level", "renamed_sim:=warn"]);
    assert!(!quiet.contains("[INFO]"), "--log-level renamed_sim:=warn, yet:\n{quiet}");
    let loud = sim_console(domain, "0.5", &["-r", "__node:=renamed_sim"]);
    assert!(loud.lines().any(|l| l.starts_with("[INFO]") && l.contains("[renamed_sim]")), "{loud}");
    let silent = sim_console(domain, "0.5", &["--disable-stdout-logs"]);
    assert!(silent.trim().is_empty(), "--disable-stdout-logs, yet:\n{silent}");
}
