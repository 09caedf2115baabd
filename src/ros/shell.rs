//! [`NodeShell`]: a ros2-client node made from `--ros-args` as ROS users expect.
//!
//! Order of parameter sources, later wins: declared defaults, each `--params-file`
//! in order, each `-p name:=value` in order. Every value is type-checked against its
//! declaration before the node starts (error naming the file and key); live sets
//! from rclpy or `ros2 param` are checked the same way and refused with the reason.

use std::sync::atomic::{AtomicI64, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;

use ros2_client::{Context, Name, Node, NodeName, NodeOptions, ParameterValue, Publisher, Subscription};
use thiserror::Error;

use super::domain::{self, DomainError};
use super::param_services::{self, LiveParameters};
use super::param_yaml::{self, ParamFileError};
use super::params::{ParamRefused, ParamSource, ParamSpec};
use super::qos::QosPreset;
use super::ros_args::{RosArgs, RosArgsError};
use super::rosout_layer;
use super::shutdown::ShutdownFlag;
use crate::msgs::builtin_interfaces::Time;
use crate::msgs::rosgraph_msgs::Clock;
use crate::msgs::RosMessage;

/// Why a node could not start, or a topic could not be opened.
#[derive(Debug, Error)]
pub enum ShellError {
    #[error(transparent)]
    Args(#[from] RosArgsError),
    #[error(transparent)]
    ParamFile(#[from] ParamFileError),
    #[error("{source_name}: {reason}")]
    Param { source_name: String, reason: ParamRefused },
    #[error(transparent)]
    Domain(#[from] DomainError),
    #[error("cannot create node {name}: {reason}")]
    Node { name: String, reason: String },
    #[error("topic {topic}: {reason}")]
    Topic { topic: String, reason: String },
    #[error("cannot install signal handlers: {0}")]
    Signals(#[from] std::io::Error),
}

/// A running ros2-client node with its parameters, remappings and shutdown flag.
pub struct NodeShell {
    pub node: Node,
    pub args: RosArgs,
    pub shutdown: ShutdownFlag,
    specs: Arc<Vec<ParamSpec>>,
    context: Context,
    sim_time_ns: Arc<AtomicI64>,
    parameters: Arc<LiveParameters>,
    _spinner: Option<JoinHandle<()>>,
    _parameter_services: JoinHandle<()>,
}

/// Resolves the declared parameters against the files and `-p` arguments.
pub fn resolve_parameters(
    specs: &[ParamSpec],
    args: &RosArgs,
    namespace: &str,
    name: &str,
) -> Result<Vec<(String, ParameterValue)>, ShellError> {
    let mut values: Vec<(String, ParameterValue)> =
        specs.iter().map(|s| (s.name.to_string(), s.default.clone())).collect();
    let mut sources: Vec<(String, Vec<(String, ParameterValue)>)> = Vec::new();
    for f in &args.params_files {
        sources.push((f.display().to_string(), param_yaml::load_for_node(f, namespace, name)?));
    }
    sources.push(("command line (-p)".to_string(), args.params.clone()));
    for (source_name, assignments) in sources {
        for (key, value) in assignments {
            if key == "use_sim_time" {
                let ParameterValue::Boolean(_) = value else {
                    return Err(ShellError::Param { source_name, reason: ParamRefused::SimTimeNotBool });
                };
                values.retain(|(n, _)| n != "use_sim_time");
                values.push((key, value));
                continue;
            }
            let Some(spec) = specs.iter().find(|s| s.name == key) else {
                tracing::warn!("{source_name}: `{key}` is not a parameter of {name}; ignored");
                continue;
            };
            let accepted =
                spec.accept(&value).map_err(|reason| ShellError::Param { source_name: source_name.clone(), reason })?;
            if let Some(slot) = values.iter_mut().find(|(n, _)| n == &key) {
                slot.1 = accepted;
            }
        }
    }
    Ok(values)
}

impl NodeShell {
    /// Starts the node `default_name` from this process's command line.
    pub fn start(default_name: &str, specs: Vec<ParamSpec>) -> Result<Self, ShellError> {
        Self::start_with_args(default_name, specs, std::env::args().skip(1))
    }

    /// Starts the node from the given arguments (without the program name).
    pub fn start_with_args<I, S>(default_name: &str, specs: Vec<ParamSpec>, argv: I) -> Result<Self, ShellError>
    where
        I: IntoIterator<Item = S>,
        S: Into<String>,
    {
        Self::start_on_domain(domain::domain_id_from_env()?, default_name, specs, argv)
    }

    /// Starts the node that publishes `/clock` (the simulator), from this process's command
    /// line: it does not follow `/clock` itself (each of its clock messages would come back
    /// to it over the network stack; its sim time is its own).
    pub fn start_clock_source(default_name: &str, specs: Vec<ParamSpec>) -> Result<Self, ShellError> {
        let domain = domain::domain_id_from_env()?;
        Self::start_on_domain_with(domain, default_name, specs, std::env::args().skip(1), false)
    }

    /// Starts the node on an explicit DDS domain (tests give each their own).
    pub fn start_on_domain<I, S>(
        domain: u16,
        default_name: &str,
        specs: Vec<ParamSpec>,
        argv: I,
    ) -> Result<Self, ShellError>
    where
        I: IntoIterator<Item = S>,
        S: Into<String>,
    {
        Self::start_on_domain_with(domain, default_name, specs, argv, true)
    }

    /// As [`NodeShell::start_on_domain`]; `follow_clock`: the node's sim time follows `/clock`.
    fn start_on_domain_with<I, S>(
        domain: u16,
        default_name: &str,
        specs: Vec<ParamSpec>,
        argv: I,
        follow_clock: bool,
    ) -> Result<Self, ShellError>
    where
        I: IntoIterator<Item = S>,
        S: Into<String>,
    {
        let args = RosArgs::parse(argv)?;
        let name = args.node_name.clone().unwrap_or_else(|| default_name.to_string());
        rosout_layer::init_logging(&rosout_layer::LogOptions {
            level: args.log_level.clone(),
            logger_levels: args.logger_levels.clone(),
            node_names: vec![default_name.to_string(), name.clone()],
            console: args.stdout_logs,
        });
        let namespace = args.namespace.clone().unwrap_or_else(|| "/".to_string());
        let values = resolve_parameters(&specs, &args, &namespace, &name)?;
        let specs = Arc::new(specs);

        let context = domain::context_on(domain)?;
        // the parameter services are ours (param_services): ros2-client's cannot describe
        let options = NodeOptions::new().enable_rosout(false).start_parameter_services(false);
        let node_name = NodeName::new(&namespace, &name)
            .map_err(|e| ShellError::Node { name: name.clone(), reason: format!("{e}") })?;
        let mut node = context
            .new_node(node_name, options)
            .map_err(|e| ShellError::Node { name: name.clone(), reason: format!("{e:?}") })?;
        let parameters = Arc::new(LiveParameters::new(specs.clone(), values));
        let services = param_services::serve(&mut node, parameters.clone())
            .map_err(|reason| ShellError::Node { name: name.clone(), reason })?;
        let spinner = node.spinner().map_err(|e| ShellError::Node { name: name.clone(), reason: format!("{e:?}") })?;
        let spin_thread = std::thread::Builder::new()
            .name(format!("{name}-spinner"))
            .spawn(move || {
                if let Err(e) = futures::executor::block_on(spinner.spin()) {
                    tracing::error!("node spinner stopped: {e:?}");
                }
            })
            .map_err(ShellError::Signals)?;
        let shutdown = ShutdownFlag::install()?;
        let mut shell = NodeShell {
            node,
            args,
            shutdown,
            specs,
            context,
            sim_time_ns: Arc::new(AtomicI64::new(0)),
            parameters,
            _spinner: Some(spin_thread),
            _parameter_services: services,
        };
        if follow_clock {
            shell.follow_clock()?;
        }
        if shell.args.rosout_logs {
            match shell.publisher::<crate::msgs::rcl_interfaces::Log>("/rosout", QosPreset::Rosout) {
                Ok(p) => rosout_layer::attach_rosout(&name, p),
                Err(e) => tracing::warn!("no /rosout: {e}"),
            }
        }
        tracing::info!("{} started on domain {}", shell.node.fully_qualified_name(), shell.node.domain_id());
        Ok(shell)
    }

    /// The DDS context (for raw readers and writers).
    pub fn context(&self) -> &Context {
        &self.context
    }

    /// The absolute name `topic` resolves to after remapping, as rcl resolves: an absolute name as it is, `~/x` under the node (`/ns/node/x`), any
    /// other under the node's namespace (`/ns/x`), so that `-r __ns:=/robot2` moves every
    /// topic of the suite but the global ones (`/clock`, `/rosout`, `/parameter_events`).
    pub fn resolve_topic(&self, topic: &str) -> String {
        let t = self.args.remap(topic);
        if t.starts_with('/') {
            t.to_string()
        } else if let Some(private) = t.strip_prefix("~/") {
            format!("{}/{private}", self.node.fully_qualified_name().trim_end_matches('/'))
        } else {
            let ns = self.node.namespace().trim_end_matches('/');
            format!("{ns}/{t}")
        }
    }

    fn topic_for<M: RosMessage>(&self, topic: &str, qos: QosPreset) -> Result<(String, rustdds::Topic), ShellError> {
        let resolved = self.resolve_topic(topic);
        let name = Name::parse(&resolved)
            .map_err(|e| ShellError::Topic { topic: resolved.clone(), reason: format!("{e}") })?;
        let t = self
            .node
            .create_topic(&name, M::type_name(), &qos.profile())
            .map_err(|e| ShellError::Topic { topic: resolved.clone(), reason: format!("{e:?}") })?;
        Ok((resolved, t))
    }

    /// A publisher of `M` on `topic` (remapped) with the preset's QoS.
    pub fn publisher<M: RosMessage>(&mut self, topic: &str, qos: QosPreset) -> Result<Publisher<M>, ShellError> {
        let (resolved, t) = self.topic_for::<M>(topic, qos)?;
        self.node
            .create_publisher(&t, Some(qos.profile()))
            .map_err(|e| ShellError::Topic { topic: resolved, reason: format!("{e:?}") })
    }

    /// A subscription to `M` on `topic` (remapped) with the preset's QoS.
    pub fn subscription<M: RosMessage>(&mut self, topic: &str, qos: QosPreset) -> Result<Subscription<M>, ShellError> {
        let (resolved, t) = self.topic_for::<M>(topic, qos)?;
        self.node
            .create_subscription(&t, Some(qos.profile()))
            .map_err(|e| ShellError::Topic { topic: resolved, reason: format!("{e:?}") })
    }

    /// An [`Inbox`](super::inbox::Inbox) on `topic`: a subscription that logs and skips
    /// messages of the wrong type or size.
    pub fn inbox<M: RosMessage>(&mut self, topic: &str, qos: QosPreset) -> Result<super::inbox::Inbox<M>, ShellError> {
        let resolved = self.resolve_topic(topic);
        Ok(super::inbox::Inbox::new(self.subscription(topic, qos)?, resolved))
    }

    /// The current value of a declared parameter (defaults to its declaration).
    fn current(&self, name: &str) -> ParameterValue {
        self.parameters
            .get(name)
            .or_else(|| self.specs.iter().find(|s| s.name == name).map(|s| s.default.clone()))
            .unwrap_or(ParameterValue::NotSet)
    }

    /// Nanoseconds on the node's clock: the latest `/clock` when `use_sim_time` is
    /// true (0 before the first tick), else the wall clock.
    pub fn now_ns(&self) -> i64 {
        if self.param_bool("use_sim_time") {
            self.sim_time_ns.load(Ordering::Relaxed)
        } else {
            Time::now().to_nanos()
        }
    }

    /// The node's clock as a message stamp.
    pub fn now(&self) -> Time {
        Time::from_nanos(self.now_ns())
    }

    /// Subscribes `/clock` (rosgraph_msgs/Clock, as simulators and `ros2 bag play`
    /// publish it) and keeps the latest time for [`NodeShell::now_ns`].
    fn follow_clock(&mut self) -> Result<(), ShellError> {
        let sub: Subscription<Clock> = self.subscription("/clock", QosPreset::Clock)?;
        let slot = self.sim_time_ns.clone();
        std::thread::Builder::new()
            .name("clock".into())
            .spawn(move || {
                futures::executor::block_on(async move {
                    let stream = sub.async_stream();
                    futures::pin_mut!(stream);
                    while let Some(r) = futures::StreamExt::next(&mut stream).await {
                        if let Ok((c, _)) = r {
                            slot.store(c.clock.to_nanos(), Ordering::Relaxed);
                        }
                    }
                })
            })
            .map_err(ShellError::Signals)?;
        Ok(())
    }
}

impl ParamSource for NodeShell {
    fn param(&self, name: &str) -> ParameterValue {
        self.current(name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ros::param_services::validate_set;

    fn specs() -> Vec<ParamSpec> {
        vec![
            ParamSpec::f64("gain", 1.0, "").with_range(0.0, 10.0).live(),
            ParamSpec::i64("rate_hz", 30, ""),
            ParamSpec::string("label", "x", ""),
        ]
    }

    #[test]
    fn files_then_command_line() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("p.yaml");
        std::fs::write(&f, "n:\n  ros__parameters:\n    gain: 2\n    rate_hz: 10\n").unwrap();
        let args = RosArgs::parse(["--ros-args", "--params-file", f.to_str().unwrap(), "-p", "rate_hz:=50"]).unwrap();
        let v = resolve_parameters(&specs(), &args, "/", "n").unwrap();
        assert!(v.contains(&("gain".into(), ParameterValue::Double(2.0))));
        assert!(v.contains(&("rate_hz".into(), ParameterValue::Integer(50))));
        assert!(v.contains(&("label".into(), ParameterValue::String("x".into()))));
    }

    #[test]
    fn wrong_type_names_source() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("bad.yaml");
        std::fs::write(&f, "n:\n  ros__parameters:\n    rate_hz: fast\n").unwrap();
        let args = RosArgs::parse(["--ros-args", "--params-file", f.to_str().unwrap()]).unwrap();
        let e = resolve_parameters(&specs(), &args, "/", "n").unwrap_err().to_string();
        assert!(e.contains("bad.yaml") && e.contains("rate_hz"), "{e}");
    }

    fn validate_live_set(specs: &[ParamSpec], name: &str, value: &ParameterValue) -> Result<(), ParamRefused> {
        validate_set(specs, name, value, true)
    }

    #[test]
    fn live_sets_are_type_checked() {
        let s = specs();
        assert!(validate_live_set(&s, "gain", &ParameterValue::Double(3.0)).is_ok());
        assert!(validate_live_set(&s, "gain", &ParameterValue::String("a".into()))
            .unwrap_err()
            .to_string()
            .contains("type"));
        assert!(validate_live_set(&s, "nope", &ParameterValue::Double(3.0)).is_err());
    }

    #[test]
    fn a_live_set_outside_the_range_or_of_a_read_only_parameter_is_refused_with_the_reason() {
        let s = specs();
        let outside = validate_live_set(&s, "gain", &ParameterValue::Double(11.0)).unwrap_err().to_string();
        assert!(outside.contains("[0, 10]"), "{outside}");
        let read_only = validate_live_set(&s, "rate_hz", &ParameterValue::Integer(10)).unwrap_err().to_string();
        assert!(read_only.contains("read-only") && read_only.contains("-p rate_hz:="), "{read_only}");
        assert!(validate_set(&s, "rate_hz", &ParameterValue::Integer(10), false).is_ok(), "declared at start");
    }
}
