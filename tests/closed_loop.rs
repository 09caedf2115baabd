//! The paper's system as separate processes against the simulated iCub (real DDS, real
//! MuJoCo): icub_sim, vision_segmentation, forward_planner and the five CDS nodes, with a
//! bag recorded and read back into a run report. Domains 91–92.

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

/// Runs the suite on `scene` for `seconds` and reads its bag back.
fn run(scene: &str, domain: u16, seconds: f64) -> (RunReport, RunSeries, Scene) {
    let dir = tempfile::tempdir().expect("tempdir").keep();
    let scene_file = repo().join("config/scenes").join(scene);
    let loaded = Scene::load(&scene_file).expect("scene");
    let opts = SuiteOptions {
        bin_dir: Path::new(env!("CARGO_BIN_EXE_icub_sim")).parent().expect("bin dir").to_path_buf(),
        scene: scene_file,
        domain: Some(domain),
        margin: loaded.planner_margin,
        log_dir: Some(dir.join("logs")),
        real_time_factor: 1.0,
    };
    let ctx = context_on(domain).expect("context");
    let bag = dir.join("bag");
    let rec_bag = bag.clone();
    let recorder = std::thread::spawn(move || {
        let options = RecordOptions {
            regex: Some(regex::Regex::new(RECORDED).unwrap()),
            duration: Some(Duration::from_secs_f64(seconds)),
            ..Default::default()
        };
        record(&ctx, &rec_bag, &options, &ShutdownFlag::manual(), |_| {})
    });
    let suite = Suite::start(&opts).expect("suite");
    recorder.join().expect("recorder thread").expect("recording");
    suite.stop(Duration::from_secs(3));
    let (report, series) = analyse(&BagReader::open(&bag).expect("bag").messages().expect("messages"));
    eprintln!("{scene}: {}\nlogs: {}", serde_json::to_string_pretty(&report).unwrap(), dir.display());
    (report, series, loaded)
}

/// Where the palm crossed the line y = `y` (first crossing), if it did.
fn crossing(series: &RunSeries, y: f64) -> Option<nalgebra::Point3<f64>> {
    series.palm.windows(2).find(|w| (w[0].1.y - y) * (w[1].1.y - y) <= 0.0).map(|w| w[1].1)
}

#[test]
fn an_obstacle_on_the_hand_target_line_is_tagged_and_passed_anterior_at_the_safety_distance() {
    let (report, series, scene) = run("human_obs4.yaml", 91, 14.0);
    let tag = report.tags.iter().find(|t| t.label == "obstacle").expect("the obstacle is in the plan");
    assert_eq!((tag.tag, tag.side), ("certain", Some("anterior")));
    let via = report.segments.iter().position(|s| s.kind == "via" && s.visual_target == "obstacle");
    let grasp = report.segments.iter().position(|s| s.kind == "grasp" && s.visual_target == "target");
    assert!(matches!((via, grasp), (Some(v), Some(g)) if v < g), "segments: {:?}", report.segments);
    let obstacle = scene.objects.iter().find(|o| o.name == "obstacle").unwrap();
    let at = crossing(&series, obstacle.xy[1]).expect("the palm passes the obstacle");
    // anterior: the palm passes on the far side (−x), palm centre to obstacle centre along x
    let clearance = obstacle.xy[0] - at.x;
    assert!(clearance >= 0.071 - 0.01, "passed at {clearance:.3} m along x (palm {at})");
}

#[test]
fn an_obstacle_far_out_of_the_way_is_ignored_and_the_palm_reaches_the_target() {
    let (report, series, scene) = run("human_obs8.yaml", 92, 14.0);
    let tag = report.tags.iter().find(|t| t.label == "obstacle").expect("the obstacle is in the plan");
    assert_eq!(tag.tag, "none");
    assert!(report.segments.iter().all(|s| s.kind != "via" && s.visual_target != "obstacle"), "{:?}", report.segments);
    let target = scene.objects.iter().find(|o| o.name == "target").unwrap();
    let nearest = series
        .palm
        .iter()
        .map(|(_, p)| ((p.x - target.xy[0]).powi(2) + (p.y - target.xy[1]).powi(2)).sqrt())
        .fold(f64::INFINITY, f64::min);
    assert!(nearest < 0.06, "the palm came within {nearest:.3} m of the target's axis");
}
