//! ROS 2 parameter files (`--params-file`), in the format rcl reads:
//!
//! ```yaml
//! /**:                      # every node
//!   ros__parameters:
//!     use_sim_time: true
//! icub_sim:                 # by node name, or /namespace/name
//!   ros__parameters:
//!     rate_hz: 100
//!     camera:               # nested maps become dotted names: camera.width
//!       width: 320
//! ```

use std::path::{Path, PathBuf};

use ros2_client::ParameterValue;
use thiserror::Error;

use super::params::ParamSpec;

/// A parameter file that cannot be used, naming the file and the key.
#[derive(Debug, Error)]
pub enum ParamFileError {
    #[error("cannot read parameter file {file}: {source}")]
    Io { file: PathBuf, source: std::io::Error },
    #[error("parameter file {file} is not valid YAML: {source}")]
    Yaml { file: PathBuf, source: serde_yaml::Error },
    #[error("parameter file {file}: {key}: {reason}")]
    Bad { file: PathBuf, key: String, reason: String },
}

/// Reads the parameters that `file` sets for the node `/namespace/name`, in file order.
pub fn load_for_node(
    file: &Path,
    namespace: &str,
    name: &str,
) -> Result<Vec<(String, ParameterValue)>, ParamFileError> {
    let text =
        std::fs::read_to_string(file).map_err(|source| ParamFileError::Io { file: file.to_path_buf(), source })?;
    parse_for_node(&text, file, namespace, name)
}

/// As [`load_for_node`], from text; `file` names the source in errors.
pub fn parse_for_node(
    text: &str,
    file: &Path,
    namespace: &str,
    name: &str,
) -> Result<Vec<(String, ParameterValue)>, ParamFileError> {
    let bad = |key: &str, reason: &str| ParamFileError::Bad {
        file: file.to_path_buf(),
        key: key.to_string(),
        reason: reason.to_string(),
    };
    let doc: serde_yaml::Value =
        serde_yaml::from_str(text).map_err(|source| ParamFileError::Yaml { file: file.to_path_buf(), source })?;
    let top = match &doc {
        serde_yaml::Value::Mapping(m) => m,
        serde_yaml::Value::Null => return Ok(Vec::new()),
        _ => return Err(bad("<top>", "expected a mapping of node names")),
    };
    let mut out = Vec::new();
    for (node_key, node_val) in top {
        let node_key = node_key.as_str().ok_or_else(|| bad("<top>", "node names must be strings"))?;
        let body = node_val.as_mapping().ok_or_else(|| bad(node_key, "expected a mapping with `ros__parameters`"))?;
        let params = body.get("ros__parameters").ok_or_else(|| bad(node_key, "missing `ros__parameters`"))?;
        if !node_pattern_matches(node_key, namespace, name) {
            continue;
        }
        flatten(params, "", node_key, &mut out, &bad)?;
    }
    Ok(out)
}

fn flatten(
    v: &serde_yaml::Value,
    prefix: &str,
    node_key: &str,
    out: &mut Vec<(String, ParameterValue)>,
    bad: &dyn Fn(&str, &str) -> ParamFileError,
) -> Result<(), ParamFileError> {
    let map = match v {
        serde_yaml::Value::Mapping(m) => m,
        serde_yaml::Value::Null => return Ok(()),
        _ => return Err(bad(&format!("{node_key}.ros__parameters"), "expected a mapping of parameters")),
    };
    for (k, val) in map {
        let k = k
            .as_str()
            .map(str::to_string)
            .or_else(|| serde_yaml::to_string(k).ok().map(|s| s.trim().to_string()))
            .unwrap_or_default();
        let full = if prefix.is_empty() { k } else { format!("{prefix}.{k}") };
        if val.is_mapping() {
            flatten(val, &full, node_key, out, bad)?;
        } else {
            let pv =
                yaml_to_parameter(val).map_err(|reason| bad(&format!("{node_key}.{full}"), &reason.to_string()))?;
            out.push((full, pv));
        }
    }
    Ok(())
}

/// Does a node key of a parameter file (`name`, `/ns/name`, `/**`, `/**/name`, `/ns/*`)
/// select the node `/namespace/name`?
pub fn node_pattern_matches(pattern: &str, namespace: &str, name: &str) -> bool {
    let ns = namespace.trim_matches('/');
    let fqn = if ns.is_empty() { name.to_string() } else { format!("{ns}/{name}") };
    let p = pattern.trim_start_matches('/');
    if p == "**" {
        return true;
    }
    if let Some(base) = p.strip_prefix("**/") {
        return base == name || base == "*";
    }
    if let Some(pns) = p.strip_suffix("/*") {
        return pns == ns;
    }
    p == fqn || (!pattern.starts_with('/') && p == name) || (ns.is_empty() && p == name)
}

/// Why a YAML value is not a parameter value.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NotAParameter {
    #[error("number out of range")]
    NumberOutOfRange,
    #[error("an array must hold values of one type (bool, integer, double or string)")]
    MixedArray,
    #[error("a parameter needs a value")]
    Null,
    #[error("unexpected mapping")]
    Mapping,
    #[error("tagged YAML values are not parameters")]
    Tagged,
}

/// One YAML value as a ROS parameter value; arrays must be of one type.
pub fn yaml_to_parameter(v: &serde_yaml::Value) -> Result<ParameterValue, NotAParameter> {
    use serde_yaml::Value as Y;
    Ok(match v {
        Y::Bool(b) => ParameterValue::Boolean(*b),
        Y::Number(n) if n.is_i64() => ParameterValue::Integer(n.as_i64().unwrap_or_default()),
        Y::Number(n) => ParameterValue::Double(n.as_f64().ok_or(NotAParameter::NumberOutOfRange)?),
        Y::String(s) => ParameterValue::String(s.clone()),
        Y::Sequence(items) => {
            if items.is_empty() {
                return Ok(ParameterValue::StringArray(Vec::new()));
            }
            if items.iter().all(Y::is_bool) {
                ParameterValue::BooleanArray(items.iter().filter_map(Y::as_bool).collect())
            } else if items.iter().all(Y::is_i64) {
                ParameterValue::IntegerArray(items.iter().filter_map(Y::as_i64).collect())
            } else if items.iter().all(Y::is_number) {
                ParameterValue::DoubleArray(items.iter().filter_map(Y::as_f64).collect())
            } else if items.iter().all(Y::is_string) {
                ParameterValue::StringArray(items.iter().filter_map(|s| s.as_str().map(str::to_string)).collect())
            } else {
                return Err(NotAParameter::MixedArray);
            }
        }
        Y::Null => return Err(NotAParameter::Null),
        Y::Mapping(_) => return Err(NotAParameter::Mapping),
        Y::Tagged(_) => return Err(NotAParameter::Tagged),
    })
}

/// The parameter file of the node `name` that sets every parameter of `specs` to its default,
/// each under its doc as a comment, dotted names nested (`perturbation.object` under
/// `perturbation:`), and `use_sim_time: true` when the node runs on the simulator's clock.
/// What [`parse_for_node`] reads back is the specs' defaults, value for value.
pub fn write_for_node(name: &str, specs: &[ParamSpec], sim_time: bool, header: &str) -> String {
    let mut out = String::new();
    for line in header.lines() {
        out.push_str(&format!("# {line}\n").replace("# \n", "#\n"));
    }
    out.push_str(&format!("{name}:\n  ros__parameters:\n"));
    let mut group: Option<&str> = None;
    for spec in specs {
        let (prefix, key) = match spec.name.rsplit_once('.') {
            Some((prefix, key)) => (Some(prefix), key),
            None => (None, spec.name),
        };
        if prefix != group {
            if let Some(prefix) = prefix {
                out.push_str(&format!("    {prefix}:\n"));
            }
            group = prefix;
        }
        let indent = if prefix.is_some() { "      " } else { "    " };
        out.push_str(&format!("{indent}# {}\n", spec.doc));
        out.push_str(&format!("{indent}{key}: {}\n", yaml_value(&spec.default)));
    }
    if sim_time {
        out.push_str("    # the simulator's /clock\n    use_sim_time: true\n");
    }
    out
}

/// A parameter value in YAML flow style, read back as the same type (a double keeps its
/// point, a string that YAML would read as something else is quoted).
fn yaml_value(v: &ParameterValue) -> String {
    let double = |x: &f64| format!("{x:?}");
    let list = |items: Vec<String>| format!("[{}]", items.join(", "));
    match v {
        ParameterValue::Boolean(b) => b.to_string(),
        ParameterValue::Integer(i) => i.to_string(),
        ParameterValue::Double(x) => double(x),
        ParameterValue::String(s) => yaml_string(s),
        ParameterValue::BooleanArray(v) => list(v.iter().map(bool::to_string).collect()),
        ParameterValue::IntegerArray(v) => list(v.iter().map(i64::to_string).collect()),
        ParameterValue::DoubleArray(v) => list(v.iter().map(double).collect()),
        ParameterValue::StringArray(v) => list(v.iter().map(|s| yaml_string(s)).collect()),
        ParameterValue::ByteArray(v) => list(v.iter().map(u8::to_string).collect()),
        ParameterValue::NotSet => "~".into(),
    }
}

/// A string bare when YAML reads it back as that string, else single-quoted.
fn yaml_string(s: &str) -> String {
    let plain = !s.is_empty()
        && s.chars().all(|c| c.is_alphanumeric() || "/._-+".contains(c))
        && matches!(serde_yaml::from_str::<serde_yaml::Value>(s), Ok(serde_yaml::Value::String(ref r)) if r == s);
    if plain {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "''"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = "
/**:
  ros__parameters:
    use_sim_time: true
vision:
  ros__parameters:
    rate: 30
    camera:
      width: 320
      gains: [1, 2.5]
other:
  ros__parameters:
    rate: 1
";

    #[test]
    fn selects_nodes_and_flattens() {
        let p = parse_for_node(FILE, Path::new("f.yaml"), "/", "vision").unwrap();
        assert_eq!(
            p,
            vec![
                ("use_sim_time".into(), ParameterValue::Boolean(true)),
                ("rate".into(), ParameterValue::Integer(30)),
                ("camera.width".into(), ParameterValue::Integer(320)),
                ("camera.gains".into(), ParameterValue::DoubleArray(vec![1.0, 2.5])),
            ]
        );
    }

    #[test]
    fn patterns() {
        assert!(node_pattern_matches("/**", "/a", "n"));
        assert!(node_pattern_matches("/**/n", "/a", "n"));
        assert!(node_pattern_matches("/a/n", "/a", "n"));
        assert!(node_pattern_matches("n", "/", "n"));
        assert!(node_pattern_matches("/a/*", "/a", "n"));
        assert!(!node_pattern_matches("/b/n", "/a", "n"));
        assert!(!node_pattern_matches("m", "/", "n"));
    }

    #[test]
    fn errors_name_file_and_key() {
        let e = parse_for_node("vision:\n  ros__parameters:\n    v: [1, a]\n", Path::new("cfg.yaml"), "/", "vision")
            .unwrap_err()
            .to_string();
        assert!(e.contains("cfg.yaml") && e.contains("vision.v"), "{e}");
        let e =
            parse_for_node("vision:\n  params: {}\n", Path::new("cfg.yaml"), "/", "vision").unwrap_err().to_string();
        assert!(e.contains("ros__parameters"), "{e}");
        let e = parse_for_node("vision: [\n", Path::new("cfg.yaml"), "/", "vision").unwrap_err().to_string();
        assert!(e.contains("cfg.yaml") && e.contains("YAML"), "{e}");
    }

    #[test]
    fn a_written_file_reads_back_as_the_specs_defaults() {
        let specs = vec![
            ParamSpec::f64("rate", 100.0, "a rate [Hz]"),
            ParamSpec::f64("small", 1e-6, "tiny"),
            ParamSpec::string("empty", "", "nothing"),
            ParamSpec::string("yes", "true", "a string YAML would read as a bool"),
            ParamSpec::string("path", "config/models/arm_ds.yaml", "a file"),
            ParamSpec::f64_array("none", &[], "no values"),
            ParamSpec::f64_array("q", &[1.0, -0.5], "two"),
            ParamSpec::string_array("labels", &["a b", "it's"], "strings"),
            ParamSpec::bool("on", true, "a switch"),
            ParamSpec::i64("count", 3, "integer"),
            ParamSpec::string("group.object", "target", "nested"),
            ParamSpec::f64("group.distance", 0.12, "nested too"),
        ];
        let text = write_for_node("n", &specs, true, "header line\n\nafter a blank");
        assert!(text.starts_with("# header line\n#\n# after a blank\nn:\n"), "{text}");
        let back = parse_for_node(&text, Path::new("n.yaml"), "/", "n").unwrap();
        for spec in &specs {
            let (_, value) =
                back.iter().find(|(k, _)| k == spec.name).unwrap_or_else(|| panic!("{}: {text}", spec.name));
            assert_eq!(spec.accept(value).as_ref(), Ok(&spec.default), "{}: {text}", spec.name);
        }
        assert!(back.contains(&("use_sim_time".into(), ParameterValue::Boolean(true))));
    }
}
