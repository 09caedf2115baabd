//! `hand_ds`: the hand DS of the CDS (seed 002 §3.2): the nine hand joints − the hand goal
//! (`/planner/segment`), pulled to the arm→hand coupling's `/cds/hand_desired`. Publishes
//! `/cds/hand_state` and `/icub/right_hand/command`.

use cds_reach::msgs::cds_reach_msgs::{DsState, TaskSegment};
use cds_reach::msgs::sensor_msgs::JointState;
use cds_reach::nodes::control_clock::ControlClock;
use cds_reach::nodes::ds_node::hand::{HandCore, HandInputs};
use cds_reach::nodes::ds_node::{adapter, params};
use cds_reach::nodes::first_command::{FirstCommand, Need, FIRST_COMMAND_PATIENCE};
use cds_reach::nodes::watchdog::Watchdog;
use cds_reach::robot::{names, Icub, Part};
use cds_reach::ros::{spin::spin_every, NodeShell, QosPreset};
use nalgebra::SVector;

fn run() -> anyhow::Result<()> {
    let mut shell = NodeShell::start("hand_ds", params::hand_specs())?;
    let icub = Icub::load_default()?;
    let limit = |upper: bool| -> anyhow::Result<SVector<f64, 9>> {
        let mut v = SVector::zeros();
        for (k, n) in names::RIGHT_HAND.iter().enumerate() {
            let (lo, hi) = icub
                .model
                .joint(n)
                .and_then(|j| j.limits)
                .ok_or_else(|| anyhow::anyhow!("{n}: no limits in the URDF"))?;
            v[k] = if upper { hi } else { lo };
        }
        Ok(v)
    };
    let mut core = HandCore::new(params::level(&shell)?, limit(false)?, limit(true)?, params::rest_criterion(&shell));
    let mut desired_in = shell.inbox::<DsState>("/cds/hand_desired", QosPreset::Command)?;
    let mut segment_in = shell.inbox::<TaskSegment>("/planner/segment", QosPreset::LatchedState)?;
    let mut joints_in = shell.inbox::<JointState>("/icub/joint_states", QosPreset::SensorData)?;
    let state_pub = shell.publisher::<DsState>("/cds/hand_state", QosPreset::Command)?;
    let hand_pub = shell.publisher::<JointState>(&Part::RightHand.command_topic(), QosPreset::Command)?;
    let mut clock = ControlClock::hz(shell.param_f64("control_rate_hz"));
    let mut coupling = Watchdog::new("/cds/hand_desired", params::input_timeout(&shell));
    let wall = std::time::Instant::now();
    let mut inputs = HandInputs::default();
    let mut segment_index = 0u32;
    let mut holding = false;
    let mut stopped = false;
    let (mut first, mut ticked) = (FirstCommand::new(0, FIRST_COMMAND_PATIENCE), false);

    spin_every(&mut shell, std::time::Duration::from_millis(2), |shell| {
        let wall_ns = wall.elapsed().as_nanos() as i64;
        if let Some(s) = segment_in.latest().as_ref().and_then(adapter::segment_goals) {
            stopped = adapter::stops(&s, "the hand keeps its posture", stopped);
            if !stopped {
                (inputs.goal, segment_index, holding) = (Some(s.hand_configuration), s.index, s.final_segment);
            }
        }
        if let Some(d) = desired_in.latest().as_ref().and_then(adapter::desired_vector::<9>) {
            // during the lift the hand holds the grasp: the arm's new offset must not re-open it
            inputs.desired = Some(if holding { SVector::zeros() } else { d });
            coupling.feed(wall_ns);
        }
        joints_in.drain(|js, _| inputs.joints = adapter::joints(&js, &names::RIGHT_HAND).or(inputs.joints));
        let needs = [
            Need { what: "/clock", has: ticked },
            Need { what: "/planner/segment", has: inputs.goal.is_some() },
            Need { what: "/cds/hand_desired", has: inputs.desired.is_some() },
            Need { what: "/icub/joint_states", has: inputs.joints.is_some() },
        ];
        if let Some(said) = first.overdue(wall_ns, &needs) {
            tracing::warn!("{said}");
        }
        let Some(dt) = clock.tick(shell.now_ns()) else { return Ok(true) };
        ticked = true;
        if stopped || coupling.must_hold(wall_ns) {
            return Ok(true);
        }
        let Some(q) = core.step(&inputs, dt) else { return Ok(true) };
        first.commanded();
        let now = shell.now();
        let _ = hand_pub.publish(adapter::joint_command(&names::RIGHT_HAND, q.as_slice(), now));
        let goal = core.goal().copied().unwrap_or_default();
        // reached: closed, at the attractor with the measured fingers at rest
        if let Some(state) =
            adapter::level_state("hand", &core.level, true, goal.as_slice(), core.closed(), segment_index, now)
        {
            let _ = state_pub.publish(state);
        }
        Ok(true)
    })
}

fn main() {
    if let Err(e) = run() {
        eprintln!("hand_ds: {e:#}");
        std::process::exit(1);
    }
}
