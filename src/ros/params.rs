//! Declared parameters: name, type, default, doc and an optional check.
//!
//! The shell declares these with ros2-client (so rclpy's parameter client can list,
//! get and set them); a set of the wrong type or outside the check is refused with
//! its reason and the node keeps its old value.

use ros2_client::ParameterValue;

/// The type of a parameter, as `rcl_interfaces/ParameterType` names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamType {
    Bool,
    Integer,
    Double,
    String,
    BoolArray,
    IntegerArray,
    DoubleArray,
    StringArray,
}

impl ParamType {
    /// The type of a value; `None` for NotSet and byte arrays.
    pub fn of(v: &ParameterValue) -> Option<ParamType> {
        Some(match v {
            ParameterValue::Boolean(_) => ParamType::Bool,
            ParameterValue::Integer(_) => ParamType::Integer,
            ParameterValue::Double(_) => ParamType::Double,
            ParameterValue::String(_) => ParamType::String,
            ParameterValue::BooleanArray(_) => ParamType::BoolArray,
            ParameterValue::IntegerArray(_) => ParamType::IntegerArray,
            ParameterValue::DoubleArray(_) => ParamType::DoubleArray,
            ParameterValue::StringArray(_) => ParamType::StringArray,
            ParameterValue::NotSet | ParameterValue::ByteArray(_) => return None,
        })
    }
}

/// A value check beyond the type: returns the reason for refusing.
pub type ParamCheck = fn(&ParameterValue) -> Result<(), CheckFailed>;

/// Why a value check refused a value (the reason a parameter client is told).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct CheckFailed(pub String);

impl From<&str> for CheckFailed {
    fn from(reason: &str) -> Self {
        CheckFailed(reason.into())
    }
}

/// Why a parameter value is refused (at start from a file or `-p`, or set while running).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamRefused {
    #[error("`{0}` is not a parameter of this node")]
    Unknown(String),
    #[error("parameter `{0}` is read-only: it applies at start (start the node with -p {0}:=…)")]
    ReadOnly(String),
    #[error("use_sim_time must be a bool")]
    SimTimeNotBool,
    #[error("parameter `{name}` is of type {expected:?}, got {got:?}")]
    WrongType { name: String, expected: Option<ParamType>, got: Option<ParamType> },
    #[error("parameter `{name}` must be finite, got {value}")]
    NotFinite { name: String, value: f64 },
    #[error("parameter `{0}` must hold finite numbers")]
    NotFiniteElement(String),
    #[error("parameter `{name}` must lie in [{lo}, {hi}]")]
    OutOfRange { name: String, lo: f64, hi: f64 },
    #[error("parameter `{name}`: {reason}")]
    Check { name: String, reason: CheckFailed },
}

/// One declared parameter of a node.
#[derive(Debug, Clone)]
pub struct ParamSpec {
    pub name: &'static str,
    pub default: ParameterValue,
    pub doc: &'static str,
    pub check: Option<ParamCheck>,
    /// The closed range of a number (or of each element of a double array), as rclcpp's
    /// `FloatingPointRange` / `IntegerRange` descriptors.
    pub range: Option<(f64, f64)>,
    /// The node reads it again while running, so a set over the parameter services takes
    /// effect; otherwise it is read-only (it applies at start) and a set is refused.
    pub live: bool,
}

impl ParamSpec {
    pub fn new(name: &'static str, default: ParameterValue, doc: &'static str) -> Self {
        ParamSpec { name, default, doc, check: None, range: None, live: false }
    }
    pub fn f64(name: &'static str, default: f64, doc: &'static str) -> Self {
        Self::new(name, ParameterValue::Double(default), doc)
    }
    pub fn i64(name: &'static str, default: i64, doc: &'static str) -> Self {
        Self::new(name, ParameterValue::Integer(default), doc)
    }
    pub fn bool(name: &'static str, default: bool, doc: &'static str) -> Self {
        Self::new(name, ParameterValue::Boolean(default), doc)
    }
    pub fn string(name: &'static str, default: &str, doc: &'static str) -> Self {
        Self::new(name, ParameterValue::String(default.to_string()), doc)
    }
    pub fn f64_array(name: &'static str, default: &[f64], doc: &'static str) -> Self {
        Self::new(name, ParameterValue::DoubleArray(default.to_vec()), doc)
    }
    pub fn string_array(name: &'static str, default: &[&str], doc: &'static str) -> Self {
        Self::new(name, ParameterValue::StringArray(default.iter().map(|s| s.to_string()).collect()), doc)
    }
    pub fn with_check(mut self, check: ParamCheck) -> Self {
        self.check = Some(check);
        self
    }
    /// Values outside `[lo, hi]` are refused, at start and on a set.
    pub fn with_range(mut self, lo: f64, hi: f64) -> Self {
        self.range = Some((lo, hi));
        self
    }
    /// Sets over the parameter services take effect while the node runs.
    pub fn live(mut self) -> Self {
        self.live = true;
        self
    }

    pub fn param_type(&self) -> Option<ParamType> {
        ParamType::of(&self.default)
    }

    /// `value` converted to this parameter's type (an integer is taken for a double,
    /// as users write `gain:=1`), or the reason it cannot be.
    pub fn accept(&self, value: &ParameterValue) -> Result<ParameterValue, ParamRefused> {
        let value = match (self.param_type(), value) {
            (Some(ParamType::Double), ParameterValue::Integer(i)) => ParameterValue::Double(*i as f64),
            (Some(ParamType::DoubleArray), ParameterValue::IntegerArray(v)) => {
                ParameterValue::DoubleArray(v.iter().map(|&i| i as f64).collect())
            }
            // An empty YAML list reads as a string array; take it for any array type.
            (Some(ParamType::DoubleArray), ParameterValue::StringArray(v)) if v.is_empty() => {
                ParameterValue::DoubleArray(Vec::new())
            }
            (Some(ParamType::IntegerArray), ParameterValue::StringArray(v)) if v.is_empty() => {
                ParameterValue::IntegerArray(Vec::new())
            }
            _ => value.clone(),
        };
        if ParamType::of(&value) != self.param_type() {
            return Err(self.wrong_type(&value));
        }
        if let ParameterValue::Double(x) = &value {
            if !x.is_finite() {
                return Err(ParamRefused::NotFinite { name: self.name.into(), value: *x });
            }
        }
        if let ParameterValue::DoubleArray(xs) = &value {
            if xs.iter().any(|x| !x.is_finite()) {
                return Err(ParamRefused::NotFiniteElement(self.name.into()));
            }
        }
        if let Some((lo, hi)) = self.range {
            let outside = match &value {
                ParameterValue::Double(x) => !(lo..=hi).contains(x),
                ParameterValue::Integer(i) => !(lo..=hi).contains(&(*i as f64)),
                ParameterValue::DoubleArray(xs) => xs.iter().any(|x| !(lo..=hi).contains(x)),
                _ => false,
            };
            if outside {
                return Err(ParamRefused::OutOfRange { name: self.name.into(), lo, hi });
            }
        }
        if let Some(check) = self.check {
            check(&value).map_err(|reason| ParamRefused::Check { name: self.name.into(), reason })?;
        }
        Ok(value)
    }

    /// `value` is not of this parameter's type.
    pub fn wrong_type(&self, value: &ParameterValue) -> ParamRefused {
        ParamRefused::WrongType { name: self.name.into(), expected: self.param_type(), got: ParamType::of(value) }
    }
}

/// Typed reads of parameter values.
/// Where a node's code reads its parameters: the running node ([`super::NodeShell`]), or a
/// [`ParamTable`] resolved from parameter files without DDS (the offline tools, such as
/// `cds_reach replay planner`). A missing or mistyped value reads as NaN, 0, false or empty.
pub trait ParamSource {
    /// The current value of a declared parameter (its default when not set).
    fn param(&self, name: &str) -> ParameterValue;

    fn param_f64(&self, name: &str) -> f64 {
        self.param(name).as_f64().unwrap_or(f64::NAN)
    }
    fn param_i64(&self, name: &str) -> i64 {
        self.param(name).as_i64().unwrap_or_default()
    }
    fn param_bool(&self, name: &str) -> bool {
        self.param(name).as_bool().unwrap_or_default()
    }
    fn param_string(&self, name: &str) -> String {
        self.param(name).as_str().unwrap_or_default().to_string()
    }
    fn param_f64_array(&self, name: &str) -> Vec<f64> {
        self.param(name).as_f64_slice().map(<[f64]>::to_vec).unwrap_or_default()
    }
    fn param_string_array(&self, name: &str) -> Vec<String> {
        self.param(name).as_string_slice().map(<[String]>::to_vec).unwrap_or_default()
    }
}

/// A node's parameters resolved once (defaults, then files, then `-p`), read without a node.
#[derive(Debug, Clone, Default)]
pub struct ParamTable {
    values: Vec<(String, ParameterValue)>,
}

impl ParamTable {
    pub fn new(values: Vec<(String, ParameterValue)>) -> Self {
        ParamTable { values }
    }
}

impl ParamSource for ParamTable {
    fn param(&self, name: &str) -> ParameterValue {
        self.values.iter().rev().find(|(n, _)| n == name).map_or(ParameterValue::NotSet, |(_, v)| v.clone())
    }
}

pub trait ParamValueExt {
    fn as_f64(&self) -> Option<f64>;
    fn as_i64(&self) -> Option<i64>;
    fn as_bool(&self) -> Option<bool>;
    fn as_str(&self) -> Option<&str>;
    fn as_f64_slice(&self) -> Option<&[f64]>;
    fn as_string_slice(&self) -> Option<&[String]>;
}

impl ParamValueExt for ParameterValue {
    fn as_f64(&self) -> Option<f64> {
        match self {
            ParameterValue::Double(x) => Some(*x),
            ParameterValue::Integer(i) => Some(*i as f64),
            _ => None,
        }
    }
    fn as_i64(&self) -> Option<i64> {
        match self {
            ParameterValue::Integer(i) => Some(*i),
            _ => None,
        }
    }
    fn as_bool(&self) -> Option<bool> {
        match self {
            ParameterValue::Boolean(b) => Some(*b),
            _ => None,
        }
    }
    fn as_str(&self) -> Option<&str> {
        match self {
            ParameterValue::String(s) => Some(s),
            _ => None,
        }
    }
    fn as_f64_slice(&self) -> Option<&[f64]> {
        match self {
            ParameterValue::DoubleArray(v) => Some(v),
            _ => None,
        }
    }
    fn as_string_slice(&self) -> Option<&[String]> {
        match self {
            ParameterValue::StringArray(v) => Some(v),
            _ => None,
        }
    }
}

/// A `[lo, hi]` pair with `lo <= hi` (a colour range, a size interval).
pub fn interval(v: &ParameterValue) -> Result<(), CheckFailed> {
    match v.as_f64_slice() {
        Some([lo, hi]) if lo <= hi => Ok(()),
        Some([lo, hi]) => Err(CheckFailed(format!("expected [lo, hi] with lo <= hi, got [{lo}, {hi}]"))),
        _ => Err(CheckFailed("expected two numbers [lo, hi]".into())),
    }
}

/// Positive number check.
pub fn positive(v: &ParameterValue) -> Result<(), CheckFailed> {
    match v.as_f64() {
        Some(x) if x > 0.0 => Ok(()),
        _ => Err(CheckFailed("must be > 0".into())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepts_coerces_and_refuses() {
        let s = ParamSpec::f64("gain", 1.0, "").with_check(positive);
        assert_eq!(s.accept(&ParameterValue::Integer(2)).unwrap(), ParameterValue::Double(2.0));
        assert!(s.accept(&ParameterValue::String("x".into())).unwrap_err().to_string().contains("type"));
        assert!(s.accept(&ParameterValue::Double(-1.0)).unwrap_err().to_string().contains("> 0"));
        assert!(s.accept(&ParameterValue::Double(f64::NAN)).unwrap_err().to_string().contains("finite"));
        let b = ParamSpec::bool("on", true, "");
        assert!(b.accept(&ParameterValue::Integer(1)).is_err());
    }

    #[test]
    fn ranges_hold_for_integers_and_array_elements_and_intervals_are_ordered() {
        let w = ParamSpec::i64("width", 320, "").with_range(8.0, 4096.0);
        assert!(w.accept(&ParameterValue::Integer(5000)).unwrap_err().to_string().contains("[8, 4096]"));
        assert!(w.accept(&ParameterValue::Integer(64)).is_ok());
        let c = ParamSpec::f64_array("chroma", &[0.2, 0.4], "").with_range(0.0, 1.0).with_check(interval);
        assert!(c.accept(&ParameterValue::DoubleArray(vec![0.2, 1.5])).unwrap_err().to_string().contains("[0, 1]"));
        assert!(c.accept(&ParameterValue::DoubleArray(vec![0.6, 0.4])).unwrap_err().to_string().contains("lo <= hi"));
        assert!(c.accept(&ParameterValue::DoubleArray(vec![0.6])).unwrap_err().to_string().contains("two numbers"));
        assert!(c.accept(&ParameterValue::DoubleArray(vec![0.1, 0.4])).is_ok());
    }
}
