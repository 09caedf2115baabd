//! `vision_segmentation`: stereo colour segmentation of the iCub's eye cameras (seed 002
//! §3.4) as a ROS 2 node. The controller's only source of object positions.
//!
//! Takes `/icub/cam/{left,right}/image_raw` (+ `camera_info`) and `/icub/joint_states`
//! (camera poses from the head kinematics at the images' stamp); publishes
//! `/vision/objects` (cds_reach_msgs/ObjectEstimates) once per stereo pair. Object classes
//! and colours are ROS parameters (`config/vision_segmentation.yaml`); the pipeline's
//! sizes and thresholds are `config/vision_pipeline.yaml`. With no images for
//! `image_timeout` seconds it publishes every class as not seen, never a stale position.

use std::time::{Duration, Instant};

use cds_reach::kin::gaze::GazeKinematics;
use cds_reach::kin::Icub;
use cds_reach::msgs::cds_reach_msgs::{ObjectEstimate, ObjectEstimates};
use cds_reach::msgs::sensor_msgs::{CameraInfo, Image, JointState};
use cds_reach::msgs::std_msgs::Header;
use cds_reach::ros::params::positive;
use cds_reach::ros::watchdog::{Watchdog, WatchdogEvent};
use cds_reach::ros::{NodeShell, ParamSpec, QosPreset};
use cds_reach::vision::node_core::{Side, VisionNodeCore};
use cds_reach::vision::pipeline::{StereoPipeline, StereoPipelineConfig};
use cds_reach::vision::triangulation::PinholeIntrinsics;

const CLASS_KEYS: [&str; 2] = ["target", "obstacle"];

fn specs() -> Vec<ParamSpec> {
    vec![
        ParamSpec::string("pipeline_config", "config/vision_pipeline.yaml", "log-polar, morphology, thresholds"),
        ParamSpec::f64("fovy_deg", 50.0, "camera field of view until camera_info arrives [deg]").with_check(positive),
        ParamSpec::f64("pose_tolerance", 0.05, "largest image–joint-state stamp gap [s]").with_check(positive),
        ParamSpec::f64("image_timeout", 1.0, "silence after which every class is reported not seen [s]")
            .with_check(positive),
        ParamSpec::f64_array("target.chroma_r", &[0.55, 1.0], "target: normalised r range"),
        ParamSpec::f64_array("target.chroma_g", &[0.0, 0.3], "target: normalised g range"),
        ParamSpec::f64("target.min_brightness", 12.0, "target: least R+G+B/3"),
        ParamSpec::f64("target.width_m", 0.06, "target: width for the size cue [m]"),
        ParamSpec::f64("target.height_m", 0.11, "target: height for the size cue [m]"),
        ParamSpec::f64_array("obstacle.chroma_r", &[0.0, 0.3], "obstacle: normalised r range"),
        ParamSpec::f64_array("obstacle.chroma_g", &[0.5, 1.0], "obstacle: normalised g range"),
        ParamSpec::f64("obstacle.min_brightness", 12.0, "obstacle: least R+G+B/3"),
        ParamSpec::f64("obstacle.width_m", 0.04, "obstacle: width for the size cue [m]"),
        ParamSpec::f64("obstacle.height_m", 0.12, "obstacle: height for the size cue [m]"),
    ]
}

/// The pipeline file with the classes' colours and sizes taken from the ROS parameters.
fn pipeline_config(shell: &NodeShell) -> anyhow::Result<StereoPipelineConfig> {
    let file = cds_reach::paths::resolve(&shell.param_string("pipeline_config"));
    let text = std::fs::read_to_string(&file).map_err(|e| anyhow::anyhow!("{}: {e}", file.display()))?;
    let mut config = StereoPipelineConfig::from_yaml(&text).map_err(|e| anyhow::anyhow!("{}: {e}", file.display()))?;
    for key in CLASS_KEYS {
        let range = |name: &str| -> anyhow::Result<[f64; 2]> {
            match shell.param_f64_array(&format!("{key}.{name}")).as_slice() {
                [lo, hi] if lo <= hi => Ok([*lo, *hi]),
                other => anyhow::bail!("parameter {key}.{name}: expected [min, max], got {other:?}"),
            }
        };
        let Some(class) = config.classes.iter_mut().find(|c| c.label == key) else { continue };
        class.chroma.r = range("chroma_r")?;
        class.chroma.g = range("chroma_g")?;
        class.min_brightness = shell.param_f64(&format!("{key}.min_brightness"));
        if let Some(size) = class.known_size.as_mut() {
            size.width_m = shell.param_f64(&format!("{key}.width_m"));
            size.height_m = shell.param_f64(&format!("{key}.height_m"));
        }
    }
    Ok(config)
}

fn run() -> anyhow::Result<()> {
    let mut shell = NodeShell::start("vision_segmentation", specs())?;
    let config = pipeline_config(&shell)?;
    let (w, h) = (config.image_width, config.image_height);
    let pipeline = StereoPipeline::new(config).map_err(|e| anyhow::anyhow!("pipeline: {e}"))?;
    let gaze = GazeKinematics::new(&Icub::load_default()?)?;
    let intrinsics = PinholeIntrinsics::from_fovy(w, h, shell.param_f64("fovy_deg").to_radians());
    let mut core = VisionNodeCore::new(pipeline, gaze, intrinsics);
    core.pose_tolerance_ns = (shell.param_f64("pose_tolerance") * 1e9) as i64;

    let mut left_in = shell.inbox::<Image>("/icub/cam/left/image_raw", QosPreset::SensorData)?;
    let mut right_in = shell.inbox::<Image>("/icub/cam/right/image_raw", QosPreset::SensorData)?;
    let mut left_info = shell.inbox::<CameraInfo>("/icub/cam/left/camera_info", QosPreset::SensorData)?;
    let mut right_info = shell.inbox::<CameraInfo>("/icub/cam/right/camera_info", QosPreset::SensorData)?;
    let mut js_in = shell.inbox::<JointState>("/icub/joint_states", QosPreset::SensorData)?;
    let out = shell.publisher::<ObjectEstimates>("/vision/objects", QosPreset::Command)?;
    let timeout = Duration::from_secs_f64(shell.param_f64("image_timeout"));
    let mut watchdog = Watchdog::new("camera images", timeout);
    let wall_start = Instant::now();
    let wall_ns = || wall_start.elapsed().as_nanos() as i64;
    let mut last_silence_report = Instant::now();
    let mut pairs: u64 = 0;

    while !shell.shutdown.requested() {
        js_in.drain(|js, _| core.on_joint_state(&js));
        if let Some(i) = left_info.latest() {
            core.on_camera_info(Side::Left, &i);
        }
        if let Some(i) = right_info.latest() {
            core.on_camera_info(Side::Right, &i);
        }
        let mut results = Vec::new();
        let mut got_image = false;
        left_in.drain(|img, _| {
            got_image = true;
            results.extend(core.on_image(Side::Left, img));
        });
        right_in.drain(|img, _| {
            got_image = true;
            results.extend(core.on_image(Side::Right, img));
        });
        if got_image {
            if let Some(WatchdogEvent::Recovered) = watchdog.feed(wall_ns()) {
                tracing::info!("camera images are back");
            }
        }
        for r in results {
            pairs += 1;
            if pairs == 1 {
                tracing::info!("first stereo pair processed");
            }
            let _ = out.publish(r);
        }
        let (_, event) = watchdog.check(wall_ns());
        if let Some(WatchdogEvent::Expired { silent_for }) = event {
            tracing::warn!("no camera images for {:.1} s: reporting every class as not seen", silent_for.as_secs_f64());
        }
        if watchdog.must_hold(wall_ns()) && pairs > 0 && last_silence_report.elapsed() > Duration::from_millis(200) {
            last_silence_report = Instant::now();
            let header = Header::new(shell.now(), "root_link");
            let _ = out.publish(core.all_with_status(header, ObjectEstimate::STATUS_NOT_SEEN, "no camera images"));
        }
        std::thread::sleep(Duration::from_micros(500));
    }
    tracing::info!("vision_segmentation stopping after {pairs} stereo pairs ({} unmatched images)", core.unmatched);
    Ok(())
}

fn main() {
    if let Err(e) = run() {
        eprintln!("vision_segmentation: {e:#}");
        std::process::exit(1);
    }
}
