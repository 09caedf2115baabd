//! Parser and resolver for ROS 2 `.msg` interface definitions.
//!
//! Two users: the mirror-drift test (does a serde mirror have the fields of its
//! `.msg`?) and the bag writer, which stores each topic's full definition (the type's
//! text followed by every nested type's, rosbag2's `ros2msg` schema encoding) so that
//! `ros2 bag`, Foxglove and third-party readers can decode the bag without our code.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use thiserror::Error;

/// Why a definition could not be had.
#[derive(Debug, Error)]
pub enum MsgDefError {
    #[error("{file}:{line}: cannot parse `{text}`: {reason}")]
    Parse { file: String, line: usize, text: String, reason: String },
    #[error("no definition of {ros_type} in {searched:?}")]
    NotFound { ros_type: String, searched: Vec<PathBuf> },
    #[error("cannot read {path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("type name `{0}` is not of the form package/Type or package/msg/Type")]
    BadTypeName(String),
}

/// The element type of a field.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum BaseType {
    /// `bool`, `byte`, `char`, `int8` … `float64`, `string`, `wstring` (bounds dropped).
    Primitive(String),
    /// A nested message, fully qualified (`package/Type`).
    Message { package: String, name: String },
}

/// Scalar, fixed array, bounded or unbounded sequence.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Arity {
    Scalar,
    Fixed(usize),
    Bounded(usize),
    Unbounded,
}

/// One field of a message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Field {
    pub name: String,
    pub base: BaseType,
    pub arity: Arity,
}

/// One constant (`uint8 FOO = 1`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Constant {
    pub name: String,
    pub ty: String,
    pub value: String,
}

/// A parsed `.msg` file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MessageDefinition {
    pub package: String,
    pub name: String,
    pub fields: Vec<Field>,
    pub constants: Vec<Constant>,
    /// The file's text as written (comments included), for bag schemas.
    pub text: String,
}

const PRIMITIVES: &[&str] = &[
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64",
    "uint64", "string", "wstring",
];

/// Splits `pkg/Type` or `pkg/msg/Type` (or the DDS `pkg::msg::dds_::Type_`).
pub fn split_type_name(ros_type: &str) -> Result<(String, String), MsgDefError> {
    if let Some(rest) = ros_type.strip_suffix('_') {
        let parts: Vec<&str> = rest.split("::").collect();
        if parts.len() == 4 && parts[1] == "msg" && parts[2] == "dds_" {
            return Ok((parts[0].to_string(), parts[3].to_string()));
        }
    }
    let parts: Vec<&str> = ros_type.split('/').collect();
    match parts.as_slice() {
        [p, n] if !p.is_empty() && !n.is_empty() => Ok((p.to_string(), n.to_string())),
        [p, "msg", n] if !p.is_empty() && !n.is_empty() => Ok((p.to_string(), n.to_string())),
        _ => Err(MsgDefError::BadTypeName(ros_type.to_string())),
    }
}

impl MessageDefinition {
    /// Parses the text of `package/name`'s `.msg` file; `file` names it in errors.
    pub fn parse(package: &str, name: &str, text: &str, file: &str) -> Result<Self, MsgDefError> {
        let mut fields = Vec::new();
        let mut constants = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let err = |reason: &str| MsgDefError::Parse {
                file: file.to_string(),
                line: i + 1,
                text: raw.to_string(),
                reason: reason.to_string(),
            };
            let (ty, rest) = line.split_once(char::is_whitespace).ok_or_else(|| err("expected `type name`"))?;
            let rest = rest.trim();
            if let Some((cname, value)) = rest.split_once('=') {
                constants.push(Constant {
                    name: cname.trim().to_string(),
                    ty: ty.to_string(),
                    value: value.trim().to_string(),
                });
                continue;
            }
            let fname = rest.split_whitespace().next().ok_or_else(|| err("missing field name"))?;
            let (base, arity) = parse_field_type(ty, package).map_err(|r| err(&r.to_string()))?;
            fields.push(Field { name: fname.to_string(), base, arity });
        }
        Ok(MessageDefinition {
            package: package.to_string(),
            name: name.to_string(),
            fields,
            constants,
            text: text.to_string(),
        })
    }
}

/// Why a field's type cannot be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
enum FieldTypeError {
    #[error("unclosed `[`")]
    Unclosed,
    #[error("bad bound `{0}`")]
    Bound(String),
    #[error("bad array size `{0}`")]
    Size(String),
    #[error("bad type `{0}`")]
    Type(String),
}

fn parse_field_type(ty: &str, package: &str) -> Result<(BaseType, Arity), FieldTypeError> {
    let (elem, arity) = match ty.find('[') {
        None => (ty, Arity::Scalar),
        Some(open) => {
            let inner = ty[open + 1..].strip_suffix(']').ok_or(FieldTypeError::Unclosed)?;
            let arity = if inner.is_empty() {
                Arity::Unbounded
            } else if let Some(n) = inner.strip_prefix("<=") {
                Arity::Bounded(n.parse().map_err(|_| FieldTypeError::Bound(n.into()))?)
            } else {
                Arity::Fixed(inner.parse().map_err(|_| FieldTypeError::Size(inner.into()))?)
            };
            (&ty[..open], arity)
        }
    };
    // string<=N: the bound does not change the wire layout.
    let elem = elem.split("<=").next().unwrap_or(elem);
    if PRIMITIVES.contains(&elem) {
        return Ok((BaseType::Primitive(elem.to_string()), arity));
    }
    let base = match elem.split('/').collect::<Vec<_>>().as_slice() {
        [n] => BaseType::Message { package: package.to_string(), name: n.to_string() },
        [p, n] | [p, "msg", n] => BaseType::Message { package: p.to_string(), name: n.to_string() },
        _ => return Err(FieldTypeError::Type(elem.into())),
    };
    Ok((base, arity))
}

/// Finds `.msg` files: this repository's `msgs/` for `cds_reach_msgs`, then each
/// `share/<package>/msg/` under `AMENT_PREFIX_PATH` and the repository's `.venv`, then the
/// repository's `msgs_fallback/<package>/msg/` (standard packages the PyPI wheels lack).
#[derive(Debug, Clone)]
pub struct MsgResolver {
    own_package_dir: PathBuf,
    share_dirs: Vec<PathBuf>,
    fallback_dir: PathBuf,
}

impl Default for MsgResolver {
    fn default() -> Self {
        Self::from_env()
    }
}

impl MsgResolver {
    /// The search path of this checkout and the environment.
    pub fn from_env() -> Self {
        let repo = crate::paths::repo_root();
        let mut share_dirs = Vec::new();
        if let Ok(prefixes) = std::env::var("AMENT_PREFIX_PATH") {
            share_dirs.extend(std::env::split_paths(&prefixes).map(|p| p.join("share")));
        }
        share_dirs.push(repo.join(".venv").join("share"));
        MsgResolver { own_package_dir: repo.join("msgs"), share_dirs, fallback_dir: repo.join("msgs_fallback") }
    }

    fn candidates(&self, package: &str, name: &str) -> Vec<PathBuf> {
        let mut c = Vec::new();
        if package == "cds_reach_msgs" {
            c.push(self.own_package_dir.join("msg").join(format!("{name}.msg")));
        }
        for d in &self.share_dirs {
            c.push(d.join(package).join("msg").join(format!("{name}.msg")));
        }
        c.push(self.fallback_dir.join(package).join("msg").join(format!("{name}.msg")));
        c
    }

    /// The parsed definition of `package/name`.
    pub fn definition(&self, package: &str, name: &str) -> Result<MessageDefinition, MsgDefError> {
        let candidates = self.candidates(package, name);
        for path in &candidates {
            if path.is_file() {
                let text =
                    std::fs::read_to_string(path).map_err(|source| MsgDefError::Io { path: path.clone(), source })?;
                return MessageDefinition::parse(package, name, &text, &path.display().to_string());
            }
        }
        Err(MsgDefError::NotFound { ros_type: format!("{package}/{name}"), searched: candidates })
    }

    /// rosbag2's `ros2msg` schema text: the type's definition, then each nested type's
    /// after a line of 80 `=` and `MSG: package/Type`, depth first, each once.
    pub fn full_definition_text(&self, ros_type: &str) -> Result<String, MsgDefError> {
        let (package, name) = split_type_name(ros_type)?;
        let top = self.definition(&package, &name)?;
        let mut out = top.text.trim_end().to_string();
        let mut seen = BTreeSet::new();
        self.append_dependencies(&top, &mut seen, &mut out)?;
        out.push('\n');
        Ok(out)
    }

    fn append_dependencies(
        &self,
        def: &MessageDefinition,
        seen: &mut BTreeSet<(String, String)>,
        out: &mut String,
    ) -> Result<(), MsgDefError> {
        for field in &def.fields {
            if let BaseType::Message { package, name } = &field.base {
                if !seen.insert((package.clone(), name.clone())) {
                    continue;
                }
                let dep = self.definition(package, name)?;
                out.push('\n');
                out.push_str(&"=".repeat(80));
                out.push_str(&format!("\nMSG: {package}/{name}\n"));
                out.push_str(dep.text.trim_end());
                self.append_dependencies(&dep, seen, out)?;
            }
        }
        Ok(())
    }
}

/// Reads every `.msg` file of a package folder (`<dir>/msg/*.msg`).
pub fn parse_package_dir(package: &str, dir: &Path) -> Result<Vec<MessageDefinition>, MsgDefError> {
    let msg_dir = dir.join("msg");
    let entries = std::fs::read_dir(&msg_dir).map_err(|source| MsgDefError::Io { path: msg_dir.clone(), source })?;
    let mut defs = Vec::new();
    for e in entries.flatten() {
        let path = e.path();
        if path.extension().is_some_and(|x| x == "msg") {
            let name = path.file_stem().and_then(|s| s.to_str()).unwrap_or_default().to_string();
            let text =
                std::fs::read_to_string(&path).map_err(|source| MsgDefError::Io { path: path.clone(), source })?;
            defs.push(MessageDefinition::parse(package, &name, &text, &path.display().to_string())?);
        }
    }
    defs.sort_by(|a, b| a.name.cmp(&b.name));
    Ok(defs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_fields_arrays_and_constants() {
        let text = "# c\nuint8 A = 3\nstd_msgs/Header header # x\nfloat64[9] k\nstring<=5[] names\nRegionOfInterest roi\nint32[<=4] b\n";
        let d = MessageDefinition::parse("sensor_msgs", "X", text, "X.msg").unwrap();
        assert_eq!(d.constants.len(), 1);
        assert_eq!(d.constants[0].value, "3");
        assert_eq!(d.fields.len(), 5);
        assert_eq!(d.fields[1].arity, Arity::Fixed(9));
        assert_eq!(d.fields[2].base, BaseType::Primitive("string".into()));
        assert_eq!(d.fields[2].arity, Arity::Unbounded);
        assert_eq!(
            d.fields[3].base,
            BaseType::Message { package: "sensor_msgs".into(), name: "RegionOfInterest".into() }
        );
        assert_eq!(d.fields[4].arity, Arity::Bounded(4));
    }

    #[test]
    fn rejects_garbage_with_line() {
        let e = MessageDefinition::parse("p", "X", "float64\n", "X.msg").unwrap_err();
        assert!(e.to_string().contains("X.msg:1"), "{e}");
        let e = MessageDefinition::parse("p", "X", "float64[x] a\n", "X.msg").unwrap_err();
        assert!(e.to_string().contains("bad array size"), "{e}");
    }

    #[test]
    fn splits_type_names() {
        assert_eq!(split_type_name("a/msg/B").unwrap(), ("a".into(), "B".into()));
        assert_eq!(split_type_name("a/B").unwrap(), ("a".into(), "B".into()));
        assert_eq!(split_type_name("a::msg::dds_::B_").unwrap(), ("a".into(), "B".into()));
        assert!(split_type_name("nope").is_err());
    }
}
