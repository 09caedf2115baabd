//! Human-like eye–arm–hand demonstrations for the iCub scene, for training the CDS models
//! when no recordings of people are at hand (issue: demonstrations and learned models).
//!
//! Each simulated subject has a speed, a safety distance, a grasp and a preferred posture
//! of their own; each trial of a scene:
//! * predicts the straight reach and tags the obstacle with the forward planner's geometry
//!   (seed 002 §3.2: the obstacle becomes an intermediary target, passed at the subject's
//!   safety distance on the planner's side);
//! * moves the palm with one minimum-jerk movement (bell-shaped speed, seed 002 Fig. 4), or
//!   two superposed ones through the via point (a speed minimum at the obstacle; seed 000's
//!   via-posture detour superimposed on the reach);
//! * moves the gaze first: on the hand at the start (§2.2), a saccade to the obstacle when
//!   the person fixates it (Fig. 3b), held there until it leaves ahead of the arm (§2.6.4),
//!   then a saccade to the target; the retinal error is the new target seen in the right
//!   camera from the old fixation, closed along the main sequence;
//! * opens the hand for passing, peaks the aperture before contact and closes on the target
//!   as the palm arrives;
//! * takes every posture from the iCub's own palm IK (the URDF of the simulator), pulled to
//!   the subject's preferred posture: every recorded configuration is reachable.
//!
//! Every number's source is in `human`. Seeded: the same seed gives the same recording.

pub mod human;
pub mod scene_setup;
pub mod trial;

use std::path::PathBuf;

use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::data::demonstration::Recording;
use crate::robot::solve::gaze::GazeKinematics;
use crate::robot::{Icub, IkSettings, IkSolver, KinError, OrientationTask};
use crate::types::PinholeCamera;
use scene_setup::SceneSource;
use trial::{synthesise_trial, Body, Subject};

/// What can stop a synthesis.
#[derive(Debug, thiserror::Error)]
pub enum SynthesisError {
    #[error(transparent)]
    Scene(#[from] crate::sim::error::SimError),
    #[error(transparent)]
    Kinematics(#[from] KinError),
    #[error("scene {scene} has no object with the target role")]
    NoTarget { scene: String },
    #[error("planner geometry: {0}")]
    Geometry(#[from] crate::plan::TaggingError),
    #[error("trial {trial}: the palm way leaves the iCub's reach by {distance:.3} m")]
    Unreachable { trial: String, distance: f64 },
    #[error("trial {trial}: a gaze target is behind the right camera")]
    OutOfView { trial: String },
    #[error("{what}: {reason}")]
    Invalid { what: String, reason: String },
}

/// What to synthesise.
#[derive(Debug, Clone)]
pub struct SynthesisConfig {
    pub scenes: Vec<PathBuf>,
    /// Simulated people (the human study had eight).
    pub subjects: usize,
    /// Trials per subject and scene.
    pub trials: usize,
    /// Trials per subject in a scene with a random target, each with its own target: the
    /// reach in every direction of the 15 cm cube (seed 002 §4.2), not only the study's.
    pub random_trials: usize,
    pub seed: u64,
    /// Samples per second (the control rate of the nodes).
    pub rate_hz: f64,
}

impl SynthesisConfig {
    /// The human study's eight obstacle positions and the scene without obstacle, 8 people;
    /// with `random`, also the random-target scenes with and without an obstacle.
    pub fn human_study() -> Self {
        let mut scenes: Vec<PathBuf> =
            (1..=8).map(|n| crate::paths::resolve(&format!("config/scenes/human_obs{n}.yaml"))).collect();
        scenes.push(crate::paths::resolve("config/scenes/no_obstacle.yaml"));
        SynthesisConfig { scenes, subjects: 8, trials: 1, random_trials: 2, seed: 1, rate_hz: 100.0 }
    }

    /// [`Self::human_study`] and the random-target scenes: what `train models` learns from.
    pub fn human_study_and_random_targets() -> Self {
        let mut c = Self::human_study();
        c.scenes.push(crate::paths::resolve("config/scenes/random.yaml"));
        c.scenes.push(crate::paths::resolve("config/scenes/random_no_obstacle.yaml"));
        c
    }

    /// Trials per subject in `scene` (the random ones have their own count).
    fn trials_of(&self, scene: &SceneSource) -> usize {
        if scene.random {
            self.random_trials
        } else {
            self.trials
        }
    }

    /// Number of trials (reads the scene files to tell the random ones).
    pub fn n_trials(&self) -> usize {
        self.scenes.iter().map(|f| SceneSource::read(f).map_or(self.trials, |s| self.trials_of(&s))).sum::<usize>()
            * self.subjects
    }
}

/// The camera the retinal errors are measured in: the simulator's right eye (320×240, 50°).
pub fn right_camera() -> PinholeCamera {
    PinholeCamera::from_fovy(320, 240, 50f64.to_radians())
}

/// Synthesises the recording; `progress` is called after each trial.
pub fn synthesise(config: &SynthesisConfig, mut progress: impl FnMut()) -> Result<Recording, SynthesisError> {
    if config.subjects == 0 || config.trials == 0 || config.scenes.is_empty() {
        return Err(SynthesisError::Invalid {
            what: "synthesis".into(),
            reason: "needs at least one scene, one subject and one trial".into(),
        });
    }
    if !(config.rate_hz.is_finite() && (10.0..=1000.0).contains(&config.rate_hz)) {
        return Err(SynthesisError::Invalid {
            what: "rate".into(),
            reason: format!("{} Hz is not in 10–1000", config.rate_hz),
        });
    }
    let icub = Icub::load_default()?;
    let mut ik = IkSolver::new(icub.right_reach_chain()?, IkSettings::default());
    ik.orientation = Some(OrientationTask::new(crate::robot::grasp::grasp_hand_orientation()));
    let body = Body { ik, gaze: GazeKinematics::new(&icub)?, camera: right_camera(), rate_hz: config.rate_hz };
    let scenes: Vec<SceneSource> = config.scenes.iter().map(|f| SceneSource::read(f)).collect::<Result<_, _>>()?;
    let mut subject_rng = ChaCha8Rng::seed_from_u64(config.seed);
    let subjects: Vec<Subject> = (0..config.subjects).map(|i| Subject::draw(i + 1, &mut subject_rng)).collect();
    let mut recording = Recording { source: format!("synthesised (seed {})", config.seed), trials: Vec::new() };
    for subject in &subjects {
        for (si, source) in scenes.iter().enumerate() {
            for k in 0..config.trials_of(source) {
                let stream = ((subject.id as u64) << 32) | ((si as u64) << 16) | k as u64;
                let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
                rng.set_stream(stream);
                // a random target of its own per trial, drawn from the trial's stream
                let scene = source.setup(rng.next_u64())?;
                let name = format!("s{}_{}_{}", subject.id, scene.name, k + 1);
                recording.trials.push(synthesise_trial(&body, &scene, subject, &mut rng, name)?);
                progress();
            }
        }
    }
    Ok(recording)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::demonstration::{GazeTarget, Segment, Trial};
    use crate::types::HAND_DOF;

    fn config() -> SynthesisConfig {
        let scenes = ["human_obs3", "human_obs7", "no_obstacle"]
            .iter()
            .map(|s| crate::paths::resolve(&format!("config/scenes/{s}.yaml")))
            .collect();
        SynthesisConfig { scenes, subjects: 3, trials: 1, random_trials: 1, seed: 7, rate_hz: 100.0 }
    }

    fn speeds(trial: &Trial) -> Vec<f64> {
        trial
            .samples
            .windows(2)
            .map(|w| {
                let d: f64 = (0..3).map(|j| (w[1].palm[j] - w[0].palm[j]).powi(2)).sum::<f64>().sqrt();
                d / (w[1].t - w[0].t)
            })
            .collect()
    }

    fn local_maxima(v: &[f64], floor: f64) -> usize {
        v.windows(3).filter(|w| w[1] > w[0] && w[1] >= w[2] && w[1] > floor).count()
    }

    #[test]
    fn the_same_seed_gives_the_same_recording_and_another_seed_another() {
        let a = synthesise(&config(), || {}).unwrap();
        let b = synthesise(&config(), || {}).unwrap();
        assert_eq!(a, b);
        let c = synthesise(&SynthesisConfig { seed: 8, ..config() }, || {}).unwrap();
        assert_ne!(a.trials[0].samples, c.trials[0].samples);
    }

    #[test]
    fn the_gaze_leads_the_arm_and_an_obstructing_obstacle_is_an_intermediary_target() {
        let rec = synthesise(&config(), || {}).unwrap();
        assert_eq!(rec.trials.len(), 9);
        for trial in &rec.trials {
            let s = &trial.samples;
            let gaze_moves = s.iter().position(|x| x.gaze_target != GazeTarget::Hand).unwrap();
            let start = s[0].palm;
            let arm_moves = s
                .iter()
                .position(|x| (0..3).map(|j| (x.palm[j] - start[j]).powi(2)).sum::<f64>().sqrt() > 1e-3)
                .unwrap();
            assert!(s[arm_moves].t - s[gaze_moves].t >= 0.1, "{}: the gaze starts ≥ 100 ms before the arm", trial.name);
            let v = speeds(trial);
            let vmax = v.iter().copied().fold(0.0, f64::max);
            match s.iter().position(|x| x.segment == Segment::Target) {
                Some(switch) if switch > 0 => {
                    // the speed has a minimum where the palm passes the obstacle
                    assert!(trial.name.contains("obs3"), "{}: only obs3 is in the way", trial.name);
                    assert!(v[switch - 1] < 0.5 * vmax, "{}: {} vs peak {vmax}", trial.name, v[switch - 1]);
                    assert_eq!(local_maxima(&v, 0.1 * vmax), 2, "{}: two peaks", trial.name);
                }
                _ => assert_eq!(local_maxima(&v, 0.1 * vmax), 1, "{}: one bell", trial.name),
            }
            // the obstacle of obs3 is always fixated (Fig. 3b), that of obs7 never
            let fixated = s.iter().any(|x| x.gaze_target == GazeTarget::Obstacle);
            assert_eq!(fixated, trial.name.contains("obs3"), "{}", trial.name);
        }
    }

    #[test]
    fn the_hand_is_widest_open_before_contact_and_closes_with_the_palms_distance_on_arrival() {
        let rec = synthesise(&config(), || {}).unwrap();
        for trial in &rec.trials {
            let s = &trial.samples;
            let grasp = s.last().unwrap().hand;
            let opening = |h: &[f64; HAND_DOF]| (0..HAND_DOF).map(|j| (h[j] - grasp[j]).abs()).sum::<f64>();
            let widest = (0..s.len()).max_by(|a, b| opening(&s[*a].hand).total_cmp(&opening(&s[*b].hand))).unwrap();
            let goal = s.last().unwrap().palm;
            let dist = |i: usize| (0..3).map(|j| (s[i].palm[j] - goal[j]).powi(2)).sum::<f64>().sqrt();
            assert!(dist(widest) > 0.005, "{}: widest open {:.4} m before the goal", trial.name, dist(widest));
            // it stays widest open until the palm comes within the closure distance (the
            // subjects' 0.8–1.6 cm, human::CLOSURE_DISTANCE) and closes from there
            let last_open = (widest..s.len())
                .take_while(|&i| opening(&s[i].hand) >= opening(&s[widest].hand) - 1e-9)
                .last()
                .unwrap();
            assert!(
                (0.004..0.017).contains(&dist(last_open)),
                "{}: begins to close {:.4} m from the goal",
                trial.name,
                dist(last_open)
            );
            let closed = (0..s.len()).find(|&i| opening(&s[i].hand) < 1e-6).unwrap();
            assert!(dist(closed) < 0.01, "{}: closed {:.4} m from the goal", trial.name, dist(closed));
        }
    }
}
