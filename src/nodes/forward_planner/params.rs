//! The planner's ROS parameters (`config/forward_planner.yaml`).

use crate::types::HAND_DOF;
use nalgebra::Vector3;

use super::adapter::intake::IntakeSettings;
use super::core::PlannerSettings;
use crate::data::hand_configurations::{HandConfigurations, ANGLE_RANGE};
use crate::plan::grasp_choice::{GraspChoiceParams, GRASP_AZIMUTHS_DEG};
use crate::plan::TaggingParams;
use crate::robot::grasp::{unit_quaternion, Grasp, GRASP_HAND_ORIENTATION, GRASP_OFFSET};
use crate::robot::grasp::{HAND_GRASP, HAND_OPEN};
use crate::ros::{ParamSource, ParamSpec};

pub fn specs() -> Vec<ParamSpec> {
    let tagging = TaggingParams::default();
    vec![
        ParamSpec::f64("margin", tagging.margin, "cylinder expansion in radius and height (the hand around the palm point) [m]; the human-study scenes: 0.025").with_range(0.0, 0.3),
        ParamSpec::f64("safety_distance", tagging.safety_distance, "via point: palm centre to obstacle centre along x, d_safety [m] (people's 0.142 m x 0.5)").with_range(0.001, 0.5),
        ParamSpec::f64(
            "pass_height",
            tagging.pass_height,
            "via point height above the obstacle's top (the forearm passes over it) [m]",
        ).with_range(0.0, 0.3),
        ParamSpec::f64("tie_band", tagging.tie_band, "|obstacle x − path x| counted as on the line (passed anterior) [m]").with_range(0.0, 0.1),
        ParamSpec::bool(
            "avoid_obstacles",
            true,
            "tag the objects in the reach's way and pass them by via points; false: none is tagged, the palm goes straight to the grasp (seed 002 footnote 4)",
        ),
        ParamSpec::string("target_label", "target", "the object to grasp (never tagged)"),
        ParamSpec::f64_array(
            "grasp_offset",
            &GRASP_OFFSET,
            "palm goal minus the target's volume centre, grasped from its preferred side (palm to -y, fingers to -x) [m]",
        ).with_range(-0.3, 0.3),
        ParamSpec::f64_array(
            "grasp_orientation",
            &GRASP_HAND_ORIENTATION,
            "palm frame of the grasp from its preferred side, quaternion [w, x, y, z] in root_link",
        ).with_range(-1.0, 1.0),
        ParamSpec::f64_array(
            "grasp_azimuths_deg",
            &GRASP_AZIMUTHS_DEG,
            "sides to grasp from, turned about the target's vertical axis, in order of preference [deg]",
        ).with_range(-180.0, 180.0),
        ParamSpec::f64(
            "arm_clearance",
            0.04,
            "least distance of the arm's collision shapes from the other objects wanted in the grasp posture [m]",
        ).with_range(0.001, 0.3),
        ParamSpec::f64(
            "way_clearance",
            0.015,
            "least arm distance from the other objects wanted on the way down from a via point; nearer: by the approach point [m]",
        ).with_range(0.001, 0.3),
        ParamSpec::f64(
            "max_orientation_error_deg",
            16.0,
            "largest miss of the grasp's hand orientation by the grasp posture [deg]",
        ).with_range(0.1, 90.0),
        ParamSpec::f64("lift_height", 0.05, "how far the palm lifts after the grasp [m]").with_range(0.001, 0.5),
        ParamSpec::f64("switch_distance", 0.012, "a via segment ends within this distance of the via point [m]").with_range(0.001, 0.2),
        ParamSpec::f64("lift_distance", 0.03, "the closed hand lifts with the palm this near the grasp pose [m]").with_range(0.001, 0.2),
        ParamSpec::f64("replan_distance", 0.01, "an object estimate that moves this far re-plans [m]").with_range(0.001, 0.2),
        ParamSpec::string(
            "hand_configurations",
            "",
            "a file of hand configurations of passing an obstacle and of the grasp (train models writes config/models/hand_configurations.yaml) in place of hand_preshape and hand_grasp; '' (default): those",
        ),
        ParamSpec::f64_array(
            "hand_preshape",
            &HAND_OPEN,
            "hand configuration to pass an obstacle, without a hand_configurations file or with one without it [rad]",
        )
        .with_range(ANGLE_RANGE.0, ANGLE_RANGE.1),
        ParamSpec::f64_array("hand_grasp", &HAND_GRASP, "hand configuration of the grasp, without a hand_configurations file [rad]")
            .with_range(ANGLE_RANGE.0, ANGLE_RANGE.1),
        ParamSpec::f64("hold_distance", 0.12, "objects this near the palm keep their position ... [m]").with_range(0.005, 0.5),
        ParamSpec::f64("jump_distance", 0.035, "... unless their estimate jumps this far along the table (x, y) in one cycle [m]").with_range(0.001, 0.5),
        ParamSpec::f64(
            "grasp_distance",
            0.06,
            "objects this near the palm keep their position even when they jump [m]",
        ).with_range(0.001, 0.5),
        ParamSpec::f64(
            "target_timeout",
            3.0,
            "the target unseen this long (never, or lost far from the hand) stops the reach [s]",
        )
        .with_range(0.1, 600.0),
        ParamSpec::f64(
            "unreachable_timeout",
            0.5,
            "the target out of the arm's reach this long stops the reach [s]",
        )
        .with_range(0.02, 600.0),
        ParamSpec::f64(
            "segment_resend_period",
            0.5,
            "the current segment is sent again this long after the last sending (a late reader's copy) [s]",
        )
        .with_range(0.01, 600.0),
        ParamSpec::f64(
            "silhouette_offset",
            -0.005,
            "vision's point lies this far above the volume centre [m] (champagne glass: 5 mm below)",
        ).with_range(-0.2, 0.2),
        ParamSpec::f64_array("target_size", &[0.02, 0.12], "target cylinder radius, height [m]").with_range(0.001, 1.0),
        ParamSpec::f64_array("obstacle_size", &[0.02, 0.12], "obstacle cylinder radius, height [m]").with_range(0.001, 1.0),
        ParamSpec::string("gaze_model", "config/models/gaze_ds.yaml", "gaze DS of the forward model"),
        ParamSpec::string(
            "eye_arm_model",
            "config/models/eye_arm_coupling.yaml",
            "eye→arm coupling of the forward model",
        ),
        ParamSpec::string("arm_model", "config/models/arm_ds.yaml", "arm DS of the forward model"),
        ParamSpec::f64("rate_hz", 50.0, "planning rate [Hz]").with_range(1.0, 1000.0),
    ]
}

fn array<const N: usize>(params: &impl ParamSource, name: &str) -> anyhow::Result<[f64; N]> {
    let v = params.param_f64_array(name);
    <[f64; N]>::try_from(v.as_slice())
        .map_err(|_| anyhow::anyhow!("parameter {name}: expected {N} numbers, got {}", v.len()))
}

pub fn settings(params: &impl ParamSource) -> anyhow::Result<PlannerSettings> {
    let margin = params.param_f64("margin");
    anyhow::ensure!(margin.is_finite() && margin >= 0.0, "parameter margin: must be >= 0, got {margin}");
    let (hand_preshape, hand_grasp) = hand_configurations(params)?;
    Ok(PlannerSettings {
        tagging: TaggingParams {
            margin,
            safety_distance: params.param_f64("safety_distance"),
            tie_band: params.param_f64("tie_band"),
            pass_height: params.param_f64("pass_height"),
        },
        avoid_obstacles: params.param_bool("avoid_obstacles"),
        target_label: params.param_string("target_label"),
        grasp: Grasp {
            offset: Vector3::from(array::<3>(params, "grasp_offset")?),
            hand: unit_quaternion(&params.param_f64_array("grasp_orientation"))
                .map_err(|e| anyhow::anyhow!("parameter grasp_orientation: {e}"))?,
        },
        grasp_choice: grasp_choice(params)?,
        lift_height: params.param_f64("lift_height"),
        switch_distance: params.param_f64("switch_distance"),
        lift_distance: params.param_f64("lift_distance"),
        replan_distance: params.param_f64("replan_distance"),
        hand_preshape,
        hand_grasp,
        hold_distance: params.param_f64("hold_distance"),
        jump_distance: params.param_f64("jump_distance"),
        grasp_distance: params.param_f64("grasp_distance"),
    })
}

/// The hand configurations of passing and of the grasp: the `hand_preshape` and `hand_grasp`
/// parameters, or those of a `hand_configurations` file (its passing one, or `hand_preshape`
/// where no demonstration passed an obstacle). The default is the parameters: the MuJoCo
/// search's grasp held 40 and 39 of the 40 random scenes with the learned models, the learned
/// mean grasp (≤ 0.023 rad less closed) 39 of 40, then 17 of the 20 without an obstacle —
/// demonstrations record where the fingers meet the glass, a position-controlled hand needs to
/// aim a little beyond it to squeeze.
fn hand_configurations(params: &impl ParamSource) -> anyhow::Result<([f64; HAND_DOF], [f64; HAND_DOF])> {
    let preshape = array::<HAND_DOF>(params, "hand_preshape")?;
    let file = params.param_string("hand_configurations");
    if file.is_empty() {
        return Ok((preshape, array::<HAND_DOF>(params, "hand_grasp")?));
    }
    let (passing, grasp) = HandConfigurations::load(&crate::paths::resolve(&file))
        .map_err(|e| anyhow::anyhow!("parameter hand_configurations: {e}"))?;
    Ok((passing.unwrap_or(preshape), grasp))
}

fn grasp_choice(params: &impl ParamSource) -> anyhow::Result<GraspChoiceParams> {
    let azimuths = params.param_f64_array("grasp_azimuths_deg");
    anyhow::ensure!(
        !azimuths.is_empty() && azimuths.iter().all(|a| a.is_finite() && a.abs() <= 180.0),
        "parameter grasp_azimuths_deg: want one or more angles in [-180, 180], got {azimuths:?}"
    );
    Ok(GraspChoiceParams {
        azimuths: azimuths.iter().map(|a| a.to_radians()).collect(),
        arm_clearance: params.param_f64("arm_clearance"),
        max_orientation_error: params.param_f64("max_orientation_error_deg").to_radians(),
        way_clearance: params.param_f64("way_clearance"),
    })
}

/// How the node's intake makes objects of vision's estimates.
pub fn intake(params: &impl ParamSource) -> anyhow::Result<IntakeSettings> {
    Ok(IntakeSettings {
        target_label: params.param_string("target_label"),
        silhouette_offset: params.param_f64("silhouette_offset"),
        target_size: array::<2>(params, "target_size")?,
        obstacle_size: array::<2>(params, "obstacle_size")?,
    })
}
