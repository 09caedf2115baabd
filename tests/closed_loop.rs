//! The paper's system as separate processes against the simulated iCub (real DDS, real
//! MuJoCo): icub_sim, vision_segmentation, forward_planner and the five CDS nodes, with a
//! bag recorded and read back into a run report. Domains 91–97 and 100–147.

mod common;
mod png_check;

use std::path::{Path, PathBuf};
use std::time::Duration;

use cds_reach::bag::record::{record, RecordOptions};
use cds_reach::bag::BagReader;
use cds_reach::cli::demo::RECORDED;
use cds_reach::launch::{Suite, SuiteOptions};
use cds_reach::ros::domain::context_on;
use cds_reach::ros::shutdown::ShutdownFlag;
use cds_reach::run_report::{analyse, RunReport, RunSeries};
use cds_reach::sim::Scene;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The model folder the suite runs with: `CDS_REACH_MODELS` (e.g. a `train models --out`
/// folder, to validate a learned set against this suite), else config/models/.
fn models() -> Option<PathBuf> {
    std::env::var_os("CDS_REACH_MODELS").map(PathBuf::from)
}

/// One suite at a time: eight processes and a real-time simulator fill this machine's two cores.
static ONE_SUITE: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Longest the suite may take to start (8 nodes, each restarted at most twice after 10 s).
const SUITE_START_BOUND: Duration = Duration::from_secs(8 * 30);

/// Runs the suite on `scene` (a file of config/scenes) for `seconds` and reads its bag back.
fn run(scene: &str, domain: u16, seconds: f64) -> (RunReport, RunSeries, Scene) {
    run_file(&repo().join("config/scenes").join(scene), domain, seconds)
}

/// Runs the suite on the scene file `scene_file` for `seconds` and reads its bag back.
fn run_file(scene_file: &Path, domain: u16, seconds: f64) -> (RunReport, RunSeries, Scene) {
    run_with(scene_file, domain, seconds, |_, _| {})
}

/// As [`run_file`], with `meanwhile` done to the running suite while the bag records.
fn run_with(
    scene_file: &Path,
    domain: u16,
    seconds: f64,
    meanwhile: impl FnOnce(&mut Suite, &SuiteOptions),
) -> (RunReport, RunSeries, Scene) {
    let _alone = ONE_SUITE.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let dir = tempfile::tempdir().expect("tempdir").keep();
    let scene_file = scene_file.to_path_buf();
    let scene = scene_file.display().to_string();
    let loaded = Scene::load(&scene_file).expect("scene");
    let opts = SuiteOptions {
        bin_dir: Path::new(env!("CARGO_BIN_EXE_icub_sim")).parent().expect("bin dir").to_path_buf(),
        scene: scene_file,
        domain: Some(domain),
        margin: loaded.planner_margin,
        log_dir: Some(dir.join("logs")),
        real_time_factor: 1.0,
        models: models(),
        planner_args: Vec::new(),
        vision_args: Vec::new(),
        namespace: None,
    };
    let ctx = context_on(domain).expect("context");
    let bag = dir.join("bag");
    let rec_bag = bag.clone();
    let rec_stop = ShutdownFlag::manual();
    let rec_flag = rec_stop.clone();
    let recorder = std::thread::spawn(move || {
        let options = RecordOptions {
            regex: Some(regex::Regex::new(RECORDED).unwrap()),
            // a bound in case the suite never comes up (Suite::start gives up after 3 × 10 s per node)
            duration: Some(Duration::from_secs_f64(seconds) + SUITE_START_BOUND),
            ..Default::default()
        };
        record(&ctx, &rec_bag, &options, &rec_flag, |_| {})
    });
    // The run's `seconds` count from the moment every node is up: a node restarted by
    // Suite::start (one that hung before its DDS participant came up) takes 10 s of them.
    let started = Suite::start(&opts);
    let up = std::time::Instant::now();
    let mut suite = started.inspect_err(|_| rec_stop.request()).expect("suite");
    meanwhile(&mut suite, &opts);
    std::thread::sleep(Duration::from_secs_f64(seconds).saturating_sub(up.elapsed()));
    rec_stop.request();
    recorder.join().expect("recorder thread").expect("recording");
    let restarted = suite.restarted().to_vec();
    suite.stop(Duration::from_secs(3));
    let (report, series) = analyse(&BagReader::open(&bag).expect("bag").messages().expect("messages"));
    eprintln!(
        "{scene}: {}\nlogs: {}{}",
        serde_json::to_string_pretty(&report).unwrap(),
        dir.display(),
        if restarted.is_empty() { String::new() } else { format!("\nhung at start, started again: {restarted:?}") }
    );
    if !report.success {
        eprintln!("{}", warnings_in_logs(&dir.join("logs")));
    }
    (report, series, loaded)
}

/// The warnings and errors of every node's log in `logs` (at most 8 lines per node), for
/// the output of a failed run: CI keeps no temporary folder.
fn warnings_in_logs(logs: &Path) -> String {
    let mut files: Vec<PathBuf> =
        std::fs::read_dir(logs).map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect()).unwrap_or_default();
    files.sort();
    let mut out = String::new();
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap_or_default();
        let lines: Vec<&str> = text.lines().filter(|l| l.contains("WARN") || l.contains("ERROR")).collect();
        if !lines.is_empty() {
            let name = f.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            out += &format!("{name}: {} warnings/errors\n", lines.len());
            for l in lines.iter().take(8) {
                out += &format!("  {l}\n");
            }
        }
    }
    out
}

/// Where the palm crossed the line y = `y` (first crossing), if it did.
fn crossing(series: &RunSeries, y: f64) -> Option<nalgebra::Point3<f64>> {
    series.palm.windows(2).find(|w| (w[0].1.y - y) * (w[1].1.y - y) <= 0.0).map(|w| w[1].1)
}

/// A grasp is a hold (issue 9, deliverable 4): the hand closes, the arm lifts the palm by
/// 5 cm, and the glass rises with the palm within 1 cm and stays upright.
#[test]
fn without_an_obstacle_the_glass_is_grasped_lifted_and_held_upright() {
    let (report, _, _) = run("no_obstacle.yaml", 96, 12.0);
    assert!(report.segments.iter().any(|s| s.kind == "lift"), "the lift began: {:?}", report.segments);
    assert!(report.target_upright, "the glass stayed upright");
    assert!(
        report.palm_rise_m > 0.03 && (report.target_rise_m - report.palm_rise_m).abs() < 0.01,
        "the glass rose {:.3} m with the palm {:.3} m",
        report.target_rise_m,
        report.palm_rise_m
    );
    assert!(report.success, "{}", report.reason);
}

/// One run per seed 1..=20 of the random scene `scene` (config/scenes), each on domain
/// `first_domain + seed - 1`, recorded for `seconds`: the failures (not grasped, lifted and
/// held, or the obstacle touched), with the target's position and the reason.
fn twenty_random_scenes(scene: &str, first_domain: u16, seconds: f64) -> Vec<String> {
    let file = repo().join("config/scenes").join(scene);
    let text = std::fs::read_to_string(&file).expect("scene");
    let dir = tempfile::tempdir().expect("tempdir");
    let mut failed = Vec::new();
    for seed in 1..=20u16 {
        let stem = scene.trim_end_matches(".yaml");
        let seeded = dir.path().join(format!("{stem}_seed{seed}.yaml"));
        std::fs::write(&seeded, Scene::reseeded(&text, &file, u64::from(seed)).expect("reseeded")).expect("write");
        let (report, _, scene) = run_file(&seeded, first_domain + seed - 1, seconds);
        if !report.success || report.obstacle_contact {
            failed.push(format!(
                "seed {seed} (target at {:?}): {}{}",
                scene.object("target").map(|t| t.xy),
                report.reason,
                if report.obstacle_contact { ", obstacle touched" } else { "" }
            ));
        }
    }
    failed
}

/// Twenty seeded random targets in the 15 cm cube (seed 002 §4.2), no obstacle: at least
/// 18 of 20 (90 %) are grasped, lifted with the palm and held upright (measured: 20 of 20 on
/// 2026-12-22, 18 of 20 in two runs since; the two failure modes are open in issue 28,
/// docs/results/loop.md).
#[test]
fn twenty_random_targets_without_an_obstacle_are_grasped_and_held() {
    let failed = twenty_random_scenes("random_no_obstacle.yaml", 100, 9.0);
    assert!(failed.len() <= 2, "{} of 20 failed (18 of 20 must succeed): {failed:#?}", failed.len());
}

/// Twenty seeded random targets in the 15 cm cube with the obstacle of config/scenes/random.yaml
/// (targets within its 12 cm clearance drawn again): at least 95 % are grasped, lifted and held,
/// and no part of the arm touches the obstacle in any of them (measured: 20 of 20, least
/// arm–obstacle distance 2.3–3.6 cm).
#[test]
fn twenty_random_targets_beside_an_obstacle_are_grasped_and_it_is_never_touched() {
    let failed = twenty_random_scenes("random.yaml", 120, 16.0);
    let touched: Vec<&String> = failed.iter().filter(|f| f.ends_with("obstacle touched")).collect();
    assert!(touched.is_empty(), "the obstacle was touched: {touched:#?}");
    assert!(failed.len() <= 1, "{} of 20 failed (95 % must succeed): {failed:#?}", failed.len());
}

#[test]
fn an_obstacle_on_the_hand_target_line_is_tagged_and_passed_anterior() {
    let (report, series, scene) = run("human_obs4.yaml", 91, 14.0);
    let tag = report.tags.iter().find(|t| t.label == "obstacle").expect("the obstacle is in the plan");
    assert_eq!((tag.tag, tag.side), ("certain", Some("anterior")));
    let via = report.segments.iter().position(|s| s.kind == "via" && s.visual_target == "obstacle");
    let grasp = report.segments.iter().position(|s| s.kind == "grasp" && s.visual_target == "target");
    assert!(matches!((via, grasp), (Some(v), Some(g)) if v < g), "segments: {:?}", report.segments);
    let obstacle = scene.objects.iter().find(|o| o.name == "obstacle").unwrap();
    let at = crossing(&series, obstacle.xy[1]).expect("the palm passes the obstacle");
    // anterior: the palm passes on the far side (−x), palm centre to obstacle centre along x,
    // at d_safety − 1 cm or more (the via point is at d_safety = 0.071 m, above the obstacle)
    let clearance = obstacle.xy[0] - at.x;
    assert!(clearance >= 0.071 - 0.01, "passed at {clearance:.3} m along x (palm {at})");
}

/// The human-study positions nearer the body than the hand–target line (obs1–3, seed 002
/// Fig. 2; obs4 has its own test above): each glass grasped, lifted and held, and neither the
/// hand nor the arm touches the obstacle (measured 2026-12-24: 3 of 3 in each of two runs,
/// palm 6.7–7.2 cm and arm 2.1–2.3 cm from it; with the grasp side's orientation bound at 8°
/// the hand's back touched it at obs1 and obs2, docs/results/loop.md).
#[test]
fn the_obstacles_nearer_the_body_are_passed_and_never_touched() {
    let mut failed = Vec::new();
    for (k, position) in ["human_obs1.yaml", "human_obs2.yaml", "human_obs3.yaml"].iter().enumerate() {
        let (report, _, _) = run(position, 144 + k as u16, 14.0);
        if !report.success || report.obstacle_contact {
            failed.push(format!("{position}: {} (obstacle touched: {})", report.reason, report.obstacle_contact));
        }
    }
    assert!(failed.is_empty(), "{failed:#?}");
}

#[test]
fn an_obstacle_far_out_of_the_way_is_ignored_and_the_palm_reaches_the_target() {
    let (report, series, scene) = run("human_obs8.yaml", 92, 14.0);
    // the obstacle, when vision sees it at all (it stands at the edge of the view), is not tagged
    if let Some(tag) = report.tags.iter().find(|t| t.label == "obstacle") {
        assert_eq!(tag.tag, "none");
    }
    assert!(report.segments.iter().all(|s| s.kind != "via" && s.visual_target != "obstacle"), "{:?}", report.segments);
    let target = scene.objects.iter().find(|o| o.name == "target").unwrap();
    let nearest = series
        .palm
        .iter()
        .map(|(_, p)| ((p.x - target.xy[0]).powi(2) + (p.y - target.xy[1]).powi(2)).sqrt())
        .fold(f64::INFINITY, f64::min);
    assert!(nearest < 0.06, "the palm came within {nearest:.3} m of the target's axis");
}

/// The palm goals of `kind` published after `at` and the last one before it.
fn goals_around(
    series: &RunSeries,
    kind: &str,
    at: f64,
) -> (Option<nalgebra::Point3<f64>>, Vec<nalgebra::Point3<f64>>) {
    let before = series.palm_goals.iter().rev().find(|(t, k, _)| *t <= at && *k == kind).map(|g| g.2);
    let after = series.palm_goals.iter().filter(|(t, k, _)| *t > at && *k == kind).map(|g| g.2).collect();
    (before, after)
}

#[test]
fn the_target_jumps_mid_reach_and_the_plan_and_the_hand_follow() {
    let (report, series, _) = run("perturb_target.yaml", 93, 14.0);
    let &at = series.perturbations.first().expect("the target jumped");
    let reaction = report.reactions.first().expect("a reaction");
    assert!(reaction.planner_s.is_some_and(|s| s < 0.5) && reaction.arm_s.is_some_and(|s| s < 0.5), "{reaction:?}");
    let (before, after) = goals_around(&series, "grasp", at);
    let before = before.expect("a grasp goal before");
    // the first goal that follows the jump (later ones also follow the glass the hand pushes)
    let after = after.iter().copied().find(|g| (g - before).norm() > 0.02).expect("a goal that follows the jump");
    let moved = after - before;
    assert!((moved.y + 0.05).abs() < 0.015 && moved.x.abs() < 0.015, "the grasp goal moved by {moved}");
    // the arm–hand coupling asks the hand to re-open: its desired |ξ̃h| rises after the jump
    let first_after = |s: &[(f64, f64)]| s.iter().find(|(t, _)| *t >= at).map(|h| h.1);
    let max_after = |s: &[(f64, f64)]| s.iter().filter(|(t, _)| *t > at).map(|h| h.1).fold(0.0, f64::max);
    let ask_at_jump = first_after(&series.hand_desired).expect("a desired hand state");
    let peak_ask = max_after(&series.hand_desired);
    assert!(peak_ask > ask_at_jump + 0.05, "|ξ̃h| {ask_at_jump:.3} at the jump, at most {peak_ask:.3} after");
    // and the hand follows: where the new ask exceeds the hand DS's state, that state rises (a
    // hand more open than the new distance asks for goes on closing towards the ask)
    let at_jump = first_after(&series.hand).expect("a hand state");
    if peak_ask > at_jump + 0.05 {
        let after_max = max_after(&series.hand);
        assert!(
            after_max > at_jump + 0.05,
            "|ξh| {at_jump:.3} at the jump, at most {after_max:.3} after, under an ask of up to {peak_ask:.3}"
        );
    }
}

/// The default scene: a green flute on the way, the red one jumps 5 cm mid-reach. The palm
/// passes the obstacle above its rim, goes round it by the approach point and grasps, lifts and
/// holds the jumped glass without any part of the arm touching the obstacle.
#[test]
fn the_default_scene_passes_the_obstacle_untouched_and_holds_the_jumped_glass() {
    let (report, series, _) = run("default.yaml", 97, 13.0);
    assert!(!series.perturbations.is_empty(), "the target jumped");
    let kinds: Vec<&str> = report.segments.iter().map(|s| s.kind).collect();
    assert_eq!(kinds, ["via", "approach", "grasp", "lift"], "{:?}", report.segments);
    assert!(!report.obstacle_contact, "the arm touched the obstacle in {} steps", report.obstacle_contact_steps);
    let gap = report.min_arm_obstacle_m.expect("the simulator measured the arm–obstacle distance");
    assert!(gap > 0.0, "least arm–obstacle distance {gap:.3} m");
    assert!(report.success, "{}", report.reason);
}

#[test]
fn a_tagged_obstacle_that_jumps_takes_its_via_point_along() {
    let (report, series, _) = run("perturb_tagged_obstacle.yaml", 94, 10.0);
    let &at = series.perturbations.first().expect("the obstacle jumped");
    let (before, _) = goals_around(&series, "via", at);
    let before = before.expect("a via goal before the jump");
    // the first via goal that follows the jump: moved by more than half of its 5 cm (the planner
    // may replan once more on the estimate from before the jump, and the estimates jitter by ~1 cm)
    let (t, _, after) = *series
        .palm_goals
        .iter()
        .find(|(t, k, g)| *t > at && *k == "via" && (g - before).norm() > 0.025)
        .expect("a via goal that follows the jump");
    assert!(t - at < 0.5, "the via point followed {:.3} s after the jump", t - at);
    let moved = after - before;
    assert!((moved.x - 0.05).abs() < 0.012 && moved.y.abs() < 0.012, "the via point moved by {moved}");
    assert!(report.tags.iter().any(|t| t.label == "obstacle" && t.tag != "none"), "still tagged");
}

#[test]
fn an_untagged_obstacle_that_jumps_onto_the_path_is_tagged_and_passed() {
    let (report, series, _) = run("perturb_obstacle_onto_path.yaml", 95, 12.0);
    let &at = series.perturbations.first().expect("the obstacle jumped");
    let (_, via_after) = goals_around(&series, "via", at);
    assert!(!via_after.is_empty(), "a via segment after the jump: {:?}", report.segments);
    let tag = report.tags.iter().find(|t| t.label == "obstacle").expect("in the plan");
    assert_ne!(tag.tag, "none", "{tag:?}");
    let grasp_after = report.segments.iter().any(|s| s.kind == "grasp" && s.start_s > at);
    assert!(grasp_after, "passed: the reach went on to the target after the via point: {:?}", report.segments);
}

/// After the planner stopped the reach at `stop_s`: no node commands any more (each
/// publishes its state with its command), and the palm stays where it stopped.
fn every_node_holds_after(series: &RunSeries, stop_s: f64) {
    for (name, states) in [("eye", &series.eye), ("arm", &series.arm), ("hand", &series.hand)] {
        let late = states.iter().filter(|(t, _)| *t > stop_s + 0.1).count();
        assert_eq!(late, 0, "the {name} node went on commanding after the stop ({late} states)");
    }
    let after: Vec<_> = series.palm.iter().filter(|(t, _)| *t > stop_s + 0.3).map(|(_, p)| *p).collect();
    assert!(after.len() >= 30, "{} palm poses after the stop", after.len());
    let drift = after.iter().map(|p| (p - after[0]).norm()).fold(0.0, f64::max);
    assert!(drift < 0.01, "the palm moved {drift:.3} m after the stop");
}

/// The number that follows `prefix` in the planner's reason `why`.
fn number_after(why: &str, prefix: &str) -> f64 {
    why.split(prefix)
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|d| d.parse().ok())
        .unwrap_or_else(|| panic!("no number after `{prefix}` in `{why}`"))
}

/// The stop segment of a run, with the planner's reason.
fn stop_of(report: &RunReport) -> (f64, &str) {
    let stop = report.segments.iter().find(|s| s.kind == "stop").expect("a stop segment");
    let why = report.stop_reason.as_deref().expect("the planner's reason");
    assert!(report.reason.starts_with("the planner stopped the reach: "), "{}", report.reason);
    assert!(!report.success);
    (stop.start_s, why)
}

/// A target lost on the way (it jumps out of both cameras' view when the palm comes within
/// 15 cm) ends the reach with that reason after the planner's `target_timeout` (3 s): the gaze
/// holds, the arm stops, the hand keeps its posture (issue 9, bad input).
#[test]
fn a_target_lost_on_the_way_stops_the_reach_with_that_reason_and_every_node_holds() {
    let (report, series, _) = run("perturb_target_out_of_view.yaml", 140, 10.0);
    let &at = series.perturbations.first().expect("the target jumped");
    let (stop_s, why) = stop_of(&report);
    assert!(why.contains("the target `target` is not seen"), "{why}");
    // the planner times on sim time, the bag on the wall clock, and under load the simulator
    // falls up to 0.35 s behind the wall clock and catches up (measured): 3 s of sim time
    // took 2.7 s of wall time in one run
    let unseen = number_after(why, "(for ");
    assert!(unseen >= 3.0, "stopped after {unseen} s unseen (target_timeout 3 s)");
    let waited = stop_s - at;
    assert!(waited < 3.6, "stopped {waited:.2} s after the target was lost (target_timeout 3 s)");
    every_node_holds_after(&series, stop_s);
}

/// A target out of the arm's reach (the table's far corner) is refused with the distance by
/// which it is out of reach, and the reach stops (issue 9, bad input).
#[test]
fn a_target_out_of_reach_is_refused_with_the_distance_and_every_node_holds() {
    let (report, series, _) = run("out_of_reach.yaml", 141, 6.0);
    let (stop_s, why) = stop_of(&report);
    let distance = number_after(why, "out of reach by ");
    assert!(distance > 0.02, "out of reach by {distance} m");
    assert!(stop_s < 3.0, "stopped at {stop_s:.2} s (unreachable_timeout 0.5 s)");
    every_node_holds_after(&series, stop_s);
}

/// Silence of an upstream node past its deadline: the eye→arm coupling dies mid-reach (SIGKILL)
/// and is started again 2 s later. The arm holds (no command from `input_timeout`, 0.5 s,
/// after its coupling fell silent) instead of drifting, and the reach resumes and grasps once
/// the coupling is back.
#[test]
fn a_silent_coupling_makes_the_arm_hold_and_the_reach_resumes_when_it_is_back() {
    let domain = 142;
    let (report, series, _) = run_with(&repo().join("config/scenes/no_obstacle.yaml"), domain, 14.0, |suite, opts| {
        wait_until_the_arm_is_on_its_way(domain);
        suite.kill("eye_arm_coupling");
        std::thread::sleep(Duration::from_secs(2));
        suite.restart("eye_arm_coupling", opts).expect("the coupling starts again");
    });
    // the longest silence of the arm, and where the palm was meanwhile
    let (gap_start, gap_end) = series
        .arm
        .windows(2)
        .map(|w| (w[0].0, w[1].0))
        .max_by(|a, b| (a.1 - a.0).total_cmp(&(b.1 - b.0)))
        .expect("arm states");
    let gap = gap_end - gap_start;
    assert!(gap >= 1.2, "the arm held for {gap:.2} s of the coupling's 2 s absence");
    let during: Vec<_> =
        series.palm.iter().filter(|(t, _)| *t > gap_start + 0.2 && *t < gap_end).map(|(_, p)| *p).collect();
    let drift = during.iter().map(|p| (p - during[0]).norm()).fold(0.0, f64::max);
    assert!(drift < 0.01, "the palm drifted {drift:.3} m while the arm held");
    let grasp = report.time_to_grasp_s.expect("grasped after the coupling came back");
    eprintln!("the arm held {gap:.2} s from {gap_start:.2} s (palm drift {drift:.4} m); grasp at {grasp:.2} s");
    assert!(grasp > gap_end, "the silence came mid-reach (grasp at {grasp:.2} s, the arm went on at {gap_end:.2} s)");
    assert!(report.success, "{}", report.reason);
}

/// Blocks until the arm DS has covered [`ON_ITS_WAY`] of its first distance to the goal (as
/// `/cds/arm_state` says), or [`ON_ITS_WAY_BOUND`] has passed: a fault then falls mid-reach
/// whatever the load (a fixed wall-clock delay once fell after the grasp under CI's load).
fn wait_until_the_arm_is_on_its_way(domain: u16) {
    use cds_reach::msgs::cds_reach_msgs::DsState;
    use cds_reach::ros::{NodeShell, QosPreset};
    let mut shell = NodeShell::start_on_domain(domain, "fault_injector", vec![], Vec::<String>::new()).expect("node");
    let mut states = shell.inbox::<DsState>("/cds/arm_state", QosPreset::Command).expect("arm states");
    let started = std::time::Instant::now();
    let mut first: Option<f64> = None;
    while started.elapsed() < ON_ITS_WAY_BOUND {
        let mut on_its_way = false;
        states.drain(|s, _| {
            let distance = s.state.iter().map(|x| x * x).sum::<f64>().sqrt();
            if first.is_none() && distance < 0.02 {
                return; // no goal yet
            }
            let from = *first.get_or_insert(distance);
            on_its_way |= distance < (1.0 - ON_ITS_WAY) * from;
        });
        if on_its_way {
            return;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    panic!("the arm was not on its way {ON_ITS_WAY_BOUND:?} after the suite was up (first distance {first:?})");
}

/// The share of the arm's way after which a fault is injected.
const ON_ITS_WAY: f64 = 0.25;
/// How long a suite that is up may take to cover [`ON_ITS_WAY`].
const ON_ITS_WAY_BOUND: Duration = Duration::from_secs(6);

/// `bag record --all` beside the whole running suite (cameras, joint states, /clock, every
/// node's topics: the traffic leaves no gaps) stops on time with `--duration` and at once on
/// SIGINT, each with a complete bag that rosbags reads, message by message, on every topic
/// the suite publishes (issue 11, item 1).
#[test]
fn bag_record_all_beside_the_suite_stops_on_time_and_on_sigint_with_readable_bags() {
    use std::process::Command;
    use std::time::Instant;
    let _alone = ONE_SUITE.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let domain = 143;
    let dir = tempfile::tempdir().expect("tempdir");
    let opts = SuiteOptions {
        bin_dir: Path::new(env!("CARGO_BIN_EXE_icub_sim")).parent().expect("bin dir").to_path_buf(),
        scene: repo().join("config/scenes/default.yaml"),
        domain: Some(domain),
        margin: None,
        log_dir: Some(dir.path().join("logs")),
        real_time_factor: 1.0,
        models: models(),
        planner_args: Vec::new(),
        vision_args: Vec::new(),
        namespace: None,
    };
    let suite = Suite::start(&opts).expect("suite");
    let recorder = |bag: &Path, duration: Option<&str>| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_cds_reach"));
        c.args(["bag", "record", "--all", "-o"]).arg(bag).env("ROS_DOMAIN_ID", domain.to_string());
        if let Some(d) = duration {
            c.args(["--duration", d]);
        }
        c.stdout(std::process::Stdio::null()).spawn().expect("recorder")
    };
    let (timed_bag, stopped_bag) = (dir.path().join("timed"), dir.path().join("stopped"));
    let started = Instant::now();
    let mut timed = recorder(&timed_bag, Some("4"));
    let mut stopped = recorder(&stopped_bag, None);
    let timed_status = common::wait_for_exit(&mut timed, Duration::from_secs(20));
    let timed_took = started.elapsed();
    common::interrupt(&stopped);
    let sent = Instant::now();
    let stopped_status = common::wait_for_exit(&mut stopped, Duration::from_secs(10));
    let sigint_took = sent.elapsed();
    suite.stop(Duration::from_secs(3));
    eprintln!(
        "--duration 4 ended {:.2} s after the start; SIGINT ended the other {:.2} s after the signal",
        timed_took.as_secs_f64(),
        sigint_took.as_secs_f64()
    );
    assert!(timed_status.is_some_and(|s| s.success()), "the timed recorder: {timed_status:?}");
    assert!(stopped_status.is_some_and(|s| s.success()), "the interrupted recorder: {stopped_status:?}");
    // the start-up (DDS discovery) comes before the 4 s; at most one second over
    assert!(timed_took < Duration::from_secs(5), "--duration 4 took {timed_took:?}");
    assert!(sigint_took < Duration::from_secs(1), "SIGINT took {sigint_took:?}");
    for bag in [&timed_bag, &stopped_bag] {
        let ours = BagReader::open(bag).expect("a complete bag");
        let out = Command::new(repo().join(".venv/bin/python"))
            .arg(repo().join("tests/peers/read_bag.py"))
            .arg(bag)
            .arg("--counts")
            .output()
            .expect("read_bag.py");
        assert!(out.status.success(), "rosbags: {}", String::from_utf8_lossy(&out.stderr));
        let counts: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
        let counts = &counts["rosbags_counts"];
        for t in &ours.metadata.topics_with_message_count {
            assert_eq!(
                counts[&t.topic_metadata.name].as_u64().unwrap_or(0),
                t.message_count,
                "{}: rosbags reads what metadata.yaml counts",
                t.topic_metadata.name
            );
        }
        for topic in [
            "/clock",
            "/icub/joint_states",
            "/icub/cam/left/image_raw",
            "/icub/cam/right/image_raw",
            "/vision/objects",
            "/cds/eye_state",
            "/planner/segment",
            "/tf",
            "/tf_static",
        ] {
            assert!(counts[topic].as_u64().unwrap_or(0) > 0, "{}: nothing on {topic}: {counts}", bag.display());
        }
        for topic in view_config_topics() {
            assert!(
                counts[&topic].as_u64().unwrap_or(0) > 0,
                "{}: the views show {topic}, not in {counts}",
                bag.display()
            );
        }
    }
}

/// Every topic the RViz config and the Foxglove layout of `config/views/` show.
fn view_config_topics() -> std::collections::BTreeSet<String> {
    fn walk_yaml(v: &serde_yaml::Value, out: &mut std::collections::BTreeSet<String>) {
        match v {
            serde_yaml::Value::Mapping(m) => {
                for (k, x) in m {
                    if let (Some(k), Some(t)) = (k.as_str(), x.get("Value").and_then(|t| t.as_str())) {
                        if k.ends_with("Topic") {
                            out.insert(t.to_string());
                        }
                    }
                    walk_yaml(x, out);
                }
            }
            serde_yaml::Value::Sequence(s) => s.iter().for_each(|x| walk_yaml(x, out)),
            _ => {}
        }
    }
    let mut topics = std::collections::BTreeSet::new();
    let rviz: serde_yaml::Value =
        serde_yaml::from_str(&std::fs::read_to_string(repo().join("config/views/cds_reach.rviz")).unwrap()).unwrap();
    walk_yaml(&rviz, &mut topics);
    let layout: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(repo().join("config/views/cds_reach.foxglove.json")).unwrap())
            .unwrap();
    for panel in layout["configById"].as_object().expect("panels").values() {
        topics.extend(panel["topics"].as_object().into_iter().flat_map(|t| t.keys().cloned()));
        topics.extend(panel["imageMode"]["imageTopic"].as_str().map(str::to_string));
        for path in panel["paths"].as_array().into_iter().flatten() {
            topics.extend(path["value"].as_str().and_then(|v| v.split('.').next()).map(str::to_string));
        }
    }
    assert!(topics.len() >= 8, "the views name {topics:?}");
    topics
}

/// `cds_reach study` on a slice (issue 27, deliverable 5; the full study is
/// `cds_reach study --without-avoidance`, docs/results/study.md): each trial its own demo,
/// judged from its bag as the paper judges people. Obs3 is passed anteriorly with the obstacle
/// fixated, at d_safety ± 1 cm, and grasped untouched (8, 8, 8 and 7 of 8 in the study of
/// 2026-12-24; the one not held had seed 2); obs8's obstacle is passed ventrally and never
/// fixated (people: 0 %, Fig. 3b; the study: 0 of 8); without avoidance the hand hits obs3
/// (footnote 4: always; the study: 8 of 8). The figures show the robot's and the people's
/// series. Domain 147.
#[test]
fn the_study_judges_its_trials_from_their_bags_as_the_paper_judges_people() {
    let _alone = ONE_SUITE.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let out = tempfile::tempdir().expect("tempdir").keep();
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_cds_reach"))
        .args(["study", "--positions", "3,8", "--trials", "1", "--without-avoidance", "--out"])
        .arg(&out)
        .env("ROS_DOMAIN_ID", "147")
        .status()
        .expect("cds_reach study");
    assert!(status.success(), "cds_reach study: {status}");
    let dir = std::fs::read_dir(&out).unwrap().filter_map(Result::ok).map(|e| e.path()).next().expect("a study folder");
    let study: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("study.json")).unwrap()).unwrap();
    let trial = |position: u64, avoidance: bool| {
        study["trials"]
            .as_array()
            .unwrap()
            .iter()
            .find(|t| t["position"] == position && t["avoidance"] == avoidance)
            .unwrap_or_else(|| panic!("no trial of obs{position} (avoidance {avoidance}) in {}", dir.display()))
            .clone()
    };
    let obs3 = trial(3, true);
    let m = &obs3["measures"];
    assert_eq!((m["side"].as_str(), m["obstacle_fixated"].as_bool()), (Some("anterior"), Some(true)), "obs3: {m}");
    let least = m["least_palm_obstacle_m"].as_f64().expect("obs3: a least distance");
    assert!((least - 0.071).abs() <= 0.01, "obs3 passed at {least:.3} m, d_safety 0.071 ± 0.01");
    assert!(obs3["target_held"] == true && obs3["obstacle_contact"] == false, "obs3: {obs3}");
    let obs8 = &trial(8, true)["measures"];
    assert_eq!(
        (obs8["side"].as_str(), obs8["obstacle_fixated"].as_bool()),
        (Some("ventral"), Some(false)),
        "obs8: {obs8}"
    );
    assert_eq!(trial(3, false)["obstacle_contact"], true, "without avoidance the hand hits obs3");
    let md = std::fs::read_to_string(dir.join("study.md")).unwrap();
    assert!(md.contains("| obs3 | 1 | 1 | 1 / 0 | anterior | 1 |") && md.contains("| obs3 | 1 of 1 |"), "{md}");
    let fig3 = png_check::Plot::open(&dir.join("fig3.png"));
    assert!(
        fig3.pixels_of([40, 90, 180]) > 500 && fig3.pixels_of([160, 160, 160]) > 500,
        "fig3: the robot's and the people's bars"
    );
    let fig4 = png_check::Plot::open(&dir.join("fig4.png"));
    assert!(
        fig4.pixels_of([200, 40, 40]) > 100 && fig4.pixels_of([40, 90, 180]) > 100,
        "fig4: a fixated and an unfixated trial's speed"
    );
    assert!(png_check::Plot::open(&dir.join("fig7.png")).pixels_of([200, 40, 40]) > 20, "fig7: obs3's exits");
}

/// Names follow the node (issue 29, item 5): two complete suites in one domain, one under
/// `/left_robot` (no obstacle) and one under `/right_robot` (the default scene), each
/// simulator's `/clock` remapped into its namespace, at half real time for two cores. Both
/// grasp and hold their glass, and nothing is published on the suite's un-namespaced topics.
/// Domain 148. The same by hand: `cds_reach suite --namespace /left_robot` beside another.
#[test]
fn two_suites_in_one_domain_under_their_own_namespaces_both_grasp_and_never_hear_each_other() {
    use cds_reach::msgs::cds_reach_msgs::SimGroundTruth;
    use cds_reach::msgs::sensor_msgs::JointState;
    use cds_reach::ros::{NodeShell, QosPreset};
    let _alone = ONE_SUITE.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let domain = 148;
    let dir = tempfile::tempdir().expect("tempdir").keep();
    let opts = |ns: &str, scene: &str| SuiteOptions {
        bin_dir: Path::new(env!("CARGO_BIN_EXE_icub_sim")).parent().expect("bin dir").to_path_buf(),
        scene: repo().join("config/scenes").join(scene),
        domain: Some(domain),
        margin: None,
        log_dir: Some(dir.join(ns.trim_start_matches('/'))),
        real_time_factor: 0.5,
        models: models(),
        planner_args: Vec::new(),
        vision_args: Vec::new(),
        namespace: Some(ns.to_string()),
    };
    let mut shell = NodeShell::start_on_domain(domain, "namespace_test", vec![], Vec::<String>::new()).expect("node");
    let mut left_in =
        shell.inbox::<SimGroundTruth>("/left_robot/icub/sim/ground_truth", QosPreset::Command).expect("sub");
    let mut right_in =
        shell.inbox::<SimGroundTruth>("/right_robot/icub/sim/ground_truth", QosPreset::Command).expect("sub");
    let mut global_in = shell.inbox::<JointState>("/icub/joint_states", QosPreset::SensorData).expect("sub");
    let left = Suite::start(&opts("/left_robot", "no_obstacle.yaml")).expect("the left suite");
    let right = Suite::start(&opts("/right_robot", "default.yaml")).expect("the right suite");
    let (mut left_held, mut right_held, mut global) = (None, None, 0);
    let started = std::time::Instant::now();
    while started.elapsed() < Duration::from_secs(90) && (left_held.is_none() || right_held.is_none()) {
        left_in.drain(|g, _| {
            if g.target_held && left_held.is_none() {
                left_held = Some(g.header.stamp.to_nanos() as f64 * 1e-9);
            }
        });
        right_in.drain(|g, _| {
            if g.target_held && right_held.is_none() {
                right_held = Some(g.header.stamp.to_nanos() as f64 * 1e-9);
            }
        });
        global += global_in.drain(|_, _| {});
        std::thread::sleep(Duration::from_millis(20));
    }
    left.stop(Duration::from_secs(3));
    right.stop(Duration::from_secs(3));
    eprintln!("held at sim time: left {left_held:?} s, right {right_held:?} s; logs {}", dir.display());
    assert!(
        left_held.is_some() && right_held.is_some(),
        "both hold their glass: left {left_held:?}, right {right_held:?}"
    );
    assert_eq!(global, 0, "joint states on the un-namespaced /icub/joint_states");
}
