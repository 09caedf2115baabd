//! The node's ROS parameters (`config/vision_segmentation.yaml`) and the pipeline settings
//! they make, with the object classes' colours and sizes taken from them.

use crate::ros::params::interval;
use crate::ros::{NodeShell, ParamSource, ParamSpec};
use crate::vision::pipeline::StereoPipelineConfig;
use crate::vision::ColourClassConfig;

/// Classes whose colours and sizes are parameters.
const CLASS_KEYS: [&str; 2] = ["target", "obstacle"];

/// The node's parameters; the classes' colours, thresholds and sizes are live.
pub fn specs() -> Vec<ParamSpec> {
    let specs = vec![
        ParamSpec::string("pipeline_config", "config/vision_pipeline.yaml", "log-polar, morphology, thresholds"),
        ParamSpec::f64("fovy_deg", 50.0, "camera field of view until camera_info arrives [deg]").with_range(1.0, 170.0),
        ParamSpec::string(
            "image_transport",
            "raw",
            "raw: image_raw (sensor_msgs/Image); compressed: image_raw/compressed (PNG or JPEG, sensor_msgs/CompressedImage)",
        ),
        ParamSpec::f64(
            "centroid_noise_px",
            0.0,
            "noise added to every blob centroid, normal with this SD, for studies [px]; 0: none",
        )
        .with_range(0.0, 20.0),
        ParamSpec::i64("noise_seed", 0, "seed of the centroid noise").with_range(0.0, 1e15),
        ParamSpec::f64("pose_tolerance", 0.05, "largest image–joint-state stamp gap [s]").with_range(1e-4, 1.0),
        ParamSpec::f64("image_timeout", 1.0, "silence after which every class is reported not seen [s]")
            .with_range(0.01, 60.0),
        ParamSpec::f64_array("target.chroma_r", &[0.55, 1.0], "target: normalised r range")
            .with_range(0.0, 1.0)
            .with_check(interval),
        ParamSpec::f64_array("target.chroma_g", &[0.0, 0.3], "target: normalised g range")
            .with_range(0.0, 1.0)
            .with_check(interval),
        ParamSpec::f64("target.min_brightness", 12.0, "target: least R+G+B/3").with_range(0.0, 255.0),
        ParamSpec::f64("target.width_m", 0.04, "target: width for the size cue [m]").with_range(0.001, 1.0),
        ParamSpec::f64("target.height_m", 0.12, "target: height for the size cue [m]").with_range(0.001, 1.0),
        ParamSpec::f64_array("obstacle.chroma_r", &[0.0, 0.3], "obstacle: normalised r range")
            .with_range(0.0, 1.0)
            .with_check(interval),
        ParamSpec::f64_array("obstacle.chroma_g", &[0.5, 1.0], "obstacle: normalised g range")
            .with_range(0.0, 1.0)
            .with_check(interval),
        ParamSpec::f64("obstacle.min_brightness", 12.0, "obstacle: least R+G+B/3").with_range(0.0, 255.0),
        ParamSpec::f64("obstacle.width_m", 0.04, "obstacle: width for the size cue [m]").with_range(0.001, 1.0),
        ParamSpec::f64("obstacle.height_m", 0.12, "obstacle: height for the size cue [m]").with_range(0.001, 1.0),
    ];
    specs.into_iter().map(|s| if is_class_param(s.name) { s.live() } else { s }).collect()
}

/// `<class>.<name>` of a class in [`CLASS_KEYS`].
fn is_class_param(name: &str) -> bool {
    CLASS_KEYS.iter().any(|k| name.strip_prefix(k).is_some_and(|rest| rest.starts_with('.')))
}

/// The pipeline file with the classes' colours and sizes taken from the ROS parameters.
pub fn pipeline_config(shell: &NodeShell) -> anyhow::Result<StereoPipelineConfig> {
    let file = crate::paths::resolve(&shell.param_string("pipeline_config"));
    let text = std::fs::read_to_string(&file).map_err(|e| anyhow::anyhow!("{}: {e}", file.display()))?;
    let mut config = StereoPipelineConfig::from_yaml(&text).map_err(|e| anyhow::anyhow!("{}: {e}", file.display()))?;
    config.classes = classes_from_params(shell, &config.classes)?;
    Ok(config)
}

/// `classes` with the colours, brightness thresholds and sizes of the ROS parameters (the
/// classes named in [`CLASS_KEYS`]; others as they are). Read at start and again while the
/// node runs: these parameters are live.
pub fn classes_from_params(shell: &NodeShell, classes: &[ColourClassConfig]) -> anyhow::Result<Vec<ColourClassConfig>> {
    let mut classes = classes.to_vec();
    for key in CLASS_KEYS {
        let range = |name: &str| -> anyhow::Result<[f64; 2]> {
            match shell.param_f64_array(&format!("{key}.{name}")).as_slice() {
                [lo, hi] if lo <= hi => Ok([*lo, *hi]),
                other => anyhow::bail!("parameter {key}.{name}: expected [min, max], got {other:?}"),
            }
        };
        let Some(class) = classes.iter_mut().find(|c| c.label == key) else { continue };
        class.chroma.r = range("chroma_r")?;
        class.chroma.g = range("chroma_g")?;
        class.min_brightness = shell.param_f64(&format!("{key}.min_brightness"));
        if let Some(size) = class.known_size.as_mut() {
            size.width_m = shell.param_f64(&format!("{key}.width_m"));
            size.height_m = shell.param_f64(&format!("{key}.height_m"));
        }
    }
    Ok(classes)
}
