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

/// One node of the suite: its name (and binary's), its declared parameters (what
/// `--params-file` and the parameter services are checked against; the one truth of every
/// default: `config/<name>.yaml` is written from them by `cds_reach params write`), and
/// whether it runs on the simulator's `/clock`.
pub struct SuiteNode {
    pub name: &'static str,
    pub specs: Vec<crate::ros::ParamSpec>,
    pub sim_time: bool,
}

impl SuiteNode {
    /// Its parameter file, `config/<name>.yaml`.
    pub fn params_file(&self) -> std::path::PathBuf {
        crate::paths::config_dir().join(format!("{}.yaml", self.name))
    }

    /// Its parameter file's text, every parameter at its default (`cds_reach params write`).
    pub fn params_file_text(&self) -> String {
        crate::ros::param_yaml::write_for_node(self.name, &self.specs, self.sim_time, &params_file_header(self.name))
    }
}

/// The suite's eight nodes, in start order: the one list every way of starting the suite
/// (`cds_reach demo`, `cds_reach suite`, `launch_scripts/run_suite.sh`,
/// `launch/cds_reach.launch.py`) starts.
pub fn suite() -> Vec<SuiteNode> {
    let node = |name, specs, sim_time| SuiteNode { name, specs, sim_time };
    vec![
        node("icub_sim", icub_sim::params::specs(), false),
        node("vision_segmentation", vision_segmentation::params::specs(), true),
        node("forward_planner", forward_planner::params::specs(), true),
        node("gaze_ds", ds_node::params::gaze_specs(), true),
        node("eye_arm_coupling", coupling_node::EYE_ARM.specs(), false),
        node("arm_ds", ds_node::params::arm_specs(), true),
        node("arm_hand_coupling", coupling_node::ARM_HAND.specs(), false),
        node("hand_ds", ds_node::params::hand_specs(), true),
    ]
}

/// Every node's declared parameters, by node name.
pub fn parameter_specs() -> Vec<(&'static str, Vec<crate::ros::ParamSpec>)> {
    suite().into_iter().map(|n| (n.name, n.specs)).collect()
}

/// The header of a node's shipped parameter file.
pub fn params_file_header(node: &str) -> String {
    format!(
        "ROS 2 parameters of {node}, every one at its default:\n  {node} --ros-args --params-file config/{node}.yaml\n\
         Written from the node's parameter specs in src/ by `cds_reach params write`; edit those, not this\n\
         file (a test fails when the two differ). Your own overrides go in your own file, given after it:\n  \
         {node} --ros-args --params-file config/{node}.yaml --params-file my_{node}.yaml"
    )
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
