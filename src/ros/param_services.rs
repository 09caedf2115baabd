//! A node's parameters and the six `rcl_interfaces` services ROS tools call on them
//! (`~/list_parameters`, `get_parameters`, `get_parameter_types`, `set_parameters`,
//! `set_parameters_atomically`, `describe_parameters`), served on a thread of their own.
//!
//! ros2-client 0.12 serves these itself, but its `describe_parameters` answers "(description
//! missing, not implemented)" for every parameter and cannot be told otherwise through its
//! public API; so the shell keeps the values here and serves all six through ros2-client's
//! public `Server`, each descriptor made from the parameter's declaration: its description,
//! its range (rclcpp's `FloatingPointRange` / `IntegerRange`, step 0 / 1) and read-only unless
//! the node reads it again while running. A set is checked exactly as at start and refused
//! with the reason; a good one is announced on `/parameter_events`.

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use futures::stream::{select_all, BoxStream, StreamExt};
use ros2_client::parameters::raw;
use ros2_client::rcl_interfaces::{
    DescribeParametersRequest, DescribeParametersResponse, GetParameterTypesRequest, GetParameterTypesResponse,
    GetParametersRequest, GetParametersResponse, ListParametersRequest, ListParametersResponse, ListParametersResult,
    SetParametersAtomicallyResponse, SetParametersRequest, SetParametersResponse,
};
use ros2_client::service::{RmwRequestId, Server};
use ros2_client::{Name, Node, ParameterValue, Publisher, ServiceMapping, ServiceTypeName};

use super::params::{ParamRefused, ParamSpec, ParamType};
use super::qos::QosPreset;

/// The built-in parameter every ROS node has.
pub const USE_SIM_TIME: &str = "use_sim_time";

/// The current values, checked against the declarations on every set.
pub struct LiveParameters {
    values: Mutex<BTreeMap<String, ParameterValue>>,
    specs: Arc<Vec<ParamSpec>>,
}

impl LiveParameters {
    /// The resolved start values (`use_sim_time` false unless given).
    pub fn new(specs: Arc<Vec<ParamSpec>>, values: Vec<(String, ParameterValue)>) -> Self {
        let mut values: BTreeMap<String, ParameterValue> = values.into_iter().collect();
        values.entry(USE_SIM_TIME.to_string()).or_insert(ParameterValue::Boolean(false));
        LiveParameters { values: Mutex::new(values), specs }
    }

    pub fn get(&self, name: &str) -> Option<ParameterValue> {
        self.values.lock().ok()?.get(name).cloned()
    }

    /// Sets one parameter over the services (read-only ones refused).
    pub fn set(&self, name: &str, value: ParameterValue) -> Result<(), ParamRefused> {
        validate_set(&self.specs, name, &value, true)?;
        if let Ok(mut v) = self.values.lock() {
            v.insert(name.to_string(), value);
        }
        Ok(())
    }

    /// Sets all or none.
    pub fn set_all(&self, params: &[(String, ParameterValue)]) -> Result<(), ParamRefused> {
        for (name, value) in params {
            validate_set(&self.specs, name, value, true)?;
        }
        if let Ok(mut v) = self.values.lock() {
            for (name, value) in params {
                v.insert(name.clone(), value.clone());
            }
        }
        Ok(())
    }

    /// rclcpp's listing: every name (and its dotted prefix) under `prefixes` (all if none),
    /// at most `depth` levels deep (0: any).
    pub fn list(&self, prefixes: &[String], depth: u64) -> ListParametersResult {
        let within = |rest: &str| depth == 0 || (rest.matches('.').count() as u64) < depth;
        let mut result = ListParametersResult { names: Vec::new(), prefixes: Vec::new() };
        let names: Vec<String> = self.values.lock().map(|v| v.keys().cloned().collect()).unwrap_or_default();
        for name in names {
            let wanted = if prefixes.is_empty() {
                within(&name)
            } else {
                prefixes.iter().any(|p| {
                    name == *p || name.strip_prefix(p.as_str()).and_then(|r| r.strip_prefix('.')).is_some_and(within)
                })
            };
            if wanted {
                if let Some((prefix, _)) = name.rsplit_once('.') {
                    if !result.prefixes.iter().any(|p| p == prefix) {
                        result.prefixes.push(prefix.to_string());
                    }
                }
                result.names.push(name);
            }
        }
        result
    }

    /// The descriptor of `name` from its declaration (type NOT_SET for an unknown name).
    pub fn describe(&self, name: &str) -> raw::ParameterDescriptor {
        let mut d = raw::ParameterDescriptor {
            name: name.to_string(),
            r#type: 0,
            description: String::new(),
            additional_constraints: String::new(),
            read_only: false,
            dynamic_typing: false,
            floating_point_range: Vec::new(),
            integer_range: Vec::new(),
        };
        if name == USE_SIM_TIME {
            d.r#type = ParameterValue::to_parameter_type_raw(&ParameterValue::Boolean(false));
            d.description = "follow /clock (rosgraph_msgs/Clock) instead of the wall clock".into();
            return d;
        }
        let Some(spec) = self.specs.iter().find(|s| s.name == name) else {
            d.description = "not a parameter of this node".into();
            d.read_only = true;
            return d;
        };
        d.r#type = ParameterValue::to_parameter_type_raw(&spec.default);
        d.description = spec.doc.to_string();
        d.read_only = !spec.live;
        if let Some((lo, hi)) = spec.range {
            match spec.param_type() {
                Some(ParamType::Double) => {
                    d.floating_point_range = vec![raw::FloatingPointRange { from_value: lo, to_value: hi, step: 0.0 }]
                }
                Some(ParamType::Integer) => {
                    d.integer_range =
                        vec![raw::IntegerRange { from_value: lo.ceil() as i64, to_value: hi.floor() as i64, step: 1 }]
                }
                _ => d.additional_constraints = format!("each element within [{lo}, {hi}]"),
            }
        }
        if spec.check.is_some() && d.additional_constraints.is_empty() {
            d.additional_constraints = "further checked by the node; a refused set says why".into();
        }
        d
    }
}

/// Whether `value` may be given to `name`: `running` false while the start values are
/// resolved (every parameter may be set then), true for a set over the services.
pub fn validate_set(
    specs: &[ParamSpec],
    name: &str,
    value: &ParameterValue,
    running: bool,
) -> Result<(), ParamRefused> {
    if name == USE_SIM_TIME {
        return match value {
            ParameterValue::Boolean(_) => Ok(()),
            _ => Err(ParamRefused::SimTimeNotBool),
        };
    }
    let spec = specs.iter().find(|s| s.name == name).ok_or_else(|| ParamRefused::Unknown(name.into()))?;
    if running && !spec.live {
        return Err(ParamRefused::ReadOnly(name.into()));
    }
    if ParamType::of(value) != spec.param_type() {
        return Err(spec.wrong_type(value));
    }
    spec.accept(value).map(|_| ())
}

fn result_of(r: Result<(), ParamRefused>) -> raw::SetParametersResult {
    match r {
        Ok(()) => raw::SetParametersResult { successful: true, reason: String::new() },
        Err(e) => raw::SetParametersResult { successful: false, reason: e.to_string() },
    }
}

/// One request to one of the services.
enum Request {
    List(RmwRequestId, ListParametersRequest),
    Get(RmwRequestId, GetParametersRequest),
    Types(RmwRequestId, GetParameterTypesRequest),
    Set(RmwRequestId, SetParametersRequest),
    SetAtomically(RmwRequestId, SetParametersRequest),
    Describe(RmwRequestId, DescribeParametersRequest),
}

struct Servers {
    list: Server<ListParametersRequest, ListParametersResponse>,
    get: Server<GetParametersRequest, GetParametersResponse>,
    types: Server<GetParameterTypesRequest, GetParameterTypesResponse>,
    set: Server<SetParametersRequest, SetParametersResponse>,
    set_atomically: Server<SetParametersRequest, SetParametersAtomicallyResponse>,
    describe: Server<DescribeParametersRequest, DescribeParametersResponse>,
}

/// Creates the six services of `node` and serves them from `parameters` on a thread that
/// ends with the process.
pub fn serve(node: &mut Node, parameters: Arc<LiveParameters>) -> Result<JoinHandle<()>, String> {
    let fqn = node.fully_qualified_name();
    let qos = QosPreset::Command.profile();
    macro_rules! server {
        ($service:literal, $type:literal) => {
            node.create_server(
                ServiceMapping::Enhanced,
                &Name::new(&fqn, $service).map_err(|e| format!("{fqn}/{}: {e}", $service))?,
                &ServiceTypeName::new("rcl_interfaces", $type),
                qos.clone(),
                qos.clone(),
            )
            .map_err(|e| format!("{fqn}/{}: {e:?}", $service))?
        };
    }
    let servers = Servers {
        list: server!("list_parameters", "ListParameters"),
        get: server!("get_parameters", "GetParameters"),
        types: server!("get_parameter_types", "GetParameterTypes"),
        set: server!("set_parameters", "SetParameters"),
        set_atomically: server!("set_parameters_atomically", "SetParametersAtomically"),
        describe: server!("describe_parameters", "DescribeParameters"),
    };
    let events: Publisher<raw::ParameterEvent> = {
        let name = Name::new("/", "parameter_events").map_err(|e| format!("/parameter_events: {e}"))?;
        let topic = node
            .create_topic(
                &name,
                ros2_client::MessageTypeName::new("rcl_interfaces", "ParameterEvent"),
                &QosPreset::Command.profile(),
            )
            .map_err(|e| format!("/parameter_events: {e:?}"))?;
        node.create_publisher(&topic, None).map_err(|e| format!("/parameter_events: {e:?}"))?
    };
    std::thread::Builder::new()
        .name("parameter services".into())
        .spawn(move || futures::executor::block_on(answer(servers, &parameters, &events, &fqn)))
        .map_err(|e| format!("parameter services thread: {e}"))
}

async fn answer(s: Servers, parameters: &LiveParameters, events: &Publisher<raw::ParameterEvent>, fqn: &str) {
    let streams: Vec<BoxStream<'_, Request>> = vec![
        s.list.receive_request_stream().filter_map(|r| async { r.ok().map(|(id, q)| Request::List(id, q)) }).boxed(),
        s.get.receive_request_stream().filter_map(|r| async { r.ok().map(|(id, q)| Request::Get(id, q)) }).boxed(),
        s.types.receive_request_stream().filter_map(|r| async { r.ok().map(|(id, q)| Request::Types(id, q)) }).boxed(),
        s.set.receive_request_stream().filter_map(|r| async { r.ok().map(|(id, q)| Request::Set(id, q)) }).boxed(),
        s.set_atomically
            .receive_request_stream()
            .filter_map(|r| async { r.ok().map(|(id, q)| Request::SetAtomically(id, q)) })
            .boxed(),
        s.describe
            .receive_request_stream()
            .filter_map(|r| async { r.ok().map(|(id, q)| Request::Describe(id, q)) })
            .boxed(),
    ];
    let mut requests = select_all(streams);
    let announce = |changed: Vec<(String, ParameterValue)>| {
        let _ = events.publish(raw::ParameterEvent {
            stamp: ros2_client::builtin_interfaces::Time::now(),
            node: fqn.to_string(),
            new_parameters: Vec::new(),
            changed_parameters: changed
                .into_iter()
                .map(|(name, value)| raw::Parameter { name, value: raw::ParameterValue::from(value) })
                .collect(),
            deleted_parameters: Vec::new(),
        });
    };
    while let Some(request) = requests.next().await {
        let sent = match request {
            Request::List(id, q) => {
                s.list.send_response(id, ListParametersResponse { result: parameters.list(&q.prefixes, q.depth) })
            }
            Request::Get(id, q) => {
                let values = q
                    .names
                    .iter()
                    .map(|n| raw::ParameterValue::from(parameters.get(n).unwrap_or(ParameterValue::NotSet)))
                    .collect();
                s.get.send_response(id, GetParametersResponse { values })
            }
            Request::Types(id, q) => {
                let values = q
                    .names
                    .iter()
                    .map(|n| {
                        ParameterValue::to_parameter_type_raw(&parameters.get(n).unwrap_or(ParameterValue::NotSet))
                    })
                    .collect();
                s.types.send_response(id, GetParameterTypesResponse { values })
            }
            Request::Set(id, q) => {
                let mut results = Vec::new();
                for p in q.parameter {
                    let value = ParameterValue::from(p.value);
                    let r = parameters.set(&p.name, value.clone());
                    if r.is_ok() {
                        announce(vec![(p.name, value)]);
                    }
                    results.push(result_of(r));
                }
                s.set.send_response(id, SetParametersResponse { results })
            }
            Request::SetAtomically(id, q) => {
                let all: Vec<(String, ParameterValue)> =
                    q.parameter.into_iter().map(|p| (p.name, ParameterValue::from(p.value))).collect();
                let r = parameters.set_all(&all);
                if r.is_ok() {
                    announce(all);
                }
                s.set_atomically.send_response(id, SetParametersAtomicallyResponse { result: result_of(r) })
            }
            Request::Describe(id, q) => {
                let values = q.names.iter().map(|n| parameters.describe(n)).collect();
                s.describe.send_response(id, DescribeParametersResponse { values })
            }
        };
        if let Err(e) = sent {
            tracing::warn!("a parameter service's answer was not sent: {e:?}");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn live() -> LiveParameters {
        let specs = vec![
            ParamSpec::f64("gain", 1.0, "how strong").with_range(0.0, 10.0).live(),
            ParamSpec::i64("rate_hz", 30, "how often").with_range(1.0, 100.0),
            ParamSpec::f64_array("chroma", &[0.2, 0.4], "a colour band").with_range(0.0, 1.0),
            ParamSpec::string("target.label", "x", "which object"),
        ];
        let values = specs.iter().map(|s| (s.name.to_string(), s.default.clone())).collect();
        LiveParameters::new(Arc::new(specs), values)
    }

    #[test]
    fn a_descriptor_carries_the_declarations_description_range_and_read_only_flag() {
        let p = live();
        let gain = p.describe("gain");
        assert_eq!((gain.description.as_str(), gain.read_only, gain.r#type), ("how strong", false, 3));
        assert_eq!(gain.floating_point_range.len(), 1);
        assert_eq!((gain.floating_point_range[0].from_value, gain.floating_point_range[0].to_value), (0.0, 10.0));
        let rate = p.describe("rate_hz");
        assert!(rate.read_only, "read at start only");
        assert_eq!(
            (rate.integer_range[0].from_value, rate.integer_range[0].to_value, rate.integer_range[0].step),
            (1, 100, 1)
        );
        assert!(p.describe("chroma").additional_constraints.contains("[0, 1]"));
        assert_eq!(p.describe("nope").r#type, 0);
        assert!(!p.describe(USE_SIM_TIME).read_only);
    }

    #[test]
    fn sets_are_checked_and_atomic_sets_take_all_or_none() {
        let p = live();
        assert!(p.set("gain", ParameterValue::Double(2.0)).is_ok());
        assert!(matches!(p.set("gain", ParameterValue::Double(20.0)), Err(ParamRefused::OutOfRange { .. })));
        assert!(matches!(p.set("rate_hz", ParameterValue::Integer(5)), Err(ParamRefused::ReadOnly(_))));
        let both =
            [("gain".to_string(), ParameterValue::Double(3.0)), ("rate_hz".to_string(), ParameterValue::Integer(5))];
        assert!(p.set_all(&both).is_err());
        assert_eq!(p.get("gain"), Some(ParameterValue::Double(2.0)), "none of an atomic set that failed");
        let names = p.list(&[], 0).names;
        assert!(names.contains(&"target.label".to_string()) && names.contains(&USE_SIM_TIME.to_string()));
        let under = p.list(&["target".to_string()], 0);
        assert_eq!((under.names, under.prefixes), (vec!["target.label".to_string()], vec!["target".to_string()]));
    }
}
