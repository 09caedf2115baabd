//! `cds_reach demo`, the main job: the paper's system on one scene. Starts `icub_sim`,
//! `vision_segmentation`, `forward_planner` and the five CDS nodes as separate processes
//! ([`crate::launch`]) and a bag recorder, shows the reach as it goes, runs to the lift or
//! a clear failure, stops every process, and writes a run folder: the bag, `report.json`
//! ([`crate::run_report`]), `top_view.png` (palm path, obstacle cylinders, via points,
//! predicted paths; like seed 002 Fig. 11) and `states.png` (eye, arm, hand states and the
//! palm speed over time; like Fig. 10/14), and each node's log.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use super::values;
use anyhow::Context as _;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use crate::bag::record::{record, RecordOptions};
use crate::bag::BagReader;
use crate::launch::{sibling_bin_dir, Suite, SuiteOptions};
use crate::msgs::cds_reach_msgs::{SimGroundTruth, TaskSegment};
use crate::plot::reach::{plot_states, plot_top_view, ObstacleDisc, Panel, Series, StatesView, TargetDisc, TopView};
use crate::ros::{NodeShell, QosPreset};
use crate::run_report::{analyse, RunReport, RunSeries};
use crate::sim::scene::Role;
use crate::sim::Scene;

/// Topics the run's bag keeps (everything but the camera images).
pub const RECORDED: &str = "^/(cds|planner|vision|clock|icub/sim|icub/joint_states|icub/[a-z_]+/command)";

#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Scene file (default: config/scenes/default.yaml).
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Longest run, sim ≈ wall seconds.
    #[arg(long, default_value_t = 40.0, value_parser = values::seconds)]
    pub timeout: f64,
    /// No progress display (logs only).
    #[arg(long)]
    pub headless: bool,
    /// The planner's margin (default: the scene's, else 5 cm).
    #[arg(long, value_parser = values::metres)]
    pub margin: Option<f64>,
    /// Parent of the run folder.
    #[arg(long, default_value = "out/demo")]
    pub out: PathBuf,
    /// Seed of the scene's random target and perturbation (default: the scene file's); the
    /// reseeded scene is written into the run folder and run from there.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Folder of the five CDS model files (default: config/models/), e.g. from `train models --out`.
    #[arg(long)]
    pub models: Option<PathBuf>,
    /// The ROS domain of the run (default: `ROS_DOMAIN_ID` if set, else the first of 100–199
    /// where nobody is heard, so that two demos on one network do not judge each other's robots).
    #[arg(long, value_parser = clap::value_parser!(u16).range(0..=232))]
    pub domain: Option<u16>,
    /// A parameter of the forward planner, `name:=value` as after `-p` (repeatable), e.g.
    /// `--planner-param max_orientation_error_deg:=12`.
    #[arg(long = "planner-param", value_name = "NAME:=VALUE")]
    pub planner_params: Vec<String>,
    /// A parameter of vision_segmentation, `name:=value` (repeatable), e.g.
    /// `--vision-param centroid_noise_px:=1.5`.
    #[arg(long = "vision-param", value_name = "NAME:=VALUE")]
    pub vision_params: Vec<String>,
}

/// Domains a demo looks for a quiet one in (some tests use domains here too: a demo started
/// beside a test run takes a quiet one).
const DEMO_DOMAINS: std::ops::RangeInclusive<u16> = 100..=199;

/// The demo's domain: `--domain`, else `ROS_DOMAIN_ID`, else the first quiet one of
/// [`DEMO_DOMAINS`], starting at one drawn from the process id (two demos started together
/// try different ones first).
fn choose_domain(explicit: Option<u16>) -> anyhow::Result<u16> {
    if let Some(d) = explicit {
        return Ok(d);
    }
    if std::env::var_os("ROS_DOMAIN_ID").is_some_and(|v| !v.is_empty()) {
        return Ok(crate::ros::domain::domain_id_from_env()?);
    }
    let (lo, n) = (*DEMO_DOMAINS.start(), DEMO_DOMAINS.len() as u16);
    let start = (std::process::id() % u32::from(n)) as u16;
    let candidates = (0..n).map(|k| lo + (start + k) % n);
    crate::ros::domain::first_quiet(candidates, Duration::from_millis(1500))?
        .ok_or_else(|| anyhow::anyhow!("no quiet ROS domain in {DEMO_DOMAINS:?}; give one with --domain"))
}

/// How long the hold is watched after the lift begins (s).
const HOLD_WATCH: f64 = 2.5;

pub fn run(args: DemoArgs) -> anyhow::Result<()> {
    anyhow::ensure!(args.timeout.is_finite() && args.timeout > 0.0, "--timeout must be positive");
    let mut scene_file = args.scene.as_deref().map_or_else(Scene::default_file, Scene::find);
    let mut scene = Scene::load(&scene_file)?;
    let domain = choose_domain(args.domain)?;
    // every participant of the run (this process's, the recorder's, the eight nodes') is on it;
    // set before any thread of this process starts
    std::env::set_var("ROS_DOMAIN_ID", domain.to_string());
    eprintln!("the run is on ROS domain {domain} (rclpy tools join it with ROS_DOMAIN_ID={domain})");
    let seed_tag = args.seed.map(|s| format!("_seed{s}")).unwrap_or_default();
    let stamp = chrono::Utc::now().format("%Y%m%d_%H%M%S");
    let run_dir = args.out.join(format!("{}{seed_tag}_{stamp}", scene.name));
    std::fs::create_dir_all(&run_dir)?;
    if let Some(seed) = args.seed {
        let text = std::fs::read_to_string(&scene_file)?;
        let seeded = run_dir.join("scene.yaml");
        std::fs::write(&seeded, Scene::reseeded(&text, &scene_file, seed)?)?;
        scene = Scene::load(&seeded)?;
        scene_file = seeded;
    }
    let opts = SuiteOptions {
        bin_dir: sibling_bin_dir()?,
        scene: scene_file.clone(),
        domain: Some(domain),
        margin: args.margin.or(scene.planner_margin),
        log_dir: Some(run_dir.join("logs")),
        real_time_factor: 1.0,
        models: args.models.clone(),
        planner_args: args.planner_params.iter().flat_map(|p| ["-p".to_string(), p.clone()]).collect(),
        vision_args: args.vision_params.iter().flat_map(|p| ["-p".to_string(), p.clone()]).collect(),
        namespace: None,
    };
    let mut shell = NodeShell::start_with_args("cds_reach_demo", vec![], Vec::<String>::new())?;
    let mut truth_in = shell.inbox::<SimGroundTruth>("/icub/sim/ground_truth", QosPreset::Command)?;
    let mut segment_in = shell.inbox::<TaskSegment>("/planner/segment", QosPreset::LatchedState)?;
    let bag_dir = run_dir.join("bag");
    let recorder = {
        let ctx = crate::ros::domain::context_from_env()?;
        let shutdown = shell.shutdown.clone();
        let rec = RecordOptions {
            regex: Some(regex::Regex::new(RECORDED)?),
            duration: Some(Duration::from_secs_f64(args.timeout + 5.0)),
            ..Default::default()
        };
        let dir = bag_dir.clone();
        std::thread::spawn(move || record(&ctx, &dir, &rec, &shutdown, |_| {}))
    };
    let mut suite = Suite::start(&opts)?;
    let bar = if args.headless { ProgressBar::hidden() } else { ProgressBar::new_spinner() };
    if let Ok(style) = ProgressStyle::with_template("{spinner} {elapsed_precise} {msg}") {
        bar.set_style(style);
    }
    let started = Instant::now();
    let mut lift_since: Option<Instant> = None;
    let mut segment = String::from("waiting for the planner");
    let end = loop {
        if shell.shutdown.requested() {
            break "interrupted".to_string();
        }
        if let Some((name, status)) = suite.exited().first() {
            break format!("{name} exited ({status})");
        }
        if started.elapsed().as_secs_f64() > args.timeout {
            break format!("timeout after {:.0} s", args.timeout);
        }
        if let Some(s) = segment_in.latest() {
            if s.kind == TaskSegment::KIND_STOP {
                break format!("the planner stopped the reach: {}", s.reason);
            }
            segment = format!("segment {} → {}", s.index, s.visual_target_label);
            if s.final_segment && lift_since.is_none() {
                lift_since = Some(Instant::now());
            }
        }
        if let Some(g) = truth_in.latest() {
            let p = &g.palm_pose.position;
            bar.set_message(format!(
                "{segment} | palm ({:.3}, {:.3}, {:.3}) | grasped {} | obstacle touched {}",
                p.x, p.y, p.z, g.target_grasped, g.obstacle_touched
            ));
        }
        if lift_since.is_some_and(|t| t.elapsed().as_secs_f64() > HOLD_WATCH) {
            break "lift done".to_string();
        }
        bar.tick();
        std::thread::sleep(Duration::from_millis(50));
    };
    bar.finish_and_clear();
    let killed = suite.stop(Duration::from_secs(3));
    shell.shutdown.request();
    let meta = recorder.join().map_err(|_| anyhow::anyhow!("recorder thread panicked"))??;
    let reader = BagReader::open(&bag_dir)?;
    let (report, series) = analyse(&reader.messages()?);
    std::fs::write(run_dir.join("report.json"), serde_json::to_string_pretty(&report)?)?;
    plots(&scene, &report, &series, &run_dir)?;
    println!("{}", summary(&scene.name, &end, &report, meta.message_count, &killed));
    println!("run folder: {}", run_dir.display());
    Ok(())
}

fn summary(scene: &str, end: &str, r: &RunReport, messages: u64, killed: &[&str]) -> String {
    let tags: Vec<String> = r.tags.iter().map(|t| format!("{} {} {}", t.label, t.tag, t.side.unwrap_or("-"))).collect();
    format!(
        "scene {scene}: {end}; success {} ({})\n\
         time to grasp {}, min palm–obstacle {}, min arm–obstacle {}, obstacle contact {} ({} steps), gaze left the obstacle {} before the arm\n\
         tags [{}], re-plans {}, segments {}, palm speed max {:.2} m/s, min near a via point {}\n\
         bag: {messages} messages{}",
        r.success,
        r.reason,
        r.time_to_grasp_s.map_or("-".into(), |t| format!("{t:.2} s")),
        r.min_palm_obstacle_m.map_or("-".into(), |d| format!("{d:.3} m")),
        r.min_arm_obstacle_m.map_or("-".into(), |d| format!("{d:.3} m")),
        r.obstacle_contact,
        r.obstacle_contact_steps,
        r.gaze_exit_lead_s.map_or("-".into(), |t| format!("{t:.3} s")),
        tags.join(", "),
        r.replans,
        r.segments.len(),
        r.arm_speed_max,
        r.arm_speed_min_near_via.map_or("-".into(), |v| format!("{v:.3} m/s")),
        if killed.is_empty() { String::new() } else { format!("; killed after SIGINT: {killed:?}") },
    )
}

fn plots(scene: &Scene, r: &RunReport, s: &RunSeries, dir: &std::path::Path) -> anyhow::Result<()> {
    let arr = |p: &nalgebra::Point3<f64>| [p.x, p.y, p.z];
    let palm: Vec<[f64; 3]> = s.palm.iter().map(|(_, p)| arr(p)).collect();
    let predicted: Vec<Vec<[f64; 3]>> = s.predicted_paths.iter().map(|p| p.iter().map(arr).collect()).collect();
    let margin = scene.planner_margin.unwrap_or(crate::plan::passing::MARGIN);
    let mut obstacles = Vec::new();
    let mut target = None;
    for o in &scene.objects {
        let centre =
            s.objects.iter().find(|(n, _)| *n == o.name).map(|(_, p)| arr(p)).unwrap_or([o.xy[0], o.xy[1], 0.0]);
        if o.role == Role::Target {
            target = Some(TargetDisc { centre, radius: o.shape.radius() });
        } else {
            let tagged = r.tags.iter().any(|t| t.label == o.name && t.tag != "none");
            obstacles.push(ObstacleDisc { label: o.name.clone(), centre, radius: o.shape.radius(), margin, tagged });
        }
    }
    let via: Vec<[f64; 3]> = s.via_points.iter().map(arr).collect();
    let approach: Vec<[f64; 3]> = s.approach_points.iter().map(arr).collect();
    let title = format!("{}: palm path, predicted paths, obstacle cylinders, via and approach points", scene.name);
    let view = TopView {
        title: &title,
        palm_path: &palm,
        predicted_paths: &predicted,
        obstacles: &obstacles,
        via_points: &via,
        approach_points: &approach,
        target,
    };
    plot_top_view(&view, &dir.join("top_view.png")).context("top view")?;
    let series = |name: &str, v: &[(f64, f64)]| Series {
        name: name.into(),
        t: v.iter().map(|x| x.0).collect(),
        values: v.iter().map(|x| x.1).collect(),
    };
    let panels = [
        Panel { label: "eye |ξe| [px]".into(), series: vec![series("gaze", &s.eye)] },
        Panel { label: "arm |ξa| [m]".into(), series: vec![series("arm", &s.arm)] },
        Panel { label: "hand |ξh| [rad]".into(), series: vec![series("hand", &s.hand)] },
        Panel { label: "palm speed [m/s]".into(), series: vec![series("palm", &s.speed)] },
    ];
    let title = format!("{}: CDS states over time", scene.name);
    plot_states(&StatesView { title: &title, panels: &panels, events: &s.events }, &dir.join("states.png"))
        .context("states")?;
    Ok(())
}
