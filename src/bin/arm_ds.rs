//! `arm_ds`: the arm DS of the CDS (seed 002 §3.2–3.3): palm − goal (via point, grasp pose,
//! lift from `/planner/segment`), pulled to the eye→arm coupling's `/cds/arm_desired`, then
//! palm IK with a rest posture. Publishes `/cds/arm_state`, `/icub/{torso,right_arm}/command`.

use cds_reach::msgs::cds_reach_msgs::{DsState, TaskSegment};
use cds_reach::msgs::sensor_msgs::JointState;
use cds_reach::nodes::control_clock::ControlClock;
use cds_reach::nodes::ds_node::arm::{hand_orientation, ArmCommand, ArmCore, ArmInputs};
use cds_reach::nodes::ds_node::{adapter, params};
use cds_reach::nodes::first_command::{FirstCommand, Need, FIRST_COMMAND_PATIENCE};
use cds_reach::nodes::watchdog::Watchdog;
use cds_reach::robot::{names, rest_posture::default_rest, Icub, IkSettings, IkSolver};
use cds_reach::ros::{spin::spin_every, NodeShell, QosPreset};

fn run() -> anyhow::Result<()> {
    let mut shell = NodeShell::start("arm_ds", params::arm_specs())?;
    let mut solver = IkSolver::new(Icub::load_default()?.right_reach_chain()?, IkSettings::default());
    solver.orientation = hand_orientation(&shell.param_f64_array("hand_orientation")).map_err(anyhow::Error::msg)?;
    let rest = match shell.param_string("rest_posture").as_str() {
        "start" => None,
        "home" => Some(default_rest()),
        other => anyhow::bail!("parameter rest_posture: `{other}` is neither `start` nor `home`"),
    };
    let mut core = ArmCore::new(params::level(&shell)?, solver, rest, params::posture_model(&shell)?);
    let mut desired_in = shell.inbox::<DsState>("/cds/arm_desired", QosPreset::Command)?;
    let mut segment_in = shell.inbox::<TaskSegment>("/planner/segment", QosPreset::LatchedState)?;
    let mut joints_in = shell.inbox::<JointState>("/icub/joint_states", QosPreset::SensorData)?;
    let state_pub = shell.publisher::<DsState>("/cds/arm_state", QosPreset::Command)?;
    let torso_pub = shell.publisher::<JointState>("/icub/torso/command", QosPreset::Command)?;
    let arm_pub = shell.publisher::<JointState>("/icub/right_arm/command", QosPreset::Command)?;
    let reach_joints: Vec<&str> = names::TORSO.iter().chain(names::RIGHT_ARM.iter()).copied().collect();
    let mut clock = ControlClock::hz(shell.param_f64("control_rate_hz"));
    let mut coupling = Watchdog::new("/cds/arm_desired", params::input_timeout(&shell));
    let wall = std::time::Instant::now();
    let mut inputs = ArmInputs::default();
    let mut segment_index = 0u32;
    let mut warned_reach = false;
    let mut stopped = false;
    let (mut first, mut ticked) = (FirstCommand::new(0, FIRST_COMMAND_PATIENCE), false);

    spin_every(&mut shell, std::time::Duration::from_millis(2), |shell| {
        let wall_ns = wall.elapsed().as_nanos() as i64;
        if let Some(s) = segment_in.latest().as_ref().and_then(adapter::segment_goals) {
            stopped = adapter::stops(&s, "the arm stops", stopped);
            if !stopped {
                (inputs.goal, inputs.hand_orientation, segment_index) =
                    (Some(s.palm_goal), s.hand_orientation, s.index);
            }
        }
        if let Some(d) = desired_in.latest().as_ref().and_then(adapter::desired_vector::<3>) {
            inputs.desired = Some(d);
            coupling.feed(wall_ns);
        }
        joints_in.drain(|js, _| inputs.joints = adapter::joints(&js, &reach_joints).or(inputs.joints));
        let needs = [
            Need { what: "/clock", has: ticked },
            Need { what: "/planner/segment", has: inputs.goal.is_some() },
            Need { what: "/cds/arm_desired", has: inputs.desired.is_some() },
            Need { what: "/icub/joint_states", has: inputs.joints.is_some() },
        ];
        if let Some(said) = first.overdue(wall_ns, &needs) {
            tracing::warn!("{said}");
        }
        let Some(dt) = clock.tick(shell.now_ns()) else { return Ok(true) };
        ticked = true;
        // Without the coupling the arm would drift from the gaze: hold until it speaks.
        if stopped || coupling.must_hold(wall_ns) {
            return Ok(true);
        }
        let Some(command) = core.step(&inputs, dt) else { return Ok(true) };
        let q = match command {
            ArmCommand::Move { q, .. } => q,
            ArmCommand::OutOfReach { q, palm_target, distance } => {
                if !warned_reach {
                    warned_reach = true;
                    tracing::warn!("palm target {palm_target} is out of reach by {distance:.3} m: nearest posture");
                }
                q
            }
        };
        first.commanded();
        let now = shell.now();
        let _ = torso_pub.publish(adapter::joint_command(&reach_joints[..3], &q.as_slice()[..3], now));
        let _ = arm_pub.publish(adapter::joint_command(&reach_joints[3..], &q.as_slice()[3..], now));
        let goal = core.goal().map(|g| g.coords).unwrap_or_default();
        if let Some(state) = adapter::level_state(
            "arm",
            &core.level,
            true,
            goal.as_slice(),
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
        eprintln!("arm_ds: {e:#}");
        std::process::exit(1);
    }
}
