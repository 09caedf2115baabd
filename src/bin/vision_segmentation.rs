//! `vision_segmentation`: stereo colour segmentation of the iCub's eye cameras (seed 002
//! §3.4) as a ROS 2 node. The controller's only source of object positions.
//!
//! Takes `/icub/cam/{left,right}/image_raw` (or, with `image_transport: compressed`,
//! `image_raw/compressed`) (+ `camera_info`) and `/icub/joint_states`
//! (camera poses from the head kinematics at the images' stamp); publishes
//! `/vision/objects` (cds_reach_msgs/ObjectEstimates) once per stereo pair. Object classes
//! and colours are ROS parameters (`config/vision_segmentation.yaml`); the pipeline's
//! sizes and thresholds are `config/vision_pipeline.yaml`. With no completed stereo pair for
//! `image_timeout` seconds (no images, one camera dead, stamps that never pair) it publishes
//! every class as not seen, never a stale position.

use std::time::{Duration, Instant};

use cds_reach::msgs::cds_reach_msgs::{ObjectEstimate, ObjectEstimates};
use cds_reach::msgs::sensor_msgs::{CameraInfo, CompressedImage, Image, JointState};
use cds_reach::msgs::std_msgs::Header;
use cds_reach::nodes::fault_log::FaultLog;
use cds_reach::nodes::vision_segmentation::core::{VisionCore, VisionReport};
use cds_reach::nodes::vision_segmentation::{adapter, params};
use cds_reach::nodes::watchdog::{Watchdog, WatchdogEvent};
use cds_reach::robot::{names, solve::gaze::GazeKinematics, Icub};
use cds_reach::ros::compressed_image::{decompress, CompressedImageError};
use cds_reach::ros::{spin::spin_every, Inbox, NodeShell, QosPreset};
use cds_reach::types::{PinholeCamera, Side, Stereo};
use cds_reach::vision::pipeline::StereoPipeline;

/// A camera's images, raw or compressed (PNG or JPEG, decoded here).
enum CameraInbox {
    Raw(Inbox<Image>),
    Compressed(Inbox<CompressedImage>),
}

impl CameraInbox {
    fn drain(&mut self, mut f: impl FnMut(Result<Image, CompressedImageError>)) -> usize {
        match self {
            CameraInbox::Raw(inbox) => inbox.drain(|m, _| f(Ok(m))),
            CameraInbox::Compressed(inbox) => inbox.drain(|m, _| f(decompress(&m))),
        }
    }
}

fn run() -> anyhow::Result<()> {
    let mut shell = NodeShell::start("vision_segmentation", params::specs())?;
    let config = params::pipeline_config(&shell)?;
    let camera =
        PinholeCamera::from_fovy(config.image_width, config.image_height, shell.param_f64("fovy_deg").to_radians());
    let pipeline = StereoPipeline::new(config).map_err(|e| anyhow::anyhow!("pipeline: {e}"))?;
    let mut core = VisionCore::new(pipeline, GazeKinematics::new(&Icub::load_default()?)?, camera);
    core.pose_tolerance_ns = (shell.param_f64("pose_tolerance") * 1e9) as i64;

    let topic = |side: Side, what: &str| format!("/icub/cam/{side}/{what}");
    let mut images = match shell.param_string("image_transport").as_str() {
        "raw" => Stereo {
            left: CameraInbox::Raw(shell.inbox(&topic(Side::Left, "image_raw"), QosPreset::SensorData)?),
            right: CameraInbox::Raw(shell.inbox(&topic(Side::Right, "image_raw"), QosPreset::SensorData)?),
        },
        "compressed" => Stereo {
            left: CameraInbox::Compressed(
                shell.inbox(&topic(Side::Left, "image_raw/compressed"), QosPreset::SensorData)?,
            ),
            right: CameraInbox::Compressed(
                shell.inbox(&topic(Side::Right, "image_raw/compressed"), QosPreset::SensorData)?,
            ),
        },
        other => anyhow::bail!("image_transport '{other}' is neither raw nor compressed"),
    };
    let mut infos = Stereo {
        left: shell.inbox::<CameraInfo>(&topic(Side::Left, "camera_info"), QosPreset::SensorData)?,
        right: shell.inbox::<CameraInfo>(&topic(Side::Right, "camera_info"), QosPreset::SensorData)?,
    };
    let mut joint_states = shell.inbox::<JointState>("/icub/joint_states", QosPreset::SensorData)?;
    let out = shell.publisher::<ObjectEstimates>("/vision/objects", QosPreset::Command)?;
    // fed by completed stereo pairs: a dead camera, or stamps that never pair, leave the
    // images flowing and the estimates silent
    let image_timeout = Duration::from_secs_f64(shell.param_f64("image_timeout"));
    let mut watchdog = Watchdog::new("stereo pairs", image_timeout);
    let wall_start = Instant::now();
    let wall_ns = || wall_start.elapsed().as_nanos() as i64;
    let mut last_silence_report = Instant::now();
    let mut pairs: u64 = 0;
    let mut faults = FaultLog::default();
    let mut last_param_check = Instant::now();
    let mut refused_classes = None;

    spin_every(&mut shell, Duration::from_micros(500), |shell| {
        // the classes' colours, thresholds and sizes are live parameters
        if last_param_check.elapsed() >= CLASS_PARAM_PERIOD {
            last_param_check = Instant::now();
            match params::classes_from_params(shell, core.classes()) {
                Ok(classes) if classes != core.classes() && refused_classes.as_ref() != Some(&classes) => {
                    match core.set_classes(classes.clone()) {
                        Ok(()) => tracing::info!("colour classes updated from the parameters"),
                        Err(e) => {
                            tracing::warn!("colour classes not changed: {e}");
                            refused_classes = Some(classes);
                        }
                    }
                }
                Ok(_) => {}
                Err(e) => tracing::warn!("colour classes not changed: {e}"),
            }
        }
        joint_states.drain(|js, _| match adapter::head_reading(&js) {
            Ok(r) => core.on_head_reading(r),
            Err(why) => {
                if faults.first("joint_state") {
                    tracing::warn!("{why}: not used for the camera poses (further bad joint states not logged)");
                }
            }
        });
        for side in Side::BOTH {
            if let Some(info) = infos[side].latest() {
                if let Err(why) = core.on_camera(side, adapter::camera(&info)) {
                    if faults.first(&format!("camera_info/{side}")) {
                        tracing::warn!("{why} (further bad camera_info of this camera not logged)");
                    }
                }
            }
        }
        let mut reports = Vec::new();
        for side in Side::BOTH {
            images[side].drain(|img| match img {
                Ok(img) => reports.extend(core.on_frame(side, adapter::frame(img))),
                Err(e) => {
                    if faults.first(&format!("compressed/{side}")) {
                        tracing::warn!("{side} compressed image not decoded: {e} (further failures not logged)");
                    }
                }
            });
        }
        for r in &reports {
            if let Some((kind, bad)) = bad_image(r) {
                if faults.first(&kind) {
                    tracing::warn!("{bad} (further images with this kind of fault not logged)");
                }
            }
        }
        if !reports.is_empty() && watchdog.feed(wall_ns()) == Some(WatchdogEvent::Recovered) {
            tracing::info!("stereo pairs are back");
        }
        for r in &reports {
            pairs += 1;
            if pairs == 1 {
                tracing::info!("first stereo pair processed");
            }
            let _ = out.publish(adapter::estimates(r, core.labels()));
        }
        if let (_, Some(WatchdogEvent::Expired { silent_for })) = watchdog.check(wall_ns()) {
            tracing::warn!(
                "no stereo pair for {:.1} s ({} unmatched images): reporting every class as not seen",
                silent_for.as_secs_f64(),
                core.unmatched()
            );
        }
        // also before the first pair, once the deadline has passed since the start
        let waited = pairs > 0 || wall_start.elapsed() > image_timeout;
        if watchdog.must_hold(wall_ns()) && waited && last_silence_report.elapsed() > Duration::from_millis(200) {
            last_silence_report = Instant::now();
            let header = Header::new(shell.now(), names::ROOT);
            let silent =
                adapter::all_with_status(core.labels(), header, ObjectEstimate::STATUS_NOT_SEEN, "no stereo pair");
            let _ = out.publish(silent);
        }
        Ok(true)
    })?;
    tracing::info!("vision_segmentation stopping after {pairs} stereo pairs ({} unmatched images)", core.unmatched());
    Ok(())
}

/// How often the live class parameters are read again.
const CLASS_PARAM_PERIOD: Duration = Duration::from_millis(200);

/// The fault of a pair whose images the pipeline refused (wrong encoding, size, step,
/// truncated data), if it did: its kind (camera and error, for logging once) and text.
fn bad_image(report: &VisionReport) -> Option<(String, String)> {
    let VisionReport::BadImage { camera, error, .. } = report else {
        return None;
    };
    Some((format!("image/{camera}/{:?}", std::mem::discriminant(error)), format!("bad {camera} image: {error}")))
}

fn main() {
    if let Err(e) = run() {
        eprintln!("vision_segmentation: {e:#}");
        std::process::exit(1);
    }
}
