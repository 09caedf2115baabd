//! A bag recorded from the running suite as an eye–arm–hand demonstration
//! (docs/demonstration_format.md): one trial per bag, a sample per `/cds/eye_state`
//! message once every input has been heard, until the lift or a stop.
//!
//! From the robot's own readings, so that a bag of the real robot imports the same way:
//! the palm by forward kinematics of the measured torso and arm joints (the URDF of the
//! kinematics), the hand and posture joints from `/icub/joint_states`, the gaze's retinal
//! error and the objects from `/vision/objects` (the current visual target's measured
//! retinal error; the target's and the obstacle's last fresh positions), the segment and
//! the gaze target from `/planner/segment` (via and approach points are `via`, the grasp is
//! `target`; before the first segment the gaze is on the hand).

use std::path::Path;

use nalgebra::SVector;

use crate::bag::reader::BagReader;
use crate::data::demonstration::{GazeTarget, Recording, Sample, Segment, Trial};
use crate::msgs::cds_reach_msgs::{DsState, ObjectEstimate, ObjectEstimates, TaskSegment};
use crate::msgs::sensor_msgs::JointState;
use crate::robot::icub::REACH_DOF;
use crate::robot::{names, FixedChain};

/// Why a bag gives no demonstration.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    #[error(transparent)]
    Bag(#[from] crate::bag::error::BagError),
    #[error(transparent)]
    Kinematics(#[from] crate::robot::KinError),
    #[error("{bag}: no sample: {missing} never heard before the lift")]
    Incomplete { bag: String, missing: String },
}

/// Least time between two samples [s].
const MIN_SAMPLE_STEP: f64 = 1e-3;

/// The label the suite gives its target object.
const TARGET_LABEL: &str = "target";

/// What has been heard so far.
#[derive(Default)]
struct Latest {
    joints: std::collections::BTreeMap<String, f64>,
    segment: Option<TaskSegment>,
    objects: Vec<ObjectEstimate>,
    target: Option<[f64; 3]>,
    obstacle: Option<[f64; 3]>,
}

impl Latest {
    fn joint(&self, name: &str) -> Option<f64> {
        self.joints.get(name).copied()
    }
}

/// Reads one bag folder into a one-trial recording named after the folder.
pub fn import_bag(folder: &Path, chain: &FixedChain<REACH_DOF>) -> Result<Recording, ImportError> {
    let reader = BagReader::open(folder)?;
    let bag = folder.display().to_string();
    let mut latest = Latest::default();
    let mut samples: Vec<Sample> = Vec::new();
    let mut t0: Option<u64> = None;
    let mut eye_states = 0usize;
    for m in reader.stream()? {
        let m = m?;
        match m.topic.as_str() {
            "/icub/joint_states" => {
                if let Some(js) = m.decode::<JointState>() {
                    for (n, p) in js.name.iter().zip(&js.position) {
                        if p.is_finite() {
                            latest.joints.insert(n.clone(), *p);
                        }
                    }
                }
            }
            "/planner/segment" => {
                if let Some(s) = m.decode::<TaskSegment>() {
                    if s.final_segment || s.kind == TaskSegment::KIND_STOP {
                        break; // the reach is over: the lift or a stop is no demonstration
                    }
                    latest.segment = Some(s);
                }
            }
            "/vision/objects" => {
                if let Some(o) = m.decode::<ObjectEstimates>() {
                    for e in o.objects.iter().filter(|e| e.status == ObjectEstimate::STATUS_OK) {
                        let p = [e.position.x, e.position.y, e.position.z];
                        if p.iter().all(|v| v.is_finite()) {
                            if e.label == TARGET_LABEL {
                                latest.target = Some(p);
                            } else {
                                latest.obstacle = Some(p);
                            }
                        }
                    }
                    latest.objects = o.objects;
                }
            }
            "/cds/eye_state" => {
                eye_states += 1;
                if m.decode::<DsState>().is_none() {
                    continue;
                }
                let t0 = *t0.get_or_insert(m.log_time_ns);
                if let Some(s) = sample(&latest, chain, m.log_time_ns.saturating_sub(t0) as f64 * 1e-9) {
                    // messages that arrive together are one sample (1 ms apart at least)
                    if samples.last().is_none_or(|l| s.t >= l.t + MIN_SAMPLE_STEP) {
                        samples.push(s);
                    }
                }
            }
            _ => {}
        }
    }
    if samples.len() < 3 {
        let mut missing = Vec::new();
        if eye_states == 0 {
            missing.push("/cds/eye_state");
        }
        if latest.joints.is_empty() {
            missing.push("/icub/joint_states");
        }
        if latest.target.is_none() {
            missing.push("a fresh target on /vision/objects");
        }
        if missing.is_empty() {
            missing.push("enough samples");
        }
        return Err(ImportError::Incomplete { bag, missing: missing.join(", ") });
    }
    // a demo run's bag is `<run>/bag`: the run names the trial
    let named = if folder.file_name().is_some_and(|n| n == "bag") { folder.parent().unwrap_or(folder) } else { folder };
    let name = named.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "bag".into());
    Ok(Recording { source: bag, trials: vec![Trial { name, samples }] })
}

/// One sample from what has been heard, if everything has.
fn sample(latest: &Latest, chain: &FixedChain<REACH_DOF>, t: f64) -> Option<Sample> {
    let reach: Vec<f64> =
        names::TORSO.iter().chain(names::RIGHT_ARM.iter()).map(|n| latest.joint(n)).collect::<Option<_>>()?;
    let q = SVector::<f64, REACH_DOF>::from_column_slice(&reach);
    let palm = chain.fk(&q).translation.vector;
    let hand: Vec<f64> = names::RIGHT_HAND.iter().map(|n| latest.joint(n)).collect::<Option<_>>()?;
    let posture = ["torso_pitch", "torso_yaw", "r_shoulder_roll", "r_shoulder_pitch"].map(|n| latest.joint(n));
    let [Some(p0), Some(p1), Some(p2), Some(p3)] = posture else { return None };
    let target = latest.target?;
    let (segment, gaze_target, label) = match &latest.segment {
        None => (Segment::Target, GazeTarget::Hand, None),
        Some(s) => {
            let segment = if s.kind == TaskSegment::KIND_VIA_POINT || s.kind == TaskSegment::KIND_APPROACH {
                Segment::Via
            } else {
                Segment::Target
            };
            let gaze = if s.visual_target_label == TARGET_LABEL { GazeTarget::Target } else { GazeTarget::Obstacle };
            (segment, gaze, Some(s.visual_target_label.as_str()))
        }
    };
    // the measured retinal error of what the gaze is bound for (0 on the hand: fixated)
    let gaze = match label {
        None => [0.0, 0.0],
        Some(l) => {
            let e = latest.objects.iter().find(|o| o.label == l && o.status == ObjectEstimate::STATUS_OK)?;
            e.retinal_error
        }
    };
    let mut hand_a = [0.0; 9];
    hand_a.copy_from_slice(&hand);
    Some(Sample {
        t,
        segment,
        gaze_target,
        gaze,
        palm: [palm.x, palm.y, palm.z],
        hand: hand_a,
        posture: [p0, p1, p2, p3],
        target,
        obstacle: latest.obstacle,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bag::metadata::qos_entry;
    use crate::bag::writer::BagWriter;
    use crate::msgs::geometry_msgs::Point;
    use crate::robot::Icub;
    use crate::ros::raw::to_raw;

    fn write_bag(folder: &Path, with_joints: bool) {
        let mut w = BagWriter::create(folder).unwrap();
        for (topic, ty) in [
            ("/icub/joint_states", "sensor_msgs/msg/JointState"),
            ("/vision/objects", "cds_reach_msgs/msg/ObjectEstimates"),
            ("/planner/segment", "cds_reach_msgs/msg/TaskSegment"),
            ("/cds/eye_state", "cds_reach_msgs/msg/DsState"),
        ] {
            w.add_topic(topic, ty, qos_entry(true, false, 10)).unwrap();
        }
        let ms = 1_000_000u64;
        let joints: Vec<String> = names::TORSO
            .iter()
            .chain(names::RIGHT_ARM.iter())
            .chain(names::RIGHT_HAND.iter())
            .map(|s| s.to_string())
            .collect();
        let segment = |kind: u8, label: &str, last: bool| TaskSegment {
            kind,
            visual_target_label: label.into(),
            final_segment: last,
            ..Default::default()
        };
        w.write(
            "/planner/segment",
            5 * ms,
            &to_raw(&segment(TaskSegment::KIND_VIA_POINT, "obstacle", false)).unwrap().0,
        )
        .unwrap();
        w.write("/planner/segment", 300 * ms, &to_raw(&segment(TaskSegment::KIND_TARGET, "target", false)).unwrap().0)
            .unwrap();
        w.write("/planner/segment", 450 * ms, &to_raw(&segment(TaskSegment::KIND_TARGET, "target", true)).unwrap().0)
            .unwrap();
        for i in 0..60u64 {
            let t = i * 10 * ms;
            if with_joints {
                let js = JointState {
                    name: joints.clone(),
                    position: vec![0.1 + 0.001 * i as f64; joints.len()],
                    ..Default::default()
                };
                w.write("/icub/joint_states", t + 1, &to_raw(&js).unwrap().0).unwrap();
            }
            let estimate = |label: &str, x: f64, err: [f64; 2]| ObjectEstimate {
                label: label.into(),
                status: ObjectEstimate::STATUS_OK,
                retinal_error: err,
                position: Point { x, y: 0.0, z: 0.0 },
                ..Default::default()
            };
            let objects = ObjectEstimates {
                objects: vec![estimate("target", -0.27, [5.0, -3.0]), estimate("obstacle", -0.25, [40.0, 2.0])],
                ..Default::default()
            };
            w.write("/vision/objects", t + 2, &to_raw(&objects).unwrap().0).unwrap();
            w.write("/cds/eye_state", t + 3, &to_raw(&DsState::default()).unwrap().0).unwrap();
        }
        w.finish().unwrap();
    }

    #[test]
    fn a_suite_bag_becomes_one_trial_of_the_reach_up_to_the_lift() {
        let dir = tempfile::tempdir().unwrap();
        let bag = dir.path().join("run_1").join("bag");
        std::fs::create_dir_all(bag.parent().unwrap()).unwrap();
        write_bag(&bag, true);
        let chain = Icub::load_default().unwrap().right_reach_chain().unwrap();
        let rec = import_bag(&bag, &chain).unwrap();
        assert_eq!(rec.trials.len(), 1);
        let trial = &rec.trials[0];
        assert_eq!(trial.name, "run_1", "the run folder names the trial");
        let s = &trial.samples;
        assert_eq!(s.len(), 45, "one sample per eye state until the lift at 450 ms");
        assert!(s.windows(2).all(|w| w[1].t > w[0].t));
        assert_eq!(s[0].gaze_target, GazeTarget::Hand, "before the first segment the gaze is on the hand");
        assert_eq!((s[1].segment, s[1].gaze_target, s[1].gaze), (Segment::Via, GazeTarget::Obstacle, [40.0, 2.0]));
        let last = s.last().unwrap();
        assert_eq!((last.segment, last.gaze_target, last.gaze), (Segment::Target, GazeTarget::Target, [5.0, -3.0]));
        let q = SVector::<f64, REACH_DOF>::repeat(0.1 + 0.001 * 44.0);
        let fk = chain.fk(&q).translation.vector;
        assert!((0..3).all(|j| (last.palm[j] - fk[j]).abs() < 1e-9), "the palm by forward kinematics");
        assert_eq!(last.target, [-0.27, 0.0, 0.0]);
        assert_eq!(last.obstacle, Some([-0.25, 0.0, 0.0]));
        // it reads back as a demonstration file
        let file = dir.path().join("d.csv");
        crate::data::demonstration::write_recording(&rec, &file).unwrap();
        assert_eq!(crate::data::demonstration::read_recording(&file).unwrap().n_samples(), 45);
    }

    #[test]
    fn a_bag_without_joint_states_names_what_is_missing() {
        let dir = tempfile::tempdir().unwrap();
        let bag = dir.path().join("b");
        write_bag(&bag, false);
        let chain = Icub::load_default().unwrap().right_reach_chain().unwrap();
        let e = import_bag(&bag, &chain).unwrap_err().to_string();
        assert!(e.contains("/icub/joint_states") && e.contains("never heard"), "{e}");
    }
}
