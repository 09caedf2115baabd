//! Pure core of the `vision_segmentation` node (seed 002 §3.4): colour segmentation of the
//! two iCub camera images in the log-polar domain, biggest blob per object class, its
//! centroid back-projected to Cartesian pixels, the right camera's retinal error (the eye
//! state `ξe` of the gaze DS) and the object's 3-D position by triangulation, checked every
//! few cycles by a second, independent cue.
//!
//! Data flow of one [`pipeline::StereoPipeline::step`], per camera then per class:
//!
//! ```text
//! ImageView (rgb8 320×240) ──log_polar──▶ 150×150 rgb ──colour_class──▶ mask per class
//!   ──morphology (open, close)──▶ ──components──▶ biggest blob: area, centroid (Cartesian px)
//! both cameras ──triangulation──▶ 3-D point + ray gap ──verification (every N)──▶ status
//! ```
//!
//! Nothing here allocates after [`pipeline::StereoPipeline::new`]; nothing knows ROS.

pub mod colour_class;
pub mod components;
pub mod error;
pub mod image_view;
pub mod log_polar;
pub mod morphology;
pub mod pipeline;
pub mod triangulation;
pub mod verification;

pub use colour_class::{ChromaBox, ColourClassConfig};
pub use error::{ConfigError, ImageError, TriangulationError};
pub use image_view::ImageView;
pub use log_polar::{LogPolarConfig, LogPolarMap};
pub use pipeline::{ClassEstimate, ObjectStatus, PositionEstimate, StereoPipeline, StereoPipelineConfig, StereoResult};
pub use triangulation::{StereoIntrinsics, StereoPoint};
