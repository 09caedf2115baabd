//! The `--ros-args` command line, as rcl reads it.
//!
//! Supported: `-p|--param name:=value`, `--params-file FILE`, `-r|--remap from:=to`
//! (with `__ns:=` and `__node:=`), `--log-level [name:=]level`, and `--` or a new
//! `--ros-args` to end/continue the block. Everything outside the blocks is returned
//! untouched for the node's own use.

use std::path::PathBuf;

use ros2_client::ParameterValue;
use thiserror::Error;

/// A malformed `--ros-args` block.
#[derive(Debug, Error, PartialEq)]
pub enum RosArgsError {
    #[error("`{flag}` needs an argument")]
    MissingValue { flag: String },
    #[error("`{flag} {arg}`: expected name:=value")]
    NotAnAssignment { flag: String, arg: String },
    #[error("unknown ROS argument `{0}`")]
    Unknown(String),
    #[error("`{flag} {value}`: {reason}")]
    BadValue { flag: String, value: String, reason: String },
}

/// The ROS part of a node's command line.
#[derive(Debug, Clone, PartialEq)]
pub struct RosArgs {
    /// `-p name:=value`, in order (later ones win).
    pub params: Vec<(String, ParameterValue)>,
    /// `--params-file`, in order (command-line `-p` wins over every file).
    pub params_files: Vec<PathBuf>,
    /// `-r from:=to` topic remappings.
    pub remaps: Vec<(String, String)>,
    /// `-r __ns:=/ns`.
    pub namespace: Option<String>,
    /// `-r __node:=name`.
    pub node_name: Option<String>,
    /// `--log-level level`: every logger's level.
    pub log_level: Option<String>,
    /// `--log-level name:=level`: one logger's (the node's name, or a library's).
    pub logger_levels: Vec<(String, String)>,
    /// `--disable-rosout-logs` (false) / `--enable-rosout-logs`.
    pub rosout_logs: bool,
    /// `--disable-stdout-logs` (false) / `--enable-stdout-logs`: the console.
    pub stdout_logs: bool,
    /// Arguments outside `--ros-args` blocks.
    pub rest: Vec<String>,
}

impl Default for RosArgs {
    /// No arguments: logs to the console and `/rosout` at INFO.
    fn default() -> Self {
        RosArgs {
            params: Vec::new(),
            params_files: Vec::new(),
            remaps: Vec::new(),
            namespace: None,
            node_name: None,
            log_level: None,
            logger_levels: Vec::new(),
            rosout_logs: true,
            stdout_logs: true,
            rest: Vec::new(),
        }
    }
}

impl RosArgs {
    /// Splits `args` (without the program name).
    pub fn parse<I, S>(args: I) -> Result<Self, RosArgsError>
    where
        I: IntoIterator<Item = S>,
        S: Into<String>,
    {
        let mut out = RosArgs::default();
        let mut in_ros = false;
        let mut it = args.into_iter().map(Into::into);
        while let Some(arg) = it.next() {
            if arg == "--ros-args" {
                in_ros = true;
                continue;
            }
            if !in_ros {
                out.rest.push(arg);
                continue;
            }
            let mut value_of = |flag: &str| it.next().ok_or(RosArgsError::MissingValue { flag: flag.to_string() });
            match arg.as_str() {
                "--" => in_ros = false,
                "-p" | "--param" => {
                    let v = value_of(&arg)?;
                    let (name, value) = split_assignment(&arg, &v)?;
                    out.params.push((name, parse_param_value(&value)));
                }
                "--params-file" => out.params_files.push(PathBuf::from(value_of(&arg)?)),
                "-r" | "--remap" => {
                    let v = value_of(&arg)?;
                    let (from, to) = split_assignment(&arg, &v)?;
                    // `node:from:=to` targets one node; we accept and drop the node prefix.
                    let from = from.rsplit_once(':').map(|(_, f)| f.to_string()).unwrap_or(from);
                    match from.as_str() {
                        "__ns" => out.namespace = Some(to),
                        "__node" | "__name" => out.node_name = Some(to),
                        _ => out.remaps.push((from, to)),
                    }
                }
                "--log-level" => {
                    let v = value_of(&arg)?;
                    let level = |l: &str| match l.to_lowercase().as_str() {
                        l @ ("debug" | "info" | "warn" | "error") => Ok(l.to_string()),
                        "fatal" => Ok("error".to_string()),
                        _ => Err(RosArgsError::BadValue {
                            flag: arg.clone(),
                            value: v.clone(),
                            reason: "the level is not one of debug, info, warn, error, fatal".into(),
                        }),
                    };
                    match v.split_once(":=") {
                        Some((name, l)) => out.logger_levels.push((name.to_string(), level(l)?)),
                        None => out.log_level = Some(level(&v)?),
                    }
                }
                "-e" | "--enclave" => {
                    value_of(&arg)?;
                }
                "--disable-rosout-logs" => out.rosout_logs = false,
                "--enable-rosout-logs" => out.rosout_logs = true,
                "--disable-stdout-logs" => out.stdout_logs = false,
                "--enable-stdout-logs" => out.stdout_logs = true,
                "--disable-external-lib-logs" | "--enable-external-lib-logs" => {}
                other => return Err(RosArgsError::Unknown(other.to_string())),
            }
        }
        Ok(out)
    }

    /// The name `topic` is remapped to, or `topic` itself.
    pub fn remap<'a>(&'a self, topic: &'a str) -> &'a str {
        self.remaps
            .iter()
            .rev()
            .find(|(from, _)| from == topic || from.trim_start_matches('/') == topic.trim_start_matches('/'))
            .map(|(_, to)| to.as_str())
            .unwrap_or(topic)
    }
}

fn split_assignment(flag: &str, arg: &str) -> Result<(String, String), RosArgsError> {
    arg.split_once(":=")
        .filter(|(name, _)| !name.is_empty())
        .map(|(n, v)| (n.to_string(), v.to_string()))
        .ok_or_else(|| RosArgsError::NotAnAssignment { flag: flag.to_string(), arg: arg.to_string() })
}

/// A parameter value written on the command line, read as YAML as rcl does
/// (`true`, `3`, `0.5`, `[1.0, 2.0]`, anything else a string).
pub fn parse_param_value(text: &str) -> ParameterValue {
    match serde_yaml::from_str::<serde_yaml::Value>(text) {
        Ok(v) => super::param_yaml::yaml_to_parameter(&v).unwrap_or_else(|_| ParameterValue::String(text.to_string())),
        Err(_) => ParameterValue::String(text.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_ros_and_own_arguments() {
        let a = RosArgs::parse([
            "--scene",
            "x",
            "--ros-args",
            "-p",
            "rate:=30",
            "-p",
            "gain:=0.5",
            "-p",
            "name:=abc",
            "-p",
            "v:=[1.0, 2.0]",
            "--params-file",
            "f.yaml",
            "-r",
            "/a:=/b",
            "-r",
            "__ns:=/robot",
            "-r",
            "__node:=eye",
            "--log-level",
            "debug",
            "--",
            "tail",
        ])
        .unwrap();
        assert_eq!(a.rest, vec!["--scene", "x", "tail"]);
        assert_eq!(a.params[0], ("rate".into(), ParameterValue::Integer(30)));
        assert_eq!(a.params[1], ("gain".into(), ParameterValue::Double(0.5)));
        assert_eq!(a.params[2], ("name".into(), ParameterValue::String("abc".into())));
        assert_eq!(a.params[3], ("v".into(), ParameterValue::DoubleArray(vec![1.0, 2.0])));
        assert_eq!(a.params_files, vec![PathBuf::from("f.yaml")]);
        assert_eq!(a.remap("/a"), "/b");
        assert_eq!(a.remap("a"), "/b");
        assert_eq!(a.remap("/c"), "/c");
        assert_eq!(a.namespace.as_deref(), Some("/robot"));
        assert_eq!(a.node_name.as_deref(), Some("eye"));
        assert_eq!(a.log_level.as_deref(), Some("debug"));
        assert!(a.rosout_logs && a.stdout_logs);
        let b = RosArgs::parse([
            "--ros-args",
            "--log-level",
            "eye:=WARN",
            "--log-level",
            "rustdds:=debug",
            "--disable-rosout-logs",
            "--disable-stdout-logs",
        ])
        .unwrap();
        assert_eq!(b.logger_levels, vec![("eye".into(), "warn".into()), ("rustdds".into(), "debug".into())]);
        assert!(!b.rosout_logs && !b.stdout_logs && b.log_level.is_none());
    }

    #[test]
    fn reports_malformed_arguments() {
        assert_eq!(RosArgs::parse(["--ros-args", "-p"]).unwrap_err(), RosArgsError::MissingValue { flag: "-p".into() });
        assert!(matches!(
            RosArgs::parse(["--ros-args", "-p", "novalue"]).unwrap_err(),
            RosArgsError::NotAnAssignment { .. }
        ));
        assert!(matches!(RosArgs::parse(["--ros-args", "--bogus"]).unwrap_err(), RosArgsError::Unknown(_)));
        assert!(matches!(
            RosArgs::parse(["--ros-args", "--log-level", "eye:=loud"]).unwrap_err(),
            RosArgsError::BadValue { .. }
        ));
    }
}
