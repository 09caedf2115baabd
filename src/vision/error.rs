//! Typed failures of the vision core. All are `Copy` so that a bad frame can be reported
//! without allocating.

use std::fmt;

/// An image encoding name, copied inline (at most [`EncodingName::CAPACITY`] bytes) so that
/// [`ImageError`] stays `Copy` and reporting a bad frame allocates nothing.
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct EncodingName {
    bytes: [u8; EncodingName::CAPACITY],
    len: u8,
}

impl EncodingName {
    pub const CAPACITY: usize = 23;

    /// Copies `name`, cut at a character boundary if it is longer than the capacity.
    pub fn new(name: &str) -> Self {
        let mut end = name.len().min(Self::CAPACITY);
        while !name.is_char_boundary(end) {
            end -= 1;
        }
        let mut bytes = [0u8; Self::CAPACITY];
        bytes[..end].copy_from_slice(&name.as_bytes()[..end]);
        Self { bytes, len: end as u8 }
    }

    pub fn as_str(&self) -> &str {
        // Cut at a char boundary in `new`, so this is valid UTF-8.
        std::str::from_utf8(&self.bytes[..self.len as usize]).unwrap_or("?")
    }
}

impl fmt::Display for EncodingName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl fmt::Debug for EncodingName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:?}", self.as_str())
    }
}

/// Why a camera image (a `sensor_msgs/Image`) cannot be read as rgb8.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum ImageError {
    #[error("image encoding is {found:?}, expected \"rgb8\"")]
    UnsupportedEncoding { found: EncodingName },
    #[error("image is {width}x{height}: empty")]
    Empty { width: u32, height: u32 },
    #[error("image is {width}x{height}, expected {expected_width}x{expected_height}")]
    WrongSize { width: u32, height: u32, expected_width: u32, expected_height: u32 },
    #[error("image step is {step} bytes, a {width}-pixel rgb8 row needs at least {min_step}")]
    StepTooSmall { step: usize, width: u32, min_step: usize },
    #[error("image data is {len} bytes, {height} rows of step {step} need {needed}")]
    Truncated { len: usize, height: u32, step: usize, needed: usize },
    #[error("image size overflows the address space")]
    SizeOverflow,
}

/// Why two camera rays give no 3-D point (seed 002 §3.4, triangulation of the two blob
/// centroids).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TriangulationError {
    #[error("camera pose or pixel is not finite")]
    NonFinite,
    #[error("camera intrinsics invalid (fx, fy must be > 0 and finite)")]
    BadIntrinsics,
    #[error("the two camera centres coincide (baseline {baseline_m} m)")]
    NoBaseline { baseline_m: f64 },
    #[error("the two rays are parallel (sin of angle {sin_angle})")]
    ParallelRays { sin_angle: f64 },
    #[error("the closest approach lies behind the {camera} camera (depth {depth_m} m)")]
    BehindCamera { camera: &'static str, depth_m: f64 },
}

/// A configuration (from ROS parameter YAML) that the pipeline refuses, naming the field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    #[error("config field `{field}`: {reason}")]
    Invalid { field: String, reason: String },
    #[error("config YAML: {0}")]
    Yaml(String),
}

impl ConfigError {
    pub(crate) fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::Invalid { field: field.into(), reason: reason.into() }
    }
}
