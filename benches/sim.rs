//! Simulator speed: real-time factor without cameras and with both eye cameras at
//! 30 Hz (ray-cast, 320×240), and the cost of one ray-cast frame.
//!
//!     cargo bench --bench sim

use std::path::PathBuf;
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
}
