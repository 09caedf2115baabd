//! The demonstrations each model of seed 002 learns from, cut out of recorded trials
//! (§3.2.1: every state relative to its attractor, "the final palm position", "the hand
//! configuration adopted when the target object is in the grasp").
//!
//! * A **DS demonstration** is one run of a level toward one goal: for the gaze a run of
//!   constant `gaze_target`, for the arm and the hand a run of constant `segment`. Its state
//!   is taken relative to the run's last sample (the attractor ξ* = 0), and it starts where
//!   the state is farthest from it: before that the level moves away from its goal (the hand
//!   opening beyond the grasp before it closes, the gaze still on the previous target), which
//!   no DS with the attractor at 0 and V = |ξ|² describes; from there it starts at the
//!   movement's onset (5 % of the run's peak speed): the rest before it is the couplings' to
//!   model. It ends on arrival (within 1 % of that distance, taken as 0): after it the level
//!   rests, or jitters about the goal.
//!   Runs that hardly move are dropped.
//! * The **eye→arm coupling** pairs `ξe` and `ξa` at equal *phase* of their runs toward the
//!   same object (the gaze's run to the obstacle with the arm's via segment, the gaze's run to
//!   the target with the arm's target segment), each run's phase being its time from the start
//!   of the movement to the arrival over its duration: the seed finds that the coupling
//!   "follows regular phase dependencies" (abstract, §2.6), and pairing by phase makes both
//!   states reach 0 together, so the coupling passes through the origin although the gaze
//!   arrives hundreds of milliseconds before the arm (§2.6.4); then the arm rests at its goal
//!   while the fixated gaze jitters about its own.
//! * The **arm→hand coupling** pairs `ξa` and `ξh` of the target segment at equal time: the
//!   preshape is coupled to the distance from the target (§3.2.1, Haggard and Wing).
//! * The **posture model** pairs the palm position with the four posture joints (§3.3).

use crate::types::HAND_DOF;
use nalgebra::DMatrix;

use super::{GazeTarget, Recording, Sample, Segment, Trial};
use crate::data::demonstration::trajectory::{Demo, DemoSet};
use crate::ds::error::{CdsError, Result};

/// The three DS levels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    Gaze,
    Arm,
    Hand,
}

impl Level {
    pub fn dim(self) -> usize {
        match self {
            Level::Gaze => 2,
            Level::Arm => 3,
            Level::Hand => 9,
        }
    }

    fn state(self, s: &Sample) -> &[f64] {
        match self {
            Level::Gaze => &s.gaze,
            Level::Arm => &s.palm,
            Level::Hand => &s.hand,
        }
    }

    /// A run whose largest distance from its end is below this does not move (px, m, rad).
    fn still(self) -> f64 {
        match self {
            Level::Gaze => 5.0,
            Level::Arm => 0.01,
            Level::Hand => 0.05,
        }
    }

    pub fn as_str(self) -> &'static str {
        match self {
            Level::Gaze => "gaze",
            Level::Arm => "arm",
            Level::Hand => "hand",
        }
    }
}

/// A maximal run of samples `[start, end)` of a trial with one label.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Run {
    start: usize,
    end: usize,
}

fn runs<L: PartialEq + Copy>(samples: &[Sample], label: impl Fn(&Sample) -> L) -> Vec<(L, Run)> {
    let mut out: Vec<(L, Run)> = Vec::new();
    for (i, s) in samples.iter().enumerate() {
        match out.last_mut() {
            Some((l, r)) if *l == label(s) => r.end = i + 1,
            _ => out.push((label(s), Run { start: i, end: i + 1 })),
        }
    }
    out
}

/// The runs of a level in a trial, each with the goal it is bound for.
fn level_runs(trial: &Trial, level: Level) -> Vec<(GazeTarget, Run)> {
    match level {
        Level::Gaze => runs(&trial.samples, |s| s.gaze_target),
        Level::Arm | Level::Hand => runs(&trial.samples, |s| match s.segment {
            Segment::Via => GazeTarget::Obstacle,
            Segment::Target => GazeTarget::Target,
        }),
    }
}

/// Fraction of a run's largest distance from its goal within which it has arrived.
pub const ARRIVAL: f64 = 0.01;

/// Fraction of a run's peak speed at which its movement begins (the usual kinematic onset
/// criterion of reaching studies; not a number of the seeds).
pub const ONSET: f64 = 0.05;

/// The state of `level` relative to the run's last sample, from the movement's onset after
/// the sample farthest from it to its arrival.
fn relative_run(trial: &Trial, level: Level, run: Run) -> Option<(Vec<f64>, Vec<f64>)> {
    let d = level.dim();
    let samples = &trial.samples[run.start..run.end];
    let end = level.state(samples.last()?).to_vec();
    let rel = |s: &Sample| -> Vec<f64> { level.state(s).iter().zip(&end).map(|(x, e)| x - e).collect() };
    let norms: Vec<f64> = samples.iter().map(|s| rel(s).iter().map(|v| v * v).sum::<f64>().sqrt()).collect();
    let (far, max) = norms.iter().copied().enumerate().fold((0, 0.0), |b, (i, n)| if n > b.1 { (i, n) } else { b });
    if max < level.still() {
        return None;
    }
    // the run ends on arrival, the first sample within ARRIVAL of the farthest distance,
    // which is taken as the attractor itself: what follows is rest, or noise about it
    let arrival = (far..samples.len()).find(|&i| norms[i] <= ARRIVAL * max).unwrap_or(samples.len() - 1);
    // and it starts at the movement's onset: the rest before it (the arm waiting for the
    // gaze, a saccade's latency) is the coupling's to model, not the DS's, whose field at
    // the start would learn to stand still
    let speeds: Vec<f64> = samples[far..=arrival]
        .windows(2)
        .map(|w| {
            let dt = w[1].t - w[0].t;
            let step: f64 = level.state(&w[1]).iter().zip(level.state(&w[0])).map(|(a, b)| (a - b).powi(2)).sum();
            if dt > 0.0 {
                step.sqrt() / dt
            } else {
                0.0
            }
        })
        .collect();
    let peak = speeds.iter().copied().fold(0.0, f64::max);
    let onset = far + speeds.iter().position(|&v| v >= ONSET * peak).unwrap_or(0);
    if arrival - onset < 2 {
        return None;
    }
    let t: Vec<f64> = samples[onset..=arrival].iter().map(|s| s.t).collect();
    let mut x: Vec<f64> = samples[onset..=arrival].iter().flat_map(|s| rel(s)).collect();
    let n = x.len();
    x[n - d..].fill(0.0);
    debug_assert_eq!(x.len(), t.len() * d);
    Some((t, x))
}

/// The DS demonstrations of a level (see the module doc).
pub fn ds_demos(recording: &Recording, level: Level) -> Result<DemoSet> {
    let mut demos = Vec::new();
    for trial in &recording.trials {
        for (_, run) in level_runs(trial, level) {
            if let Some((t, x)) = relative_run(trial, level, run) {
                demos.push(Demo { t, x });
            }
        }
    }
    DemoSet::new(level.dim(), demos, format!("{} ({} demonstrations)", recording.source, level.as_str()))
}

/// `n` samples of a run's relative state at equal phase steps from its farthest sample to
/// its arrival, linearly interpolated.
fn by_phase(trial: &Trial, level: Level, run: Run, n: usize) -> Option<Vec<f64>> {
    let (t, x) = relative_run(trial, level, run)?;
    let d = level.dim();
    let last = t.len() - 1;
    let (t0, t1) = (t[0], t[last]);
    let mut out = Vec::with_capacity(n * d);
    let mut j = 0;
    for k in 0..n {
        let tk = t0 + (t1 - t0) * k as f64 / (n - 1) as f64;
        while j + 1 < last && t[j + 1] < tk {
            j += 1;
        }
        let w = ((tk - t[j]) / (t[j + 1] - t[j])).clamp(0.0, 1.0);
        for c in 0..d {
            out.push(x[j * d + c] * (1.0 - w) + x[(j + 1) * d + c] * w);
        }
    }
    // the arrival is the attractor: both states end at exactly 0 together
    out[(n - 1) * d..].fill(0.0);
    Some(out)
}

/// `n` states of a run after its arrival, relative to the run's last sample (the last
/// sample repeated when the run ends sooner; zeros when it does not move).
fn after_arrival(trial: &Trial, level: Level, run: Run, n: usize) -> Vec<f64> {
    let d = level.dim();
    let samples = &trial.samples[run.start..run.end];
    let Some((t, _)) = relative_run(trial, level, run) else { return vec![0.0; n * d] };
    let end = level.state(&samples[samples.len() - 1]).to_vec();
    let arrival = samples.iter().position(|s| s.t == t[t.len() - 1]).unwrap_or(samples.len() - 1);
    (1..=n)
        .flat_map(|i| {
            let s = &samples[(arrival + i).min(samples.len() - 1)];
            level.state(s).iter().zip(&end).map(|(x, e)| x - e).collect::<Vec<_>>()
        })
        .collect()
}

/// Master and slave demonstrations of a coupling, sample for sample.
#[derive(Debug, Clone)]
pub struct CouplingDemos {
    pub master: DemoSet,
    pub slave: DemoSet,
}

/// Phase samples per run pair of the eye→arm coupling.
pub const PHASE_SAMPLES: usize = 100;
/// Samples at rest after the arrival (phase beyond 1) per run pair.
pub const REST_SAMPLES: usize = 10;

/// The eye→arm coupling's demonstrations (see the module doc).
pub fn eye_arm_demos(recording: &Recording) -> Result<CouplingDemos> {
    let (mut master, mut slave) = (Vec::new(), Vec::new());
    let step = 1.0 / (PHASE_SAMPLES - 1) as f64;
    let t: Vec<f64> = (0..PHASE_SAMPLES + REST_SAMPLES).map(|k| k as f64 * step).collect();
    for trial in &recording.trials {
        let gaze = level_runs(trial, Level::Gaze);
        for (goal, arm_run) in level_runs(trial, Level::Arm) {
            let Some((_, gaze_run)) = gaze.iter().find(|(g, r)| *g == goal && r.start <= arm_run.end) else { continue };
            let (Some(e), Some(a)) = (
                by_phase(trial, Level::Gaze, *gaze_run, PHASE_SAMPLES),
                by_phase(trial, Level::Arm, arm_run, PHASE_SAMPLES),
            ) else {
                continue;
            };
            // then the arm rests at its goal while the gaze, fixated, jitters about its own:
            // the coupling learns that a retinal error of a pixel or two asks nothing of the
            // arm (without it the arm stopped millimetres short of its goal in the loop)
            let (mut e, mut a) = (e, a);
            e.extend(after_arrival(trial, Level::Gaze, *gaze_run, REST_SAMPLES));
            a.extend(std::iter::repeat_n(0.0, 3 * REST_SAMPLES));
            master.push(Demo { t: t.clone(), x: e });
            slave.push(Demo { t: t.clone(), x: a });
        }
    }
    let source = format!("{} (eye→arm coupling)", recording.source);
    Ok(CouplingDemos { master: DemoSet::new(2, master, source.clone())?, slave: DemoSet::new(3, slave, source)? })
}

/// The arm→hand coupling's demonstrations (see the module doc).
pub fn arm_hand_demos(recording: &Recording) -> Result<CouplingDemos> {
    let (mut master, mut slave) = (Vec::new(), Vec::new());
    for trial in &recording.trials {
        for (goal, run) in level_runs(trial, Level::Arm) {
            if goal != GazeTarget::Target || run.end - run.start < 3 {
                continue;
            }
            let samples = &trial.samples[run.start..run.end];
            let (Some(first), Some(last)) = (samples.first(), samples.last()) else { continue };
            let dist = |s: &Sample| (0..3).map(|j| (s.palm[j] - last.palm[j]).powi(2)).sum::<f64>().sqrt();
            if dist(first) < Level::Arm.still() {
                continue;
            }
            let t: Vec<f64> = samples.iter().map(|s| s.t).collect();
            master.push(Demo {
                t: t.clone(),
                x: samples.iter().flat_map(|s| (0..3).map(|j| s.palm[j] - last.palm[j])).collect(),
            });
            slave.push(Demo { t, x: samples.iter().flat_map(|s| (0..9).map(|j| s.hand[j] - last.hand[j])).collect() });
        }
    }
    let source = format!("{} (arm→hand coupling)", recording.source);
    Ok(CouplingDemos { master: DemoSet::new(3, master, source.clone())?, slave: DemoSet::new(9, slave, source)? })
}

/// `[palm; posture joints]` columns (7 × n) for the rest-posture model, every `stride`-th sample.
pub fn posture_data(recording: &Recording, stride: usize) -> Result<DMatrix<f64>> {
    let cols: Vec<f64> = recording
        .trials
        .iter()
        .flat_map(|t| t.samples.iter().step_by(stride.max(1)))
        .flat_map(|s| s.palm.iter().chain(&s.posture).copied())
        .collect();
    if cols.len() < 7 * 8 {
        return Err(CdsError::TooFewPoints {
            what: format!("{} (posture)", recording.source),
            got: cols.len() / 7,
            needed: 8,
            reason: "a posture model needs samples".into(),
        });
    }
    Ok(DMatrix::from_column_slice(7, cols.len() / 7, &cols))
}

/// The hand configurations the trials end their segments in: (passing an obstacle, grasp),
/// the mean over trials of the hand at the end of each via and each target segment
/// (seed 002 §4.2: "a predefined set of the final hand configurations obtained from human
/// trials"). None for a segment kind no trial has.
pub fn hand_configurations(recording: &Recording) -> (Option<[f64; HAND_DOF]>, Option<[f64; HAND_DOF]>) {
    let mean = |segment: Segment| {
        let ends: Vec<[f64; HAND_DOF]> = recording
            .trials
            .iter()
            .flat_map(|t| runs(&t.samples, |s| s.segment).into_iter().map(move |(l, r)| (l, t.samples[r.end - 1].hand)))
            .filter(|(l, _)| *l == segment)
            .map(|(_, h)| h)
            .collect();
        (!ends.is_empty()).then(|| {
            let mut m = [0.0; 9];
            for h in &ends {
                for j in 0..9 {
                    m[j] += h[j] / ends.len() as f64;
                }
            }
            m
        })
    };
    (mean(Segment::Via), mean(Segment::Target))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A trial: gaze hand → obstacle → target, arm via → target, hand opening then closing.
    fn trial() -> Trial {
        let n = 201;
        let samples = (0..n)
            .map(|i| {
                let t = i as f64 * 0.01;
                let s = t / 2.0; // movement phase
                let via = s < 0.45;
                let gaze_target = if t < 0.1 {
                    GazeTarget::Hand
                } else if t < 0.7 {
                    GazeTarget::Obstacle
                } else {
                    GazeTarget::Target
                };
                let g0 = match gaze_target {
                    GazeTarget::Hand => 0.0,
                    GazeTarget::Obstacle => 80.0 * (-(t - 0.1) / 0.05).exp(),
                    GazeTarget::Target => 60.0 * (-(t - 0.7) / 0.05).exp(),
                };
                let palm = if via { [0.1 * (0.45 - s), 0.0, 0.0] } else { [0.0, -0.2 * (1.0 - s) / 0.55, 0.0] };
                let open = if s < 0.8 { s / 0.8 } else { (1.0 - s) / 0.2 };
                Sample {
                    t,
                    segment: if via { Segment::Via } else { Segment::Target },
                    gaze_target,
                    gaze: [g0, 0.5 * g0],
                    palm,
                    hand: [open; 9],
                    posture: [0.1 * s, 0.0, 0.3, -0.3],
                    target: [-0.27, 0.0, 0.0],
                    obstacle: Some([-0.25, 0.1, 0.0]),
                }
            })
            .collect();
        Trial { name: "a".into(), samples }
    }

    fn recording() -> Recording {
        Recording { source: "test".into(), trials: vec![trial()] }
    }

    #[test]
    fn ds_demonstrations_end_at_zero_and_start_where_they_move_from_farthest() {
        let arm = ds_demos(&recording(), Level::Arm).unwrap();
        assert_eq!(arm.demos.len(), 2, "via and target segments");
        for d in &arm.demos {
            let last = d.point(d.len() - 1, 3);
            assert!(last.iter().all(|v| v.abs() < 1e-12));
        }
        let gaze = ds_demos(&recording(), Level::Gaze).unwrap();
        assert_eq!(gaze.demos.len(), 2, "the run on the hand does not move and is dropped");
        let hand = ds_demos(&recording(), Level::Hand).unwrap();
        // the target segment's hand opens to 1 then closes to 0: its demo starts at the peak
        let closing = &hand.demos[1];
        assert!((closing.point(0, 9)[0] - 1.0).abs() < 0.02, "{}", closing.point(0, 9)[0]);
    }

    #[test]
    fn a_run_that_rests_before_it_moves_starts_at_the_onset() {
        // the arm waits 0.3 s (for the gaze), then moves at constant speed
        let mut trial = trial();
        for s in &mut trial.samples {
            s.segment = Segment::Target;
            let moving = ((s.t - 0.3) / 1.5).clamp(0.0, 1.0);
            s.palm = [0.0, 0.2 * (1.0 - moving), 0.0];
        }
        let arm = ds_demos(&Recording { source: "rest".into(), trials: vec![trial] }, Level::Arm).unwrap();
        assert_eq!(arm.demos.len(), 1);
        let d = &arm.demos[0];
        assert!((d.t[0] - 0.3).abs() < 0.011, "starts at the onset, t = {}", d.t[0]);
        assert!((d.point(0, 3)[1] - 0.2).abs() < 0.002, "from the farthest place");
    }

    #[test]
    fn eye_arm_pairs_reach_zero_together_and_the_arm_hand_pairs_share_time() {
        let c = eye_arm_demos(&recording()).unwrap();
        assert_eq!(c.master.demos.len(), 2);
        for (m, s) in c.master.demos.iter().zip(&c.slave.demos) {
            assert_eq!(m.len(), PHASE_SAMPLES + REST_SAMPLES);
            assert_eq!(s.len(), PHASE_SAMPLES + REST_SAMPLES);
            assert!(m.point(PHASE_SAMPLES - 1, 2).iter().chain(s.point(PHASE_SAMPLES - 1, 3)).all(|v| *v == 0.0));
            assert!(s.point(PHASE_SAMPLES + 3, 3).iter().all(|v| *v == 0.0), "the arm rests");
            assert!(m.point(0, 2)[0] > 50.0 && s.point(0, 3).iter().map(|v| v.abs()).sum::<f64>() > 0.04);
        }
        let h = arm_hand_demos(&recording()).unwrap();
        assert_eq!(h.master.demos.len(), 1, "the target segment only");
        assert_eq!(h.master.demos[0].t, h.slave.demos[0].t);
    }

    #[test]
    fn hand_configurations_are_the_segments_last_hands() {
        let (via, grasp) = hand_configurations(&recording());
        assert!((via.unwrap()[0] - 0.5625).abs() < 0.01, "{:?}", via);
        assert!(grasp.unwrap()[0].abs() < 0.01);
        assert_eq!(posture_data(&recording(), 10).unwrap().nrows(), 7);
    }
}
