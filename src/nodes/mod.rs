//! One folder per node: its pure core (`step(inputs, now) -> outputs`, no ROS), its
//! parameters, and the adapter between messages and the core (the only file of a node that
//! imports `msgs`). The binaries in `src/bin/` wire these to the ROS shell.

pub mod control_clock;
pub mod coupling_node;
pub mod ds_node;
pub mod fault_log;
pub mod first_command;
pub mod forward_planner;
pub mod icub_sim;
pub mod vision_segmentation;
pub mod watchdog;

/// Every node's declared parameters, by node name (what `--params-file` and the parameter
/// services are checked against).
pub fn parameter_specs() -> Vec<(&'static str, Vec<crate::ros::ParamSpec>)> {
    vec![
        ("icub_sim", icub_sim::params::specs()),
        ("vision_segmentation", vision_segmentation::params::specs()),
        ("forward_planner", forward_planner::params::specs()),
        ("gaze_ds", ds_node::params::gaze_specs()),
        ("arm_ds", ds_node::params::arm_specs()),
        ("hand_ds", ds_node::params::hand_specs()),
        ("eye_arm_coupling", coupling_node::EYE_ARM.specs()),
        ("arm_hand_coupling", coupling_node::ARM_HAND.specs()),
    ]
}

#[cfg(test)]
mod tests {
    use super::parameter_specs as all_specs;
    use crate::ros::ParamType;

    #[test]
    fn every_numeric_parameter_of_every_node_has_a_range_its_default_meets() {
        for (node, specs) in all_specs() {
            for s in specs {
                let numeric =
                    matches!(s.param_type(), Some(ParamType::Double | ParamType::Integer | ParamType::DoubleArray));
                if numeric {
                    assert!(s.range.is_some() || s.check.is_some(), "{node}: `{}` has no range", s.name);
                }
                assert!(
                    s.accept(&s.default).is_ok(),
                    "{node}: `{}`'s default is refused: {:?}",
                    s.name,
                    s.accept(&s.default)
                );
            }
        }
    }

    #[test]
    fn every_node_accepts_its_parameter_file_under_config() {
        let repo = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        for (node, specs) in all_specs() {
            let file = repo.join("config").join(format!("{node}.yaml"));
            let args = crate::ros::RosArgs::parse(["--ros-args", "--params-file", &file.display().to_string()])
                .expect("arguments");
            let resolved = crate::ros::shell::resolve_parameters(&specs, &args, "/", node);
            assert!(resolved.is_ok(), "{node}: {:?}", resolved.err());
        }
    }
}
