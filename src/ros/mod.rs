//! The thin ROS 2 shell every node shares: `--ros-args`, parameters, QoS presets,
//! sim time, rosout logging, shutdown, and the spin loop. Node cores never see it.

pub mod compressed_image;
pub mod domain;
pub mod inbox;
pub mod param_services;
pub mod param_yaml;
pub mod params;
pub mod qos;
pub mod raw;
pub mod ros_args;
pub mod rosout_layer;
pub mod shell;
pub mod shutdown;
pub mod spin;

pub use inbox::Inbox;
pub use params::{ParamSource, ParamSpec, ParamTable, ParamType};
pub use qos::QosPreset;
pub use ros_args::RosArgs;
pub use shell::{NodeShell, ShellError};
