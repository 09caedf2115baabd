//! One synthesised reach-and-grasp of the iCub scene (see `synthesis` for the model).

use crate::types::HAND_DOF;
use nalgebra::{Point3, Vector2};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::human::{self, minimum_jerk, normal};
use super::scene_setup::SceneSetup;
use super::SynthesisError;
use crate::data::demonstration::{GazeTarget, Sample, Segment, Trial};
use crate::plan::{tag_objects, CollisionKind, TaggingParams};
use crate::robot::grasp::Grasp;
use crate::robot::grasp::{HAND_GRASP, HAND_OPEN};
use crate::robot::icub::REACH_DOF;
use crate::robot::rest_posture::POSTURE_JOINTS;
use crate::robot::solve::gaze::{GazeKinematics, HeadJoints};
use crate::robot::IkSolver;
use crate::types::PinholeCamera;

/// What stays the same across one simulated person's trials.
#[derive(Debug, Clone, PartialEq)]
pub struct Subject {
    pub id: usize,
    /// Factor on the mean movement time.
    pub speed: f64,
    pub safety_distance: f64,
    /// The person's grasp of the glass.
    pub grasp: [f64; HAND_DOF],
    /// Offsets of the preferred posture (torso pitch, yaw, shoulder abduction, flexion).
    pub rest_offset: [f64; 4],
    /// Palm distance from its goal at which the hand begins to close [m].
    pub closure_distance: f64,
}

impl Subject {
    pub fn draw(id: usize, rng: &mut ChaCha8Rng) -> Subject {
        let speed = normal(rng, 1.0, human::SUBJECT_SPEED_SD).clamp(0.7, 1.3);
        let safety_distance = normal(rng, human::SAFETY_DISTANCE.0, human::SAFETY_DISTANCE.1).max(0.05);
        let grasp = HAND_GRASP.map(|g| (g + normal(rng, 0.0, human::GRASP_SD)).max(0.0));
        let rest_offset = human::REST_SD.map(|sd| normal(rng, 0.0, sd));
        let closure_distance = normal(rng, human::CLOSURE_DISTANCE.0, human::CLOSURE_DISTANCE.1).clamp(0.008, 0.016);
        Subject { id, speed, safety_distance, grasp, rest_offset, closure_distance }
    }
}

/// The kinematics a trial is made with: the iCub's own (one URDF), so that every recorded
/// configuration is one the robot can take.
pub struct Body {
    pub ik: IkSolver<REACH_DOF>,
    pub gaze: GazeKinematics,
    pub camera: PinholeCamera,
    /// Samples per second.
    pub rate_hz: f64,
}

/// The palm's way: one minimum-jerk movement, or two superposed ones through a via point.
struct PalmPlan {
    start: Point3<f64>,
    via: Option<(Point3<f64>, f64, f64)>, // (via point, end of the first, duration of the first)
    goal: Point3<f64>,
    onset: f64,
    duration: f64,
}

impl PalmPlan {
    fn at(&self, t: f64) -> Point3<f64> {
        let s = |t0: f64, d: f64| minimum_jerk((t - t0) / d);
        match self.via {
            None => self.start + (self.goal - self.start) * s(self.onset, self.duration),
            Some((v, end1, d1)) => {
                let d2 = self.onset + self.duration - (end1 - human::SUBMOVEMENT_OVERLAP.0 * d1);
                let start2 = self.onset + self.duration - d2;
                self.start + (v - self.start) * s(end1 - d1, d1) + (self.goal - v) * s(start2, d2)
            }
        }
    }

    fn end(&self) -> f64 {
        self.onset + self.duration
    }
}

/// A saccade of the gaze to a new target: starts at `t0`, lasts `duration`, begins with the
/// retinal error `e0`.
#[derive(Debug, Clone, Copy)]
struct Saccade {
    t0: f64,
    duration: f64,
    e0: Vector2<f64>,
    to: GazeTarget,
}

/// Hold after the grasp [s]: the trial's last samples at rest.
const HOLD: f64 = 0.3;

/// Synthesises one trial of `subject` in `scene`.
pub fn synthesise_trial(
    body: &Body,
    scene: &SceneSetup,
    subject: &Subject,
    rng: &mut ChaCha8Rng,
    name: String,
) -> Result<Trial, SynthesisError> {
    // the glass is placed by hand: a centimetre either way
    let jitter = Point3::new(rng.random_range(-0.01..0.01), rng.random_range(-0.01..0.01), 0.0).coords;
    let target = scene.target.centre + jitter;
    let target_volume = scene.target_volume_centre + jitter;
    let goal = Grasp::default().palm_goal(&target_volume);
    let q0 = scene.start_posture;
    let start = Point3::from(body.ik.chain.fk(&q0).translation.vector);

    // the forward model of the seed: the straight reach, and whether it meets the obstacle
    let params = TaggingParams { safety_distance: subject.safety_distance, margin: scene.margin, ..Default::default() };
    let path: Vec<Point3<f64>> = (0..=50).map(|i| start + (goal - start) * (i as f64 / 50.0)).collect();
    let via = match &scene.obstacle {
        Some(o) => {
            let mut target_cyl = scene.target;
            target_cyl.centre = target;
            let tags = tag_objects(&path, &[target_cyl, *o], Some(0), &params)?;
            tags.first().filter(|t| t.kind != CollisionKind::None).and_then(|t| t.via_point)
        }
        None => None,
    };
    let fixation_probability = match (scene.human_position, &scene.obstacle) {
        (Some(n), Some(_)) => human::OBSTACLE_FIXATED[n - 1],
        (None, Some(_)) if via.is_some() => 1.0,
        _ => 0.0,
    };
    let fixates_obstacle = rng.random_range(0.0..1.0) < fixation_probability;

    // timing (seconds from the trial's start)
    let duration = human::MOVEMENT_TIME * subject.speed * normal(rng, 1.0, human::TRIAL_SPEED_SD).clamp(0.8, 1.2);
    let gaze_onset = 0.1;
    let onset = gaze_onset + rng.random_range(human::GAZE_LEAD_ONSET.0..human::GAZE_LEAD_ONSET.1);
    let via = via.map(|v| {
        let (l1, l2) = ((v - start).norm(), (goal - v).norm());
        let d1 = duration * (l1 / (l1 + l2)).clamp(0.3, 0.6);
        (v, onset + d1, d1)
    });
    let plan = PalmPlan { start, via, goal, onset, duration };
    let dt = 1.0 / body.rate_hz;
    let n = ((plan.end() + HOLD) / dt).ceil() as usize + 1;
    let times: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
    // the palm passes the obstacle where it comes nearest its via point
    let pass_time = via.map(|(v, _, _)| {
        times
            .iter()
            .copied()
            .min_by(|a, b| (plan.at(*a) - v).norm().total_cmp(&(plan.at(*b) - v).norm()))
            .unwrap_or(0.0)
    });

    // the hand: relaxed → open for passing (or until the palm comes within the closure
    // distance) → closing with the palm's distance → the grasp on arrival
    let relaxed: [f64; HAND_DOF] = std::array::from_fn(|j| HAND_OPEN[j] + 0.3 * (subject.grasp[j] - HAND_OPEN[j]));
    let target_start = pass_time.unwrap_or(onset);
    let closure = subject.closure_distance;
    let distance = |t: f64| (plan.at(t) - goal).norm();
    let peak = times.iter().copied().find(|&t| t > target_start && distance(t) <= closure).unwrap_or(plan.end());
    let open_by = pass_time.unwrap_or(peak);
    // the fingers do not move in lockstep: each starts late by its own part of the opening
    // (of its time) or of the closing (of the closure distance), and all arrive together
    let lag: [f64; HAND_DOF] = std::array::from_fn(|_| rng.random_range(0.0..human::FINGER_LAG_MAX));
    let grasp: [f64; HAND_DOF] = subject.grasp.map(|g| (g + normal(rng, 0.0, human::GRASP_TRIAL_SD)).max(0.0));
    let staggered = |s: f64, j: usize| minimum_jerk((s - lag[j]) / (1.0 - lag[j]));
    let hand_at = |t: f64| -> [f64; HAND_DOF] {
        if t < peak {
            let s = (t - onset) / (open_by - onset);
            std::array::from_fn(|j| relaxed[j] + (HAND_OPEN[j] - relaxed[j]) * staggered(s, j))
        } else {
            let s = 1.0 - distance(t).min(closure) / closure;
            std::array::from_fn(|j| HAND_OPEN[j] + (grasp[j] - HAND_OPEN[j]) * staggered(s, j))
        }
    };

    // the gaze: on the hand, then (if fixated) the obstacle until it leaves ahead of the arm, then the target
    let mut saccades: Vec<(Saccade, Point3<f64>)> = Vec::new();
    let mut leave = gaze_onset;
    if let (true, Some(o)) = (fixates_obstacle, &scene.obstacle) {
        saccades.push((
            Saccade { t0: gaze_onset, duration: 0.0, e0: Vector2::zeros(), to: GazeTarget::Obstacle },
            o.centre,
        ));
        let lead = human::GAZE_EXIT_LEAD.draw(rng, 0.0);
        let first_fixation = human::OBSTACLE_FIXATION.draw(rng, human::MIN_FIXATION);
        leave = pass_time.map_or(onset + 0.3 * duration, |p| p - lead).max(gaze_onset + 0.05 + first_fixation);
    }
    saccades.push((Saccade { t0: leave, duration: 0.0, e0: Vector2::zeros(), to: GazeTarget::Target }, target));

    let mut q = q0;
    let mut q_rest = q0;
    for (k, &j) in POSTURE_JOINTS.iter().enumerate() {
        q_rest[j] += subject.rest_offset[k];
    }
    q_rest = body.ik.chain.clamp(&q_rest);
    let mut head = HeadJoints::REST;
    let mut fixated_point = start;
    let mut next_saccade = 0;
    let mut current: Option<Saccade> = None;
    let mut samples = Vec::with_capacity(n);
    let fixation_tolerance = 1e-3;
    for &t in &times {
        let palm_goal = plan.at(t);
        let outcome = body.ik.solve(&palm_goal, &q, &q_rest);
        if outcome.distance() > 0.01 {
            return Err(SynthesisError::Unreachable { trial: name, distance: outcome.distance() });
        }
        q = *outcome.q();
        let palm = Point3::from(body.ik.chain.fk(&q).translation.vector);
        let torso = [q[0], q[1], q[2]];
        // a saccade starts: its retinal error is the new target seen from the old fixation
        if let Some((s, to)) = saccades.get(next_saccade).copied().filter(|(s, _)| t >= s.t0) {
            head = body.gaze.fixate(&torso, &fixated_point, &head, fixation_tolerance).head;
            let right = body.gaze.cameras(&torso, &head).right;
            let e0 = body
                .camera
                .project(&right.inverse_transform_point(&to))
                .map(|p| p - body.camera.principal_point())
                .ok_or_else(|| SynthesisError::OutOfView { trial: name.clone() })?;
            let amplitude_deg = (e0.norm() / body.camera.fx).atan().to_degrees();
            current = Some(Saccade { e0, duration: human::saccade_duration(amplitude_deg), ..s });
            fixated_point = to;
            next_saccade += 1;
        }
        let (gaze_target, gaze) = match current {
            None => (GazeTarget::Hand, Vector2::zeros()),
            Some(s) => (s.to, s.e0 * (1.0 - minimum_jerk((t - s.t0) / s.duration))),
        };
        let noise =
            Vector2::new(normal(rng, 0.0, human::FIXATION_NOISE_PX), normal(rng, 0.0, human::FIXATION_NOISE_PX));
        let gaze = gaze + noise;
        let segment = match pass_time {
            Some(p) if t < p => Segment::Via,
            _ => Segment::Target,
        };
        samples.push(Sample {
            t,
            segment,
            gaze_target,
            gaze: [gaze.x, gaze.y],
            palm: [palm.x, palm.y, palm.z],
            hand: hand_at(t),
            posture: POSTURE_JOINTS.map(|j| q[j]),
            target: [target.x, target.y, target.z],
            obstacle: scene.obstacle.as_ref().map(|o| [o.centre.x, o.centre.y, o.centre.z]),
        });
    }
    Ok(Trial { name, samples })
}
