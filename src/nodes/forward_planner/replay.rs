//! The planner's core run on a recorded bag instead of the network: the bag's
//! `/vision/objects`, `/icub/joint_states` and `/cds/hand_state` go through the node's own
//! [`PlannerIntake`] in their recorded order, and the core steps at the node's `rate_hz` on
//! the bag's clock (log time), with the node's give-up rule. What it makes is the segments the
//! node would have sent for these inputs; beside them, the segments the node did send.
//!
//! The live node steps on its own timer while the inputs arrive, so a replay is close to the
//! recording, not equal to it; two replays of one bag are equal, which is what a change meant
//! to keep behaviour is checked with.

use std::path::Path;

use super::adapter::intake::PlannerIntake;
use super::core::{PlannerCore, Segment};
use super::give_up::GiveUpRule;
use super::{params, setup};
use crate::bag::{BagError, BagReader};
use crate::msgs::cds_reach_msgs::{DsState, ObjectEstimates, TaskSegment};
use crate::msgs::sensor_msgs::JointState;
use crate::robot::Icub;
use crate::ros::ParamSource;
use crate::types::Gains;

/// One segment, when it was made (s from the bag's first message).
#[derive(Debug, Clone, PartialEq)]
pub struct TimedSegment {
    pub time: f64,
    pub segment: Segment,
}

/// What a replay made, and what the bag holds.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Replay {
    /// The core's new or changed segments (not the periodic resends).
    pub replayed: Vec<TimedSegment>,
    /// `/planner/segment` as recorded (resends included).
    pub recorded: Vec<TimedSegment>,
    /// Planner cycles run.
    pub cycles: u64,
}

/// Why a bag cannot be replayed.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    #[error(transparent)]
    Bag(#[from] BagError),
    #[error(
        "the bag has no `{0}`: the planner's inputs are `/vision/objects`, `/icub/joint_states`, `/cds/hand_state`"
    )]
    MissingTopic(&'static str),
    #[error("rate_hz must be > 0, got {0}")]
    Rate(f64),
    #[error("the planner: {0:#}")]
    Planner(#[from] anyhow::Error),
}

/// Replays `bag` through a planner built from `params` (the node's parameters).
pub fn replay(bag: &Path, params: &impl ParamSource) -> Result<Replay, ReplayError> {
    let reader = BagReader::open(bag)?;
    for topic in ["/vision/objects", "/icub/joint_states"] {
        let topics = &reader.metadata.topics_with_message_count;
        if !topics.iter().any(|t| t.topic_metadata.name == topic && t.message_count > 0) {
            return Err(ReplayError::MissingTopic(topic));
        }
    }
    let rate = params.param_f64("rate_hz");
    if !(rate > 0.0 && rate.is_finite()) {
        return Err(ReplayError::Rate(rate));
    }
    let period_ns = (1e9 / rate) as u64;
    let path = |name: &str| crate::paths::resolve(&params.param_string(name));
    let predictor =
        setup::predictor(&path("gaze_model"), &path("eye_arm_model"), &path("arm_model"), Gains::default())?;
    let icub = Icub::load_default().map_err(anyhow::Error::from)?;
    let arm = crate::plan::IkArm::new(&icub)?;
    let mut core = PlannerCore::new(params::settings(params)?, predictor, arm);
    let chain = icub.right_reach_chain().map_err(anyhow::Error::from)?;
    let mut intake = PlannerIntake::new(params::intake(params)?, chain);
    let mut give_up = GiveUpRule::new(params.param_f64("target_timeout"), params.param_f64("unreachable_timeout"));

    let mut out = Replay::default();
    let mut start = None::<u64>;
    let mut next_cycle = 0u64;
    let seconds = |t: u64, start: u64| t.saturating_sub(start) as f64 * 1e-9;
    for message in reader.stream()? {
        let message = message?;
        let t = message.log_time_ns;
        let t0 = *start.get_or_insert(t);
        if next_cycle == 0 {
            next_cycle = t0 + period_ns;
        }
        while t >= next_cycle {
            let objects = intake.seen();
            let outcome = core.step(&intake.inputs(&objects));
            let time = seconds(next_cycle, t0);
            if let Some(reason) = give_up.observe(next_cycle as i64, outcome.as_ref().err()) {
                out.replayed.push(TimedSegment { time, segment: core.stop(reason, intake.palm()) });
            }
            if let Some(segment) = outcome.ok().and_then(|o| o.segment) {
                out.replayed.push(TimedSegment { time, segment });
            }
            out.cycles += 1;
            next_cycle += period_ns;
        }
        match message.topic.as_str() {
            "/vision/objects" => message.decode::<ObjectEstimates>().map(|o| intake.objects(o)),
            "/icub/joint_states" => message.decode::<JointState>().map(|js| intake.joint_state(&js)),
            "/cds/hand_state" => message.decode::<DsState>().map(|h| intake.hand_state(&h)),
            "/planner/segment" => message
                .decode::<TaskSegment>()
                .and_then(|s| crate::nodes::ds_node::adapter::segment(&s))
                .map(|segment| out.recorded.push(TimedSegment { time: seconds(t, t0), segment })),
            _ => None,
        };
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bag::metadata::qos_entry;
    use crate::bag::BagWriter;
    use crate::msgs::cds_reach_msgs::ObjectEstimate;
    use crate::msgs::geometry_msgs::Point;
    use crate::plan::passing::MARGIN;
    use crate::robot::names;
    use crate::ros::raw::to_raw;
    use crate::ros::{shell::resolve_parameters, ParamTable, RosArgs};
    use crate::sim::Scene;
    use crate::types::SegmentKind;

    fn defaults() -> ParamTable {
        ParamTable::new(resolve_parameters(&params::specs(), &RosArgs::default(), "/", "forward_planner").unwrap())
    }

    /// The default scene seen for 2 s with the arm at its start posture (vision's points
    /// `silhouette_offset` above the glasses' centres), and `joints` or not.
    fn write_bag(folder: &Path, joints: bool) {
        let scene = Scene::load(&crate::paths::resolve("config/scenes/default.yaml")).unwrap();
        let table = defaults();
        let lift = table.param_f64("silhouette_offset");
        let mut w = BagWriter::create(folder).unwrap();
        w.add_topic("/icub/joint_states", "sensor_msgs/msg/JointState", qos_entry(true, false, 10)).unwrap();
        w.add_topic("/vision/objects", "cds_reach_msgs/msg/ObjectEstimates", qos_entry(true, false, 10)).unwrap();
        let estimates = ObjectEstimates {
            objects: scene
                .objects
                .iter()
                .map(|o| ObjectEstimate {
                    label: o.name.clone(),
                    status: ObjectEstimate::STATUS_OK,
                    seen_right: true,
                    position: Point::new(o.xy[0], o.xy[1], scene.table.top_z() + 0.5 * o.shape.height() + lift),
                    ..Default::default()
                })
                .collect(),
            ..Default::default()
        };
        let reach = names::right_reach();
        let js = JointState {
            name: reach.iter().map(|n| n.to_string()).collect(),
            position: reach.iter().map(|n| scene.posture.get(*n).copied().unwrap_or(0.0)).collect(),
            ..Default::default()
        };
        let ms = 1_000_000u64;
        for k in 0..200u64 {
            if k % 3 == 0 {
                w.write("/vision/objects", 1_000 * ms + k * 10 * ms, &to_raw(&estimates).unwrap().0).unwrap();
            }
            if joints {
                w.write("/icub/joint_states", 1_000 * ms + k * 10 * ms, &to_raw(&js).unwrap().0).unwrap();
            }
        }
        w.finish().unwrap();
    }

    #[test]
    fn a_replayed_bag_of_the_default_scene_makes_a_via_segment_round_the_obstacle_and_twice_the_same() {
        let dir = tempfile::tempdir().unwrap();
        let bag = dir.path().join("bag");
        write_bag(&bag, true);
        let first = replay(&bag, &defaults()).unwrap();
        // 2 s of inputs at the default 50 Hz
        assert!((95..=100).contains(&first.cycles), "{} cycles", first.cycles);
        let s = &first.replayed.first().expect("a segment").segment;
        assert_eq!((s.kind, s.visual_target.as_str()), (SegmentKind::Via, "obstacle"), "{s:?}");
        // the gaze goes to the obstacle where vision put it (the volume centre), the palm beside it
        let (o, g) = (s.visual_target_position, s.palm_goal);
        assert!((o.x + 0.25).abs() < 1e-9 && (o.y - 0.10).abs() < 1e-9, "{o}");
        assert!((g - o).norm() > MARGIN, "{g} {o}");
        assert_eq!(first, replay(&bag, &defaults()).unwrap());
    }

    #[test]
    fn a_bag_without_the_joint_states_is_refused_by_name() {
        let dir = tempfile::tempdir().unwrap();
        let bag = dir.path().join("bag");
        write_bag(&bag, false);
        let err = replay(&bag, &defaults()).unwrap_err();
        assert!(matches!(err, ReplayError::MissingTopic("/icub/joint_states")), "{err}");
    }
}
