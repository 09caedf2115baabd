//! `gaze_ds`: the gaze DS of the CDS (seed 002 §3.2): the right camera's retinal error of
//! the visual target (`/planner/segment`, seen in `/vision/objects`) driven to zero, turned
//! into neck + eye commands. Publishes `/cds/eye_state` and `/icub/head/command`. The target
//! is where the planner's segment has it: vision's estimate, held where the closing hand hides
//! it (vision's centroid then slides and jumps by centimetres, and every jump would re-measure
//! ξe and, through the eye→arm coupling, pull the arm off the glass it is closing on). Before
//! the first segment, vision's estimate, kept while vision cannot place it.

use cds_reach::msgs::cds_reach_msgs::{DsState, ObjectEstimates, TaskSegment};
use cds_reach::msgs::sensor_msgs::JointState;
use cds_reach::nodes::control_clock::ControlClock;
use cds_reach::nodes::ds_node::{adapter, gaze::GazeCore, gaze::GazeInputs, gaze::VisualTarget, params};
use cds_reach::nodes::first_command::{FirstCommand, Need, FIRST_COMMAND_PATIENCE};
use cds_reach::nodes::vision_segmentation::adapter::head_reading;
use cds_reach::nodes::watchdog::{Watchdog, WatchdogEvent};
use cds_reach::robot::{solve::gaze::GazeKinematics, Icub};
use cds_reach::ros::{spin::spin_every, NodeShell, QosPreset};
use cds_reach::types::PinholeCamera;

fn run() -> anyhow::Result<()> {
    let mut shell = NodeShell::start("gaze_ds", params::gaze_specs())?;
    let camera = PinholeCamera::from_fovy(320, 240, shell.param_f64("fovy_deg").to_radians());
    let mut core = GazeCore::new(params::level(&shell)?, GazeKinematics::new(&Icub::load_default()?)?, camera);
    let mut objects_in = shell.inbox::<ObjectEstimates>("/vision/objects", QosPreset::Command)?;
    let mut segment_in = shell.inbox::<TaskSegment>("/planner/segment", QosPreset::LatchedState)?;
    let mut joints_in = shell.inbox::<JointState>("/icub/joint_states", QosPreset::SensorData)?;
    let state_pub = shell.publisher::<DsState>("/cds/eye_state", QosPreset::Command)?;
    let head_pub = shell.publisher::<JointState>("/icub/head/command", QosPreset::Command)?;
    let mut clock = ControlClock::hz(shell.param_f64("control_rate_hz"));
    let mut vision = Watchdog::new("/vision/objects", params::input_timeout(&shell));
    let wall = std::time::Instant::now();
    let (mut label, mut segment_index) = (shell.param_string("initial_target"), 0u32);
    let (mut objects, mut inputs) = (None::<ObjectEstimates>, GazeInputs::default());
    let mut stopped = false;
    // the planner's visual target: vision's estimate, held where the hand hides it
    let mut planned = None::<VisualTarget>;
    let (mut first, mut ticked) = (FirstCommand::new(0, FIRST_COMMAND_PATIENCE), false);

    spin_every(&mut shell, std::time::Duration::from_millis(2), |shell| {
        let wall_ns = wall.elapsed().as_nanos() as i64;
        if let Some(s) = segment_in.latest().as_ref().and_then(adapter::segment_goals) {
            stopped = adapter::stops(&s, "the gaze holds", stopped);
            if !stopped {
                planned =
                    s.visual_target.map(|position| VisualTarget { label: s.visual_target_label.clone(), position });
                (label, segment_index) = (s.visual_target_label, s.index);
            }
        }
        if let Some(o) = objects_in.latest() {
            objects = Some(o);
            if vision.feed(wall_ns) == Some(WatchdogEvent::Recovered) {
                tracing::info!("object estimates are back");
            }
        }
        joints_in.drain(|js, _| inputs.head = head_reading(&js).ok().or(inputs.head));
        if let (_, Some(WatchdogEvent::Expired { .. })) = vision.check(wall_ns) {
            tracing::warn!("no object estimates: the gaze holds");
        }
        let needs = [
            Need { what: "/clock", has: ticked },
            Need { what: "/vision/objects", has: objects.is_some() },
            Need { what: "/icub/joint_states (head)", has: inputs.head.is_some() },
        ];
        if let Some(said) = first.overdue(wall_ns, &needs) {
            tracing::warn!("{said}");
        }
        let Some(dt) = clock.tick(shell.now_ns()) else { return Ok(true) };
        ticked = true;
        if stopped || vision.must_hold(wall_ns) {
            return Ok(true);
        }
        inputs.target =
            planned.clone().or_else(|| adapter::visual_target_or_last(objects.as_ref(), &label, core.target()));
        let Some(command) = core.step(&inputs, dt) else { return Ok(true) };
        first.commanded();
        let now = shell.now();
        let _ = head_pub.publish(adapter::head_command(&command.head, now));
        let attractor = core.target().map(|t| t.position.coords).unwrap_or_default();
        if let Some(state) = adapter::level_state(
            "eye",
            &core.level,
            false,
            attractor.as_slice(),
            core.level.at_attractor(),
            segment_index,
            now,
        ) {
            let _ = state_pub.publish(state);
        }
        Ok(true)
    })
}

fn main() {
    if let Err(e) = run() {
        eprintln!("gaze_ds: {e:#}");
        std::process::exit(1);
    }
}
