//! The ROS shell of `vision_segmentation`: camera images (raw or compressed), camera infos and
//! joint states in, through the adapter into the pure [`VisionCore`], `/vision/objects` out.
//! What the node decides while pairs are silent and when the live classes change is in
//! [`super::silence`] and [`super::live_classes`].

use std::time::{Duration, Instant};

use tracing::Level;

use super::core::VisionCore;
use super::live_classes::LiveClasses;
use super::silence::PairSilence;
use super::{adapter, params};
use crate::msgs::cds_reach_msgs::{ObjectEstimate, ObjectEstimates};
use crate::msgs::sensor_msgs::{CameraInfo, CompressedImage, Image, JointState};
use crate::msgs::std_msgs::Header;
use crate::nodes::fault_log::FaultLog;
use crate::robot::{names, solve::gaze::GazeKinematics, Icub};
use crate::ros::compressed_image::{decompress, CompressedImageError, DecodeLimits};
use crate::ros::{spin::spin_every, Inbox, NodeShell, ParamSource, QosPreset};
use crate::types::{PinholeCamera, Side, Stereo};
use crate::vision::pipeline::StereoPipeline;

/// A camera's images, raw or compressed (PNG or JPEG, decoded here).
enum CameraInbox {
    Raw(Inbox<Image>),
    Compressed(Inbox<CompressedImage>),
}

impl CameraInbox {
    fn open(shell: &mut NodeShell, side: Side, transport: &str) -> anyhow::Result<Self> {
        let topic = |what: &str| format!("icub/cam/{side}/{what}");
        Ok(match transport {
            "raw" => CameraInbox::Raw(shell.inbox(&topic("image_raw"), QosPreset::SensorData)?),
            "compressed" => {
                CameraInbox::Compressed(shell.inbox(&topic("image_raw/compressed"), QosPreset::SensorData)?)
            }
            other => anyhow::bail!("image_transport '{other}' is neither raw nor compressed"),
        })
    }

    fn drain(&mut self, limits: DecodeLimits, mut f: impl FnMut(Result<Image, CompressedImageError>)) -> usize {
        match self {
            CameraInbox::Raw(inbox) => inbox.drain(|m, _| f(Ok(m))),
            CameraInbox::Compressed(inbox) => inbox.drain(|m, _| f(decompress(&m, limits))),
        }
    }
}

fn log((level, text): (Level, String)) {
    if level == Level::INFO {
        tracing::info!("{text}");
    } else {
        tracing::warn!("{text}");
    }
}

/// Runs the node until shutdown.
pub fn run() -> anyhow::Result<()> {
    let mut shell = NodeShell::start("vision_segmentation", params::specs())?;
    let config = params::pipeline_config(&shell)?;
    let limits = DecodeLimits::for_expected(config.image_width, config.image_height);
    let camera =
        PinholeCamera::from_fovy(config.image_width, config.image_height, shell.param_f64("fovy_deg").to_radians());
    let noise = shell.param_f64("centroid_noise_px");
    let pipeline = StereoPipeline::new(config)
        .map_err(|e| anyhow::anyhow!("pipeline: {e}"))?
        .with_centroid_noise(noise, shell.param_i64("noise_seed").unsigned_abs());
    if noise > 0.0 {
        tracing::info!("blob centroids get noise of SD {noise} px (seed {})", shell.param_i64("noise_seed"));
    }
    let mut core = VisionCore::new(pipeline, GazeKinematics::new(&Icub::load_default()?)?, camera);
    core.pose_tolerance_ns = (shell.param_f64("pose_tolerance") * 1e9) as i64;
    let transport = shell.param_string("image_transport");
    let mut images = Stereo {
        left: CameraInbox::open(&mut shell, Side::Left, &transport)?,
        right: CameraInbox::open(&mut shell, Side::Right, &transport)?,
    };
    let info = |side: Side| format!("icub/cam/{side}/camera_info");
    let mut infos = Stereo {
        left: shell.inbox::<CameraInfo>(&info(Side::Left), QosPreset::SensorData)?,
        right: shell.inbox::<CameraInfo>(&info(Side::Right), QosPreset::SensorData)?,
    };
    let mut joint_states = shell.inbox::<JointState>("icub/joint_states", QosPreset::SensorData)?;
    let out = shell.publisher::<ObjectEstimates>("vision/objects", QosPreset::Command)?;
    let mut silence = PairSilence::new(Duration::from_secs_f64(shell.param_f64("image_timeout")));
    let mut live = LiveClasses::default();
    let wall_start = Instant::now();
    let wall_ns = || wall_start.elapsed().as_nanos() as i64;
    let mut faults = FaultLog::default();

    spin_every(&mut shell, Duration::from_micros(500), |shell| {
        if live.due(wall_ns()) {
            let read = params::classes_from_params(shell, core.classes());
            live.offer(&mut core, read).map(log);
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
            images[side].drain(limits, |img| match img {
                Ok(img) => reports.extend(core.on_frame(side, adapter::frame(img))),
                Err(e) => {
                    if faults.first(&format!("compressed/{side}")) {
                        tracing::warn!("{side} compressed image not decoded: {e} (further failures not logged)");
                    }
                }
            });
        }
        for (kind, bad) in reports.iter().filter_map(|r| r.image_fault()) {
            if faults.first(&kind) {
                tracing::warn!("{bad} (further images with this kind of fault not logged)");
            }
        }
        silence.completed(reports.len(), wall_ns()).into_iter().for_each(log);
        for r in &reports {
            let _ = out.publish(adapter::estimates(r, core.labels()));
        }
        let (said, report_silence) = silence.check(wall_ns(), core.unmatched());
        said.map(log);
        if report_silence {
            let header = Header::new(shell.now(), names::ROOT);
            let status = ObjectEstimate::STATUS_NOT_SEEN;
            let _ = out.publish(adapter::all_with_status(core.labels(), header, status, "no stereo pair"));
        }
        Ok(true)
    })?;
    let (pairs, unmatched) = (silence.pairs(), core.unmatched());
    tracing::info!("vision_segmentation stopping after {pairs} stereo pairs ({unmatched} unmatched images)");
    Ok(())
}
