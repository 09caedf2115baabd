//! One type per concept shared by the nodes: sides, the camera model,
//! the typed DS states (pixels, metres, radians) and their gains, the task segment, a normal
//! distribution to draw from.

pub mod camera;
pub mod ds_state;
pub mod normal;
pub mod segment;
pub mod side;
pub mod unknown_name;

pub use camera::PinholeCamera;
pub use ds_state::{Gains, HandOffset, PalmOffset, RetinalError, HAND_DOF};
pub use normal::Normal;
pub use segment::{Segment, SegmentKind};
pub use side::{Side, Stereo};
pub use unknown_name::UnknownName;
