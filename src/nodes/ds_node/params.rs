//! ROS parameters shared by the three DS nodes (`config/<node>.yaml`).

use std::time::Duration;

use crate::data::model_file::load_dynamics;
use crate::ds::dynamics::FixedDynamics;
use crate::ros::{NodeShell, ParamSource, ParamSpec};
use crate::types::Gains;

use super::arm::{ArmCore, ArmEmbodiment};
use super::gaze::{GazeCore, GazeEmbodiment};
use super::hand::{HandCore, HandEmbodiment};
use super::level::DsLevel;
use super::node::{DsNode, Embodiment};
use crate::robot::{names, rest_posture::default_rest, solve::gaze::GazeKinematics, Icub, IkSettings, IkSolver};
use crate::types::PinholeCamera;

/// `gaze_ds`'s parameters: the shared ones, the object fixated first, the camera's field of view.
pub fn gaze_specs() -> Vec<ParamSpec> {
    let mut specs = specs("config/models/gaze_ds.yaml", 2.0);
    specs.push(ParamSpec::string("initial_target", "target", "object fixated before the first segment"));
    specs.push(ParamSpec::f64("fovy_deg", 50.0, "right camera field of view [deg]").with_range(1.0, 170.0));
    specs
}

/// `arm_ds`'s parameters: the shared ones, the IK's rest posture (the hand orientation comes
/// with each segment: the planner's `grasp_orientation`).
pub fn arm_specs() -> Vec<ParamSpec> {
    let mut specs = specs("config/models/arm_ds.yaml", 0.003);
    specs.push(ParamSpec::string(
        "rest_posture",
        "start",
        "IK rest posture: `start` (the reach's first posture) or `home`",
    ));
    specs.push(ParamSpec::string(
        "posture_model",
        "config/models/rest_posture.yaml",
        "rest-posture model P(x, q) file (seed 002 §3.3, `train models`); empty: none",
    ));
    specs.push(
        ParamSpec::f64(
            "max_acceleration",
            MAX_ARM_ACCELERATION,
            "largest change of the palm's commanded velocity ξ̇a per second [m/s²]; 0: none (Algorithm 1 as written)",
        )
        .with_range(0.0, 100.0),
    );
    specs
}

/// `arm_ds`'s default `max_acceleration` [m/s²]: a person's minimum-jerk reach peaks at
/// 5.77 D / T², 1.1 m/s² for the iCub's 12 cm in 0.8 s (half a person's 25 cm).
pub const MAX_ARM_ACCELERATION: f64 = 1.0;

/// `hand_ds`'s parameters: the shared ones, when the measured fingers are at rest.
pub fn hand_specs() -> Vec<ParamSpec> {
    let rest = super::hand::RestCriterion::default();
    let mut specs = specs("config/models/hand_ds.yaml", 0.1);
    specs.push(
        ParamSpec::f64("rest_speed", rest.speed, "mean finger speed below which the grip has stopped moving: every finger within rest_speed × rest_time over rest_time [rad/s]")
            .with_range(1e-6, 10.0),
    );
    specs.push(
        ParamSpec::f64(
            "rest_time",
            rest.hold,
            "the window over which the fingers stay within rest_speed × rest_time before the lift [s]",
        )
        .with_range(0.0, 10.0),
    );
    specs
}

/// `hand_ds`'s rest criterion for the measured fingers.
pub fn rest_criterion(shell: &NodeShell) -> super::hand::RestCriterion {
    super::hand::RestCriterion { speed: shell.param_f64("rest_speed"), hold: shell.param_f64("rest_time") }
}

/// `model`, `alpha`, `beta`, `tolerance`, `control_rate_hz`, `input_timeout`.
pub fn specs(default_model: &str, default_tolerance: f64) -> Vec<ParamSpec> {
    vec![
        ParamSpec::string("model", default_model, "the DS model file (config/models/, docs/model_format.md)"),
        ParamSpec::f64("alpha", 1.0, "speed gain α of Algorithm 1").with_range(1e-3, 100.0),
        ParamSpec::f64("beta", 1.0, "coupling gain β of Algorithm 1").with_range(1e-3, 100.0),
        ParamSpec::f64("tolerance", default_tolerance, "|ξ| below which the DS is at its attractor")
            .with_range(1e-9, 100.0),
        ParamSpec::f64("control_rate_hz", 100.0, "control rate on the node's clock [Hz]").with_range(1.0, 1000.0),
        ParamSpec::f64("input_timeout", 0.5, "silence of an input after which the node holds [s, wall]")
            .with_range(0.01, 10.0),
    ]
}

/// The DS level the parameters describe (model loaded and checked).
pub fn level<const D: usize>(shell: &NodeShell) -> anyhow::Result<DsLevel<D>> {
    let path = crate::paths::resolve(&shell.param_string("model"));
    let (_, model) = load_dynamics(&path)?;
    let fixed: FixedDynamics<D> = model.to_fixed().map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    let gains = Gains { alpha: shell.param_f64("alpha"), beta: shell.param_f64("beta") };
    Ok(DsLevel::new(fixed, gains, shell.param_f64("tolerance")))
}

/// The input deadline.
pub fn input_timeout(shell: &NodeShell) -> Duration {
    Duration::from_secs_f64(shell.param_f64("input_timeout"))
}

/// The `posture_model` parameter's model, if one is named (it must load and be a posture model).
pub fn posture_model(shell: &NodeShell) -> anyhow::Result<Option<crate::ds::posture::PostureModel>> {
    let name = shell.param_string("posture_model");
    if name.is_empty() {
        return Ok(None);
    }
    let path = crate::paths::resolve(&name);
    match crate::data::model_file::load_model(&path)? {
        (_, crate::data::model_file::LoadedModel::Posture(p)) => Ok(Some(p)),
        _ => anyhow::bail!("parameter posture_model: {} is not a posture model", path.display()),
    }
}

/// The node around `embodiment`, at its `control_rate_hz` with its `input_timeout`.
fn node<E: Embodiment>(shell: &NodeShell, embodiment: E) -> DsNode<E> {
    DsNode::new(embodiment, shell.param_f64("control_rate_hz"), input_timeout(shell))
}

/// `gaze_ds` as its parameters describe it: the gaze DS, the iCub's head, the right camera.
pub fn gaze_node(shell: &NodeShell) -> anyhow::Result<DsNode<GazeEmbodiment>> {
    let camera = PinholeCamera::from_fovy(320, 240, shell.param_f64("fovy_deg").to_radians());
    let core = GazeCore::new(level(shell)?, GazeKinematics::new(&Icub::load_default()?)?, camera);
    Ok(node(shell, GazeEmbodiment::new(core, shell.param_string("initial_target"))))
}

/// `arm_ds` as its parameters describe it: the arm DS, the right reach chain's IK with its
/// rest posture (`start`, `home`, a posture model).
pub fn arm_node(shell: &NodeShell) -> anyhow::Result<DsNode<ArmEmbodiment>> {
    let solver = IkSolver::new(Icub::load_default()?.right_reach_chain()?, IkSettings::default());
    let rest = match shell.param_string("rest_posture").as_str() {
        "start" => None,
        "home" => Some(default_rest()),
        other => anyhow::bail!("parameter rest_posture: `{other}` is neither `start` nor `home`"),
    };
    let posture = posture_model(shell)?;
    let from_model = if posture.is_some() {
        format!(
            ", torso pitch and yaw and the shoulder's abduction and flexion by {}",
            shell.param_string("posture_model")
        )
    } else {
        String::new()
    };
    tracing::info!("the IK's rest posture: {}{from_model}", shell.param_string("rest_posture"));
    let level = level(shell)?.with_max_acceleration(shell.param_f64("max_acceleration"));
    let core = ArmCore::new(level, solver, rest, posture);
    Ok(node(shell, ArmEmbodiment::new(core)))
}

/// `hand_ds` as its parameters describe it: the hand DS within the URDF's hand joint limits,
/// its rest criterion.
pub fn hand_node(shell: &NodeShell) -> anyhow::Result<DsNode<HandEmbodiment>> {
    let (lower, upper) = Icub::load_default()?.joint_limits(&names::RIGHT_HAND)?;
    let core = HandCore::new(level(shell)?, lower, upper, rest_criterion(shell));
    Ok(node(shell, HandEmbodiment::new(core)))
}
