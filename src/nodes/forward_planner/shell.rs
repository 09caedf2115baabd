//! The ROS shell of `forward_planner`: object estimates, joint states (the palm) and the hand
//! state in, through the adapter into the pure [`PlannerCore`], the tags, markers and task
//! segments out; the give-up and resend rules and what is logged once are pure
//! ([`super::give_up`], [`super::resend`], [`super::log`]).

use super::adapter::intake::PlannerIntake;
use super::adapter::{self, markers};
use super::core::{PlanError, PlannerCore, Segment};
use super::give_up::GiveUpRule;
use super::log::{FailureRun, GraspSide};
use super::resend::ResendRule;
use super::{params, setup};
use crate::msgs::cds_reach_msgs::{DsState, ObjectEstimates, ObstacleTags, TaskSegment};
use crate::msgs::sensor_msgs::JointState;
use crate::msgs::visualization_msgs::MarkerArray;
use crate::robot::Icub;
use crate::ros::{spin::spin_every, NodeShell, ParamSource, QosPreset};
use crate::types::Gains;

/// Runs the node until shutdown.
pub fn run() -> anyhow::Result<()> {
    let mut shell = NodeShell::start("forward_planner", params::specs())?;
    let path = |name: &str| crate::paths::resolve(&shell.param_string(name));
    let predictor =
        setup::predictor(&path("gaze_model"), &path("eye_arm_model"), &path("arm_model"), Gains::default())?;
    let icub = Icub::load_default()?;
    let mut core = PlannerCore::new(params::settings(&shell)?, predictor, crate::plan::IkArm::new(&icub)?);
    let mut intake = PlannerIntake::new(params::intake(&shell)?, icub.right_reach_chain()?);
    let mut objects_in = shell.inbox::<ObjectEstimates>("vision/objects", QosPreset::Command)?;
    let mut joints_in = shell.inbox::<JointState>("icub/joint_states", QosPreset::SensorData)?;
    let mut hand_in = shell.inbox::<DsState>("cds/hand_state", QosPreset::Command)?;
    let tags_pub = shell.publisher::<ObstacleTags>("planner/obstacles", QosPreset::LatchedState)?;
    let markers_pub = shell.publisher::<MarkerArray>("planner/markers", QosPreset::LatchedState)?;
    let segment_pub = shell.publisher::<TaskSegment>("planner/segment", QosPreset::LatchedState)?;
    let mut failures = FailureRun::default();
    let mut give_up = GiveUpRule::new(shell.param_f64("target_timeout"), shell.param_f64("unreachable_timeout"));
    let mut grasp_side = GraspSide::default();
    // the last segment sent, sent again while nothing changes
    let mut resend = ResendRule::every(shell.param_f64("segment_resend_period"));
    let send = |segment: Segment, shell: &NodeShell, resend: &mut ResendRule<Segment>| {
        let _ = segment_pub.publish(adapter::segment(&segment, shell.now()));
        resend.sent(shell.now_ns(), segment);
    };
    let period = std::time::Duration::from_secs_f64(1.0 / shell.param_f64("rate_hz"));

    spin_every(&mut shell, period, |shell| {
        if let Some(o) = objects_in.latest() {
            intake.objects(o);
        }
        joints_in.drain(|js, _| intake.joint_state(&js));
        if let Some(h) = hand_in.latest() {
            intake.hand_state(&h);
        }
        let objects = intake.seen();
        let inputs = intake.inputs(&objects);
        let outcome = core.step(&inputs);
        if let Some(reason) = give_up.observe(shell.now_ns(), outcome.as_ref().err()) {
            tracing::warn!("reach stopped: {reason}");
            send(core.stop(reason, intake.palm()), shell, &mut resend);
        }
        match outcome {
            Ok(out) => {
                let now = shell.now();
                if let Some(plan) = &out.plan {
                    if let Some(said) = grasp_side.changed(&plan.grasp) {
                        tracing::info!("{said}");
                    }
                    let _ = tags_pub.publish(adapter::obstacles(plan, now));
                    let _ = markers_pub.publish(markers::markers(plan, now));
                }
                if let Some(seg) = &out.segment {
                    tracing::info!(
                        "segment {}: {:?} {} → palm {}",
                        seg.index,
                        seg.kind,
                        seg.visual_target,
                        seg.palm_goal
                    );
                    send(seg.clone(), shell, &mut resend);
                }
                failures.succeeded();
            }
            Err(err) => {
                if failures.first_of_its_kind(&err) {
                    match err {
                        PlanError::NoTarget(_) => tracing::info!("{err}"),
                        _ => tracing::warn!("{err}"),
                    }
                }
            }
        }
        if let Some(seg) = resend.due(shell.now_ns()) {
            let _ = segment_pub.publish(adapter::segment(seg, shell.now()));
        }
        Ok(true)
    })
}
