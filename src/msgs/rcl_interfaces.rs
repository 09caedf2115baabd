//! `rcl_interfaces`: the `/rosout` log record.

use serde::{Deserialize, Serialize};

use super::builtin_interfaces::Time;

/// `rcl_interfaces/msg/Log`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Log {
    pub stamp: Time,
    pub level: u8,
    pub name: String,
    pub msg: String,
    pub file: String,
    pub function: String,
    pub line: u32,
}

impl Log {
    pub const DEBUG: u8 = 10;
    pub const INFO: u8 = 20;
    pub const WARN: u8 = 30;
    pub const ERROR: u8 = 40;
    pub const FATAL: u8 = 50;
}

super::ros_message!(Log, "rcl_interfaces", "Log");
