//! What can go wrong with a bag, naming the folder or file.

use std::path::PathBuf;

use thiserror::Error;

#[derive(Debug, Error)]
pub enum BagError {
    #[error("{0} already exists; refusing to overwrite a bag")]
    Exists(PathBuf),
    #[error("{0} is not a bag folder (missing)")]
    Missing(PathBuf),
    #[error("{path} is not a rosbag2 bag: {reason}")]
    NotRosbag2 { path: PathBuf, reason: String },
    #[error("{path}: the MCAP file is damaged or truncated: {reason}")]
    Damaged { path: PathBuf, reason: String },
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("MCAP: {0}")]
    Mcap(#[from] mcap::McapError),
    #[error("topic {0} has not been added to the bag")]
    UnknownTopic(String),
    #[error(transparent)]
    MsgDef(#[from] crate::msgs::msg_def::MsgDefError),
    #[error("DDS: {0}")]
    Dds(String),
    #[error("{0}")]
    Options(String),
}
