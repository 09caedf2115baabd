//! Simulator speed: real-time factor without cameras and with both eye cameras at
//! 30 Hz (ray-cast, 320×240), and the cost of one ray-cast frame, of the core in this
//! process; then of the node as users run it: the `icub_sim` binary as a process with its
//! topics published (`-p real_time_factor:=0.0 -p max_duration:=…`), wall clock from spawn
//! to exit (start-up included), three runs each.
//!
//!     cargo bench --bench sim

use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::Instant;

use cds_reach::nodes::icub_sim::adapter;
use cds_reach::sim::{IcubSim, Scene, SimConfig};
use cds_reach::types::Side;

fn main() {
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let scene = Scene::load(&repo.join("config/scenes/default.yaml")).expect("scene");
    let urdf = repo.join("urdf/icub.urdf");
    let t0 = Instant::now();
    let mut sim = IcubSim::new(&urdf, &scene, &SimConfig::default()).expect("sim");
    println!("model build (URDF -> MJCF -> compile): {:.1} ms", t0.elapsed().as_secs_f64() * 1e3);

    let sim_seconds = 10.0;
    let steps = (sim_seconds / sim.timestep()) as usize;
    let t = Instant::now();
    for _ in 0..steps {
        sim.step().expect("step");
    }
    let wall = t.elapsed().as_secs_f64();
    println!("physics only: {sim_seconds} s sim in {wall:.3} s wall = {:.1}x real time", sim_seconds / wall);

    let mut render_ns = Vec::new();
    let t = Instant::now();
    let cam_every = (1.0 / 30.0 / sim.timestep()).round() as usize;
    for i in 0..steps {
        sim.step().expect("step");
        if i % cam_every == 0 {
            for eye in Side::BOTH {
                let r = Instant::now();
                let camera = sim.intrinsics();
                let img = adapter::image(&camera, eye, sim.render(eye), 0);
                render_ns.push(r.elapsed().as_nanos() as f64);
                std::hint::black_box(img);
            }
        }
        if i % 10 == 0 {
            std::hint::black_box(adapter::joint_state(sim.joint_readings(), 0));
        }
    }
    let wall = t.elapsed().as_secs_f64();
    render_ns.sort_by(|a, b| a.total_cmp(b));
    println!(
        "physics + joint states 100 Hz + 2 cameras 30 Hz: {sim_seconds} s sim in {wall:.3} s wall = {:.2}x real time",
        sim_seconds / wall
    );
    println!(
        "ray-cast frame 320x240 (incl. image message): p50 {:.2} ms, p99 {:.2} ms over {} frames",
        render_ns[render_ns.len() / 2] * 1e-6,
        render_ns[render_ns.len() * 99 / 100] * 1e-6,
        render_ns.len()
    );

    node_speed();
}

/// The `icub_sim` node as a process: 30 s of sim time without cameras, 10 s with both.
fn node_speed() {
    let runs: [(&str, f64, &[&str]); 2] =
        [("without cameras", 30.0, &["-p", "cameras:=false"]), ("with both cameras + compressed", 10.0, &[])];
    for (k, (label, sim_seconds, extra)) in runs.into_iter().enumerate() {
        let mut walls = Vec::new();
        for run in 0..3 {
            let t = Instant::now();
            let status = Command::new(env!("CARGO_BIN_EXE_icub_sim"))
                .args(["--ros-args", "-p", "real_time_factor:=0.0", "-p", &format!("max_duration:={sim_seconds}")])
                .args(extra)
                .env("ROS_DOMAIN_ID", (170 + 3 * k + run).to_string())
                .env("RUST_LOG", "warn")
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .status()
                .expect("run icub_sim");
            assert!(status.success(), "icub_sim {label}: {status}");
            walls.push(t.elapsed().as_secs_f64());
        }
        walls.sort_by(|a, b| a.total_cmp(b));
        println!(
            "node icub_sim {label}: {sim_seconds} s sim in {:.2} / {:.2} / {:.2} s wall (min / median / max) = {:.1}x / {:.1}x / {:.1}x real time",
            walls[0],
            walls[1],
            walls[2],
            sim_seconds / walls[0],
            sim_seconds / walls[1],
            sim_seconds / walls[2]
        );
    }
}
