//! `icub_sim`: the MuJoCo iCub as a ROS 2 node.
//!
//! Publishes `/clock`, `/icub/joint_states`, `/icub/cam/{left,right}/image_raw` and
//! `camera_info`, `/icub/sim/ground_truth` (tests and reports only); takes
//! `/icub/{head,torso,right_arm,right_hand}/command` (JointState positions by name) and
//! `/icub/sim/perturb`. Started with no arguments it runs `config/scenes/default.yaml` in
//! real time and, with no controller, holds its posture. Parameters: `config/icub_sim.yaml`.

use std::collections::BTreeSet;
use std::time::{Duration, Instant};

use cds_reach::kin::joint_names as names;
use cds_reach::msgs::cds_reach_msgs::{Perturbation, SimGroundTruth};
use cds_reach::msgs::rosgraph_msgs::Clock;
use cds_reach::msgs::sensor_msgs::{CameraInfo, Image, JointState};
use cds_reach::msgs::std_msgs::Header;
use cds_reach::ros::params::positive;
use cds_reach::ros::{Inbox, NodeShell, ParamSpec, QosPreset};
use cds_reach::sim::{Eye, IcubSim, RendererKind, Scene, SimConfig};
use nalgebra::Vector3;

fn specs() -> Vec<ParamSpec> {
    vec![
        ParamSpec::string("scene", "config/scenes/default.yaml", "scene file (relative to the repository or absolute)"),
        ParamSpec::string("urdf", "urdf/icub.urdf", "robot URDF (the single truth)"),
        ParamSpec::f64("real_time_factor", 1.0, "sim seconds per wall second; <= 0 runs as fast as possible"),
        ParamSpec::f64("timestep", 0.001, "physics step [s]").with_check(positive),
        ParamSpec::f64("joint_state_rate_hz", 100.0, "joint state rate [Hz, sim time]").with_check(positive),
        ParamSpec::f64("camera_rate_hz", 30.0, "camera rate [Hz, sim time]").with_check(positive),
        ParamSpec::f64("clock_rate_hz", 200.0, "/clock rate [Hz, sim time]").with_check(positive),
        ParamSpec::f64("ground_truth_rate_hz", 30.0, "ground truth rate [Hz, sim time]").with_check(positive),
        ParamSpec::bool("cameras", true, "render and publish the eye cameras"),
        ParamSpec::i64("image_width", 320, "camera width [px]"),
        ParamSpec::i64("image_height", 240, "camera height [px]"),
        ParamSpec::f64("fovy_deg", 50.0, "camera vertical field of view [deg]").with_check(positive),
        ParamSpec::string(
            "renderer",
            "raycast",
            "camera images: raycast (CPU) or opengl (feature `opengl`, EGL device)",
        )
        .with_check(|v| match v {
            ros2_client::ParameterValue::String(s) => s.parse::<RendererKind>().map(|_| ()),
            _ => Err("expected a string".into()),
        }),
        ParamSpec::f64("max_duration", 0.0, "stop after this much sim time [s]; 0 = run until stopped"),
        ParamSpec::bool(
            "lock_step",
            false,
            "after each joint state, wait for a command (or lock_step_timeout) before simulating on",
        ),
        ParamSpec::f64("lock_step_timeout", 0.5, "longest wait for a controller in lock-step [s, wall]")
            .with_check(positive),
    ]
}

/// The joints each command topic may move (the iCub's control boards).
fn part_joints(part: &str) -> Vec<&'static str> {
    match part {
        "head" => names::NECK.iter().chain(names::EYES.iter()).copied().collect(),
        "torso" => names::TORSO.to_vec(),
        "right_arm" => names::RIGHT_ARM.to_vec(),
        "right_hand" => names::RIGHT_HAND.to_vec(),
        _ => vec![],
    }
}

const PARTS: [&str; 4] = ["head", "torso", "right_arm", "right_hand"];

/// Every `period_ns` of sim time.
struct Every {
    period_ns: i64,
    next_ns: i64,
}

impl Every {
    fn hz(hz: f64) -> Self {
        Every { period_ns: (1e9 / hz).round().max(1.0) as i64, next_ns: 0 }
    }
    fn due(&mut self, now_ns: i64) -> bool {
        if now_ns >= self.next_ns {
            self.next_ns = now_ns - now_ns % self.period_ns + self.period_ns;
            true
        } else {
            false
        }
    }
}

/// Applies one command message of `part`: joints of other parts, NaN and unknown names
/// are refused and logged once each.
fn apply_command(sim: &mut IcubSim, part: &str, allowed: &[&str], cmd: &JointState, warned: &mut BTreeSet<String>) {
    for (i, name) in cmd.name.iter().enumerate() {
        let Some(&q) = cmd.position.get(i) else { continue };
        if !allowed.iter().any(|a| a == name) {
            if warned.insert(format!("{part}/{name}")) {
                tracing::warn!("/icub/{part}/command: `{name}` is not a joint of {part}; ignored");
            }
            continue;
        }
        if let Err(e) = sim.command(name, q) {
            if warned.insert(format!("{part}/{name}/bad")) {
                tracing::warn!("/icub/{part}/command: {e}; ignored");
            }
        }
    }
}

fn header(t_ns: i64, frame: &str) -> Header {
    Header::new(cds_reach::msgs::builtin_interfaces::Time::from_nanos(t_ns), frame)
}

fn run() -> anyhow::Result<()> {
    let mut shell = NodeShell::start("icub_sim", specs())?;
    let scene = Scene::load(&cds_reach::paths::resolve(&shell.param_string("scene")))?;
    let config = SimConfig {
        timestep: shell.param_f64("timestep"),
        image_width: shell.param_i64("image_width").clamp(8, 4096) as u32,
        image_height: shell.param_i64("image_height").clamp(8, 4096) as u32,
        fovy_deg: shell.param_f64("fovy_deg"),
        renderer: shell.param_string("renderer").parse().map_err(anyhow::Error::msg)?,
    };
    let mut sim = IcubSim::new(&cds_reach::paths::resolve(&shell.param_string("urdf")), &scene, &config)?;
    tracing::info!("scene {} loaded: {} objects", scene.name, scene.objects.len());

    let clock_pub = shell.publisher::<Clock>("/clock", QosPreset::Clock)?;
    let js_pub = shell.publisher::<JointState>("/icub/joint_states", QosPreset::SensorData)?;
    let img_pubs = [
        shell.publisher::<Image>("/icub/cam/left/image_raw", QosPreset::SensorData)?,
        shell.publisher::<Image>("/icub/cam/right/image_raw", QosPreset::SensorData)?,
    ];
    let info_pubs = [
        shell.publisher::<CameraInfo>("/icub/cam/left/camera_info", QosPreset::SensorData)?,
        shell.publisher::<CameraInfo>("/icub/cam/right/camera_info", QosPreset::SensorData)?,
    ];
    let gt_pub = shell.publisher::<SimGroundTruth>("/icub/sim/ground_truth", QosPreset::Command)?;
    let mut commands: Vec<(&str, Vec<&'static str>, Inbox<JointState>)> = Vec::new();
    for part in PARTS {
        commands.push((part, part_joints(part), shell.inbox(&format!("/icub/{part}/command"), QosPreset::Command)?));
    }
    let mut perturb_inbox = shell.inbox::<Perturbation>("/icub/sim/perturb", QosPreset::Command)?;

    let mut clock_every = Every::hz(shell.param_f64("clock_rate_hz"));
    let mut js_every = Every::hz(shell.param_f64("joint_state_rate_hz"));
    let mut cam_every = Every::hz(shell.param_f64("camera_rate_hz"));
    let mut gt_every = Every::hz(shell.param_f64("ground_truth_rate_hz"));
    let cameras = shell.param_bool("cameras");
    let max_ns = (shell.param_f64("max_duration").max(0.0) * 1e9) as i64;
    let mut warned: BTreeSet<String> = BTreeSet::new();
    let mut rtf = shell.param_f64("real_time_factor");
    let mut wall_start = Instant::now();
    let mut sim_start_ns = sim.time_ns();
    let mut steps: u64 = 0;

    let lock_step = shell.param_bool("lock_step");
    let lock_step_timeout = Duration::from_secs_f64(shell.param_f64("lock_step_timeout"));
    let mut awaiting_controller = false;
    while !shell.shutdown.requested() {
        // Lock-step: after a joint state, the controller's answer comes before the next step.
        let wait_since = Instant::now();
        loop {
            let mut received = 0;
            for (part, allowed, inbox) in commands.iter_mut() {
                received += inbox.drain(|cmd, _| apply_command(&mut sim, part, allowed, &cmd, &mut warned));
            }
            if !awaiting_controller || received > 0 || wait_since.elapsed() >= lock_step_timeout {
                break;
            }
            std::thread::sleep(Duration::from_micros(200));
        }
        if awaiting_controller {
            // Real time restarts from here: waiting is not lag.
            awaiting_controller = false;
            wall_start = Instant::now();
            sim_start_ns = sim.time_ns();
        }
        perturb_inbox.drain(|p, _| {
            let d = Vector3::new(p.displacement.x, p.displacement.y, p.displacement.z);
            match sim.perturb(&p.object, d) {
                Ok(()) => tracing::info!("perturbed {} by {:?}", p.object, d.as_slice()),
                Err(e) => tracing::warn!("perturbation refused: {e}"),
            }
        });

        sim.step();
        steps += 1;
        let t = sim.time_ns();
        if clock_every.due(t) {
            let _ = clock_pub.publish(Clock { clock: cds_reach::msgs::builtin_interfaces::Time::from_nanos(t) });
        }
        if js_every.due(t) {
            let _ = js_pub.publish(sim.joint_state(header(t, "")));
            awaiting_controller = lock_step;
        }
        if cameras && cam_every.due(t) {
            for (k, (eye, frame)) in
                [(Eye::Left, names::LEFT_CAMERA), (Eye::Right, names::RIGHT_CAMERA)].into_iter().enumerate()
            {
                let img = sim.render(eye, header(t, frame));
                let _ = img_pubs[k].publish(img);
                let _ = info_pubs[k].publish(sim.intrinsics().camera_info(header(t, frame)));
            }
        }
        if gt_every.due(t) {
            let _ = gt_pub.publish(sim.ground_truth(header(t, "root_link")));
        }
        if max_ns > 0 && t >= max_ns {
            break;
        }
        if steps % 100 == 0 {
            let new_rtf = shell.param_f64("real_time_factor");
            if new_rtf != rtf {
                rtf = new_rtf;
                wall_start = Instant::now();
                sim_start_ns = t;
            }
        }
        if rtf > 0.0 {
            let due = Duration::from_secs_f64((t - sim_start_ns) as f64 * 1e-9 / rtf);
            if let Some(wait) = due.checked_sub(wall_start.elapsed()) {
                std::thread::sleep(wait);
            }
        }
    }
    tracing::info!("icub_sim stopping at sim time {:.3} s", sim.time_ns() as f64 * 1e-9);
    Ok(())
}

fn main() {
    if let Err(e) = run() {
        eprintln!("icub_sim: {e:#}");
        std::process::exit(1);
    }
}
