//! Helpers for tests that run a real rclpy peer in its own process.
//!
//! Each test that opens DDS uses its own ROS_DOMAIN_ID, listed here so that two
//! never share one: interop_rclpy 21–23, bag_rosbag2 31–37, node_shell 42–43, rosout 41,
//! icub_sim_node 62–66, vision_node 71–74, closed_loop 91–97 and 100–143.
#![allow(dead_code)]

use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Waits for `child` to end, for at most `timeout` (then kills it and returns None).
pub fn wait_for_exit(child: &mut Child, timeout: Duration) -> Option<std::process::ExitStatus> {
    let start = std::time::Instant::now();
    loop {
        if let Ok(Some(status)) = child.try_wait() {
            return Some(status);
        }
        if start.elapsed() > timeout {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// Sends SIGINT to `child` (as Ctrl-C does).
pub fn interrupt(child: &Child) {
    let status = Command::new("kill").args(["-INT", &child.id().to_string()]).status();
    assert!(status.is_ok_and(|s| s.success()), "kill -INT {}", child.id());
}

pub fn venv_python() -> PathBuf {
    let p = repo().join(".venv/bin/python");
    assert!(p.exists(), "{} missing: run launch_scripts/setup.sh", p.display());
    p
}

/// A running rclpy peer whose JSON lines are read on a thread.
pub struct Peer {
    pub child: Child,
    lines: mpsc::Receiver<serde_json::Value>,
}

impl Peer {
    /// `tests/peers/rclpy_peer.py <args>` on `domain`.
    pub fn spawn(domain: u16, args: &[&str]) -> Peer {
        Self::spawn_with_env(domain, args, &[])
    }

    /// As [`Peer::spawn`], with extra environment variables (a Fast DDS profile file).
    #[allow(dead_code)]
    pub fn spawn_with_env(domain: u16, args: &[&str], env: &[(&str, &std::path::Path)]) -> Peer {
        let mut child = Command::new(venv_python())
            .arg(repo().join("tests/peers/rclpy_peer.py"))
            .args(args)
            .envs(env.iter().map(|(k, v)| (*k, *v)))
            .env("ROS_DOMAIN_ID", domain.to_string())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("start the rclpy peer");
        let stdout = child.stdout.take().expect("peer stdout");
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                if let Ok(v) = serde_json::from_str::<serde_json::Value>(&line) {
                    if tx.send(v).is_err() {
                        break;
                    }
                }
            }
        });
        Peer { child, lines: rx }
    }

    /// An rclpy talker of 320×240 rgb8 images on `topic`, RELIABLE, 30 Hz for 8 s after
    /// `warmup_s` seconds (the sequence number in each frame_id).
    #[allow(dead_code)]
    pub fn reliable_image_talker(domain: u16, topic: &str, warmup_s: u32) -> Peer {
        let warmup = warmup_s.to_string();
        let args = ["talk", topic, "sensor_msgs/msg/Image", "--qos", "reliable", "--rate", "30", "--duration", "8"];
        Self::spawn(domain, &[&args[..], &["--warmup", &warmup]].concat())
    }

    /// Waits for the peer's `{"ready": true}`.
    pub fn wait_ready(&self, timeout: Duration) {
        loop {
            let v = self.lines.recv_timeout(timeout).expect("the rclpy peer did not get ready");
            if v.get("ready").is_some() {
                return;
            }
        }
    }

    /// Waits for the peer's `{"result": …}` and the process's exit.
    pub fn result(mut self, timeout: Duration) -> serde_json::Value {
        loop {
            match self.lines.recv_timeout(timeout) {
                Ok(v) => {
                    if let Some(r) = v.get("result") {
                        let _ = self.child.wait();
                        return r.clone();
                    }
                }
                Err(e) => {
                    let _ = self.child.kill();
                    panic!("the rclpy peer gave no result: {e}");
                }
            }
        }
    }
}

impl Drop for Peer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A node process of ours, killed when the test ends.
pub struct NodeProcess(pub Child);

impl NodeProcess {
    /// Starts `bin` with `args` on `domain`.
    pub fn spawn(bin: &str, args: &[&str], domain: u16) -> NodeProcess {
        NodeProcess(Command::new(bin).args(args).env("ROS_DOMAIN_ID", domain.to_string()).spawn().expect("spawn node"))
    }
}

impl Drop for NodeProcess {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}
