//! The simulator node's ROS parameters (`config/icub_sim.yaml`).

use crate::ros::params::CheckFailed;
use crate::ros::{NodeShell, ParamSource, ParamSpec};
use crate::sim::{RendererKind, SimConfig};

use super::schedule::Rates;

pub fn specs() -> Vec<ParamSpec> {
    vec![
        ParamSpec::string("scene", "config/scenes/default.yaml", "scene file (relative to the repository or absolute)"),
        ParamSpec::string("urdf", "urdf/icub.urdf", "robot URDF (the single truth)"),
        ParamSpec::f64(
            "real_time_factor",
            1.0,
            "sim seconds per wall second, 0.01 to 100; <= 0 runs as fast as possible (live)",
        )
        .with_check(real_time_factor)
        .live(),
        ParamSpec::f64("timestep", SimConfig::default().timestep, "physics step [s] (MuJoCo's default)")
            .with_range(1e-5, 0.01),
        ParamSpec::f64("joint_state_rate_hz", 100.0, "joint state rate [Hz, sim time]").with_range(1.0, 1000.0),
        ParamSpec::f64("camera_rate_hz", 30.0, "camera rate [Hz, sim time]").with_range(1.0, 1000.0),
        ParamSpec::f64("clock_rate_hz", 200.0, "/clock rate [Hz, sim time]").with_range(1.0, 1000.0),
        ParamSpec::f64("ground_truth_rate_hz", 30.0, "ground truth rate [Hz, sim time]").with_range(1.0, 1000.0),
        ParamSpec::bool("cameras", true, "render and publish the eye cameras"),
        ParamSpec::bool(
            "publish_tf",
            true,
            "publish /robot_description and /tf_static (latched) and /tf with every joint state, from the urdf",
        ),
        ParamSpec::bool(
            "compressed_images",
            true,
            "also publish each camera's image_raw/compressed (image_transport's format), encoded off the step thread",
        ),
        ParamSpec::string("compressed_format", "png", "png (lossless) | jpeg"),
        ParamSpec::i64("jpeg_quality", 90, "JPEG quality of compressed_format: jpeg").with_range(1.0, 100.0),
        ParamSpec::i64("image_width", 320, "camera width [px]").with_range(8.0, 4096.0),
        ParamSpec::i64("image_height", 240, "camera height [px]").with_range(8.0, 4096.0),
        ParamSpec::f64("fovy_deg", 50.0, "camera vertical field of view [deg]").with_range(1.0, 170.0),
        ParamSpec::string(
            "renderer",
            "raycast",
            "camera images: raycast (CPU) or opengl (feature `opengl`, EGL device)",
        )
        .with_check(|v| match v {
            ros2_client::ParameterValue::String(s) => {
                s.parse::<RendererKind>().map(|_| ()).map_err(|e| CheckFailed(e.to_string()))
            }
            _ => Err("expected a string".into()),
        }),
        ParamSpec::f64("max_duration", 0.0, "stop after this much sim time [s]; 0 = run until stopped")
            .with_range(0.0, 1e9),
        ParamSpec::bool(
            "lock_step",
            false,
            "after each joint state, wait for a command (or lock_step_timeout) before simulating on",
        ),
        ParamSpec::f64("lock_step_timeout", 0.5, "longest wait for a controller in lock-step [s, wall]")
            .with_range(1e-3, 10.0),
        ParamSpec::string("perturbation.object", "target", "the object a perturbation set here moves (live)").live(),
        ParamSpec::f64(
            "perturbation.trigger_distance",
            0.12,
            "palm-to-object horizontal distance that fires a perturbation set here [m] (live)",
        )
        .with_range(0.0, 2.0)
        .live(),
        ParamSpec::f64_array(
            "perturbation.displacement",
            &[],
            "[dx, dy, dz]: arms a perturbation (replacing the scene's) that fires once [m]; [] = the scene's (live)",
        )
        .with_range(-1.0, 1.0)
        .with_check(|v| match v {
            ros2_client::ParameterValue::DoubleArray(d) if d.is_empty() || d.len() == 3 => Ok(()),
            _ => Err("expected [] or three numbers [dx, dy, dz]".into()),
        })
        .live(),
        ParamSpec::bool(
            "bound_perturbations",
            true,
            "refuse perturbations that would move an object off the table top (false: anywhere; MuJoCo may diverge)",
        ),
    ]
}

/// A real-time factor the pacing can follow: 0.01 to 100, or <= 0 for as fast as possible
/// (a tiny factor would sleep for hours between two steps, a huge one is free running).
fn real_time_factor(v: &ros2_client::ParameterValue) -> Result<(), CheckFailed> {
    match v {
        ros2_client::ParameterValue::Double(x) if *x <= 0.0 || (0.01..=100.0).contains(x) => Ok(()),
        _ => Err(CheckFailed("must be <= 0 (as fast as possible) or within [0.01, 100]".into())),
    }
}

/// The physics and camera settings.
pub fn sim_config(shell: &NodeShell) -> anyhow::Result<SimConfig> {
    Ok(SimConfig {
        timestep: shell.param_f64("timestep"),
        image_width: shell.param_i64("image_width").clamp(8, 4096) as u32,
        image_height: shell.param_i64("image_height").clamp(8, 4096) as u32,
        fovy_deg: shell.param_f64("fovy_deg"),
        renderer: shell.param_string("renderer").parse().map_err(anyhow::Error::msg)?,
        bound_perturbations: shell.param_bool("bound_perturbations"),
    })
}

/// A perturbation set by the parameters: object, trigger distance [m], displacement [m].
#[derive(Debug, Clone, PartialEq)]
pub struct PerturbationParams {
    pub object: String,
    pub trigger_distance: f64,
    pub displacement: [f64; 3],
}

/// The perturbation the live parameters ask for; `None` while `perturbation.displacement` is
/// empty (the scene's own applies).
pub fn perturbation(shell: &NodeShell) -> Option<PerturbationParams> {
    let d: [f64; 3] = shell.param_f64_array("perturbation.displacement").try_into().ok()?;
    Some(PerturbationParams {
        object: shell.param_string("perturbation.object"),
        trigger_distance: shell.param_f64("perturbation.trigger_distance"),
        displacement: d,
    })
}

/// The publication rates.
pub fn rates(shell: &NodeShell) -> Rates {
    Rates {
        clock: shell.param_f64("clock_rate_hz"),
        joint_states: shell.param_f64("joint_state_rate_hz"),
        cameras: shell.param_f64("camera_rate_hz"),
        ground_truth: shell.param_f64("ground_truth_rate_hz"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ros2_client::ParameterValue::Double;

    #[test]
    fn a_tiny_real_time_factor_or_a_huge_timeout_is_refused_with_the_reason() {
        let specs = specs();
        let spec = |n: &str| specs.iter().find(|s| s.name == n).expect("declared");
        let rtf = spec("real_time_factor");
        // 1e-6 slept 17 minutes between two 1 ms steps
        assert!(rtf.accept(&Double(1e-6)).unwrap_err().to_string().contains("[0.01, 100]"));
        assert!(rtf.accept(&Double(0.0)).is_ok() && rtf.accept(&Double(-1.0)).is_ok(), "as fast as possible");
        assert!(rtf.accept(&Double(2.0)).is_ok() && rtf.live, "set live");
        // 1e12 s panicked in Duration::from_secs_f64 ... or waited for ever
        assert!(spec("lock_step_timeout").accept(&Double(1e12)).is_err());
        assert!(spec("timestep").accept(&Double(10.0)).is_err(), "a huge step diverges");
        assert!(!spec("timestep").live, "read-only: applies at start");
    }
}
