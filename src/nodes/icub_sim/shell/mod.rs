//! The ROS shell of `icub_sim`: the MuJoCo iCub ([`crate::sim::IcubSim`], free of messages)
//! stepped and paced ([`super::pacing`], [`super::lock_step`], [`super::schedule`]), its
//! readings out through the adapter and the camera outlet, commands and perturbations in
//! through the command intake.

pub mod camera_outlet;
pub mod command_intake;
pub mod compressor;
pub mod tf_outlet;

use std::time::{Duration, Instant};

use self::camera_outlet::{CameraFrame, CameraOutlet, Picture};
use self::command_intake::{CommandIntake, Incoming, PartInputs};
use self::compressor::Compressor;
use self::tf_outlet::TfOutlet;
use super::commands::{apply_command, JointCommand};
use super::trajectory::TrajectoryFollower;
use super::{adapter, lock_step::LockStep, pacing::Pacer, params, schedule::PublishSchedule};
use crate::msgs::cds_reach_msgs::{Perturbation, SimGroundTruth};
use crate::msgs::rosgraph_msgs::Clock;
use crate::msgs::sensor_msgs::{CameraInfo, CompressedImage, Image, JointState};
use crate::msgs::std_msgs::Float64MultiArray;
use crate::msgs::trajectory_msgs::JointTrajectory;
use crate::nodes::fault_log::FaultLog;
use crate::robot::Part;
use crate::ros::compressed_image::Codec;
use crate::ros::{NodeShell, ParamSource, QosPreset};
use crate::sim::{IcubSim, Scene};
use crate::types::{Side, Stereo};

/// Runs the node until shutdown (or its `max_duration`).
pub fn run() -> anyhow::Result<()> {
    let mut shell = NodeShell::start_clock_source("icub_sim", params::specs())?;
    let scene = Scene::load(&crate::paths::resolve(&shell.param_string("scene")))?;
    let urdf = crate::paths::resolve(&shell.param_string("urdf"));
    let mut sim = IcubSim::new(&urdf, &scene, &params::sim_config(&shell)?)?;
    tracing::info!("scene {} loaded: {} objects", scene.name, scene.objects.len());

    let clock_pub = shell.publisher::<Clock>("/clock", QosPreset::Clock)?;
    let js_pub = shell.publisher::<JointState>("icub/joint_states", QosPreset::SensorData)?;
    // as robot_state_publisher-style tools and a default (reliable) rclpy subscriber expect them
    let ros_js_pub = shell.publisher::<JointState>("joint_states", QosPreset::Command)?;
    let mut tf =
        if shell.param_bool("publish_tf") { Some(TfOutlet::start(&mut shell, &urdf, sim.time_ns())?) } else { None };
    let cam = |side: Side, what: &str| format!("icub/cam/{side}/{what}");
    let image_pubs = Stereo {
        left: shell.publisher::<Image>(&cam(Side::Left, "image_raw"), QosPreset::SensorData)?,
        right: shell.publisher::<Image>(&cam(Side::Right, "image_raw"), QosPreset::SensorData)?,
    };
    let compressor = if shell.param_bool("cameras") && shell.param_bool("compressed_images") {
        let codec = Codec::parse(&shell.param_string("compressed_format"), shell.param_i64("jpeg_quality"))
            .map_err(|e| anyhow::anyhow!("compressed_format: {e}"))?;
        Some(Compressor::start(
            Stereo {
                left: shell
                    .publisher::<CompressedImage>(&cam(Side::Left, "image_raw/compressed"), QosPreset::SensorData)?,
                right: shell
                    .publisher::<CompressedImage>(&cam(Side::Right, "image_raw/compressed"), QosPreset::SensorData)?,
            },
            codec,
        )?)
    } else {
        None
    };
    let info_pubs = Stereo {
        left: shell.publisher::<CameraInfo>(&cam(Side::Left, "camera_info"), QosPreset::SensorData)?,
        right: shell.publisher::<CameraInfo>(&cam(Side::Right, "camera_info"), QosPreset::SensorData)?,
    };
    let outlet = CameraOutlet::start(image_pubs, info_pubs, sim.intrinsics(), sim.detached_camera(), compressor)?;
    let gt_pub = shell.publisher::<SimGroundTruth>("icub/sim/ground_truth", QosPreset::Command)?;
    let mut commands = Vec::new();
    for part in Part::ALL {
        commands.push(PartInputs {
            part,
            topics: [part.command_topic(), part.trajectory_topic(), part.forward_command_topic()]
                .map(|t| shell.resolve_topic(&t)),
            joint_state: shell.subscription::<JointState>(&part.command_topic(), QosPreset::Command)?,
            trajectory: shell.subscription::<JointTrajectory>(&part.trajectory_topic(), QosPreset::Command)?,
            positions: shell.subscription::<Float64MultiArray>(&part.forward_command_topic(), QosPreset::Command)?,
        });
    }
    let mut trajectories: Vec<TrajectoryFollower> = Vec::new();
    let intake = CommandIntake::start(
        commands,
        (
            shell.subscription::<Perturbation>("icub/sim/perturb", QosPreset::Command)?,
            shell.resolve_topic("icub/sim/perturb"),
        ),
    )?;

    let mut schedule = PublishSchedule::new(params::rates(&shell), shell.param_bool("cameras"));
    let max_ns = (shell.param_f64("max_duration").max(0.0) * 1e9) as i64;
    let mut faults = FaultLog::default();
    let wall = Instant::now();
    let mut pacer = Pacer::new(shell.param_f64("real_time_factor"), wall.elapsed(), sim.time_ns());
    let mut lock_step =
        LockStep::new(shell.param_bool("lock_step"), Duration::from_secs_f64(shell.param_f64("lock_step_timeout")));
    let mut steps: u64 = 0;
    let mut armed: Option<params::PerturbationParams> = None;

    while !shell.shutdown.requested() {
        // Lock-step: after a joint state, the controller's answer comes before the next step.
        let wait_since = Instant::now();
        loop {
            let mut received = 0;
            intake.drain(|incoming| match incoming {
                Incoming::Command(part, cmd) => {
                    received += 1;
                    if let Some(k) = trajectories.iter().position(|t| t.part == part) {
                        trajectories.remove(k);
                        tracing::info!("{}: a command ends the trajectory {part} was following", part.command_topic());
                    }
                    apply_command(&mut sim, part, &adapter::command(cmd), &mut faults)
                }
                Incoming::Trajectory(part, t) => {
                    let (names, points, stamp_ns) = adapter::trajectory(t);
                    let now = sim.joint_readings();
                    let current = |n: &str| now.names.iter().position(|m| *m == n).map_or(0.0, |i| now.position[i]);
                    match TrajectoryFollower::new(part, names, &points, stamp_ns, sim.time_ns(), current) {
                        Ok(follower) => {
                            tracing::info!(
                                "{}: following {} points over {:.2} s",
                                part.trajectory_topic(),
                                points.len(),
                                points.last().map_or(0.0, |p| p.0)
                            );
                            trajectories.retain(|t| t.part != part);
                            trajectories.push(follower);
                        }
                        Err(e) => tracing::warn!("{}: trajectory refused: {e}", part.trajectory_topic()),
                    }
                }
                Incoming::Positions(part, m) => match adapter::forward_positions(part, m) {
                    Ok(cmd) => {
                        received += 1;
                        apply_command(&mut sim, part, &cmd, &mut faults)
                    }
                    Err(e) => {
                        if faults.first(&format!("{part}/positions/length")) {
                            tracing::warn!(
                                "{}: refused: {e} (further refusals like it not logged)",
                                part.forward_command_topic()
                            );
                        }
                    }
                },
                Incoming::Perturbation(p) => {
                    let (object, d) = adapter::perturbation(&p);
                    match sim.perturb(object, d) {
                        Ok(()) => tracing::info!("perturbed {object} by {:?}", d.as_slice()),
                        Err(e) => {
                            if faults.first(&format!("perturb/{object}/{}", e.kind())) {
                                tracing::warn!("perturbation refused: {e} (further refusals like it not logged)");
                            }
                        }
                    }
                }
            });
            if !lock_step.keep_waiting(received, wait_since.elapsed()) {
                break;
            }
            std::thread::sleep(Duration::from_micros(200));
        }
        if lock_step.end_wait() {
            pacer.restart(wall.elapsed(), sim.time_ns());
        }

        let t_now = sim.time_ns();
        for t in &trajectories {
            if let Some(positions) = t.positions_at(t_now) {
                let cmd = JointCommand { names: t.names().to_vec(), positions, unpaired: 0 };
                apply_command(&mut sim, t.part, &cmd, &mut faults);
            }
        }
        trajectories.retain(|t| !t.finished(t_now));

        if let Err(e) = sim.step() {
            tracing::error!("{e}; the simulator holds the last good state and sim time stops");
            return hold_after_divergence(&shell, &mut sim, &intake, &gt_pub, max_ns > 0, e);
        }
        steps += 1;
        let t = sim.time_ns();
        let due = schedule.due(t);
        if due.clock {
            let _ = clock_pub.publish(adapter::clock(t));
        }
        if due.joint_states {
            let readings = sim.joint_readings();
            if let Some(tf) = tf.as_mut() {
                tf.publish(&readings, sim.object_poses(), t);
            }
            let js = adapter::joint_state(readings, t);
            let _ = ros_js_pub.publish(js.clone());
            let _ = js_pub.publish(js);
            lock_step.joint_state_published();
        }
        if due.cameras {
            for eye in Side::BOTH {
                // a ray-cast frame is cast on the outlet's thread, from the view of now
                let picture = match sim.camera_view(eye) {
                    Some(view) => Picture::View(view),
                    None => Picture::Rendered(sim.render(eye).to_vec()),
                };
                outlet.submit(CameraFrame { eye, stamp_ns: t, picture });
            }
        }
        if due.ground_truth {
            let _ = gt_pub.publish(adapter::ground_truth(sim.ground_truth(), t));
        }
        if max_ns > 0 && t >= max_ns {
            break;
        }
        if steps % 100 == 0 {
            pacer.set_real_time_factor(shell.param_f64("real_time_factor"), wall.elapsed(), t);
            // a perturbation set over the parameter services: armed once per new setting
            let wanted = params::perturbation(&shell);
            if wanted != armed {
                if let Some(p) = &wanted {
                    match sim.arm_perturbation(&p.object, p.trigger_distance, p.displacement.into()) {
                        Ok(()) => tracing::info!(
                            "perturbation armed: {} jumps by {:?} m when the palm comes within {} m",
                            p.object,
                            p.displacement,
                            p.trigger_distance
                        ),
                        Err(e) => tracing::warn!("perturbation not armed: {e}"),
                    }
                }
                armed = wanted;
            }
        }
        if let Some(wait) = pacer.wait(wall.elapsed(), t) {
            std::thread::sleep(wait);
        }
    }
    tracing::info!("icub_sim stopping at sim time {:.3} s", sim.time_ns() as f64 * 1e-9);
    let images = outlet.finish();
    tracing::info!("{images} raw images published");
    Ok(())
}

/// After a divergence: publishes the ground truth (with the divergence) once a second,
/// discards the commands that still come, and keeps the node up until shut down; a run with
/// a `max_duration` ends at once with the error.
fn hold_after_divergence(
    shell: &NodeShell,
    sim: &mut IcubSim,
    intake: &CommandIntake,
    gt_pub: &ros2_client::Publisher<SimGroundTruth>,
    timed_run: bool,
    error: crate::sim::SimError,
) -> anyhow::Result<()> {
    let t = sim.time_ns();
    let mut last: Option<Instant> = None;
    while !shell.shutdown.requested() {
        if last.is_none_or(|l| l.elapsed() >= Duration::from_secs(1)) {
            let _ = gt_pub.publish(adapter::ground_truth(sim.ground_truth(), t));
            last = Some(Instant::now());
            if timed_run {
                // Let the last ground truth leave before the process ends.
                std::thread::sleep(Duration::from_millis(300));
                return Err(error.into());
            }
        }
        intake.drain(|_| {});
        std::thread::sleep(Duration::from_millis(50));
    }
    Ok(())
}
