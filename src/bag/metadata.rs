//! `metadata.yaml` of a rosbag2 bag (format version 9, as ROS 2 Jazzy writes it).

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::error::BagError;

/// The rosbag2 format version we write.
pub const ROSBAG2_VERSION: u32 = 9;

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct MetadataFile {
    pub rosbag2_bagfile_information: BagMetadata,
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct BagMetadata {
    pub version: u32,
    pub storage_identifier: String,
    pub duration: Nanoseconds,
    pub starting_time: NanosecondsSinceEpoch,
    pub message_count: u64,
    pub topics_with_message_count: Vec<TopicWithCount>,
    #[serde(default)]
    pub compression_format: String,
    #[serde(default)]
    pub compression_mode: String,
    pub relative_file_paths: Vec<String>,
    #[serde(default)]
    pub files: Vec<FileInfo>,
    #[serde(default)]
    pub custom_data: Option<std::collections::BTreeMap<String, String>>,
    #[serde(default)]
    pub ros_distro: String,
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Default)]
pub struct Nanoseconds {
    pub nanoseconds: u64,
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Default)]
pub struct NanosecondsSinceEpoch {
    pub nanoseconds_since_epoch: u64,
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct TopicWithCount {
    pub topic_metadata: TopicMetadata,
    pub message_count: u64,
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct TopicMetadata {
    pub name: String,
    #[serde(rename = "type")]
    pub type_name: String,
    pub serialization_format: String,
    /// Version 9: a list of QoS profiles (version 8 wrote a YAML string).
    #[serde(default)]
    pub offered_qos_profiles: serde_yaml::Value,
    #[serde(default)]
    pub type_description_hash: String,
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct FileInfo {
    pub path: String,
    pub starting_time: NanosecondsSinceEpoch,
    pub duration: Nanoseconds,
    pub message_count: u64,
}

impl BagMetadata {
    /// Reads `<folder>/metadata.yaml`.
    pub fn load(folder: &Path) -> Result<Self, BagError> {
        if !folder.exists() {
            return Err(BagError::Missing(folder.to_path_buf()));
        }
        let path = folder.join("metadata.yaml");
        let text = std::fs::read_to_string(&path).map_err(|e| BagError::NotRosbag2 {
            path: folder.to_path_buf(),
            reason: format!("cannot read metadata.yaml: {e}"),
        })?;
        Self::parse(&text, &path)
    }

    /// Parses the text of a `metadata.yaml` (`path` names it in errors).
    pub fn parse(text: &str, path: &Path) -> Result<Self, BagError> {
        let path = path.to_path_buf();
        let file: MetadataFile = serde_yaml::from_str(text)
            .map_err(|e| BagError::NotRosbag2 { path: path.clone(), reason: e.to_string() })?;
        let m = file.rosbag2_bagfile_information;
        if m.storage_identifier != "mcap" {
            return Err(BagError::NotRosbag2 {
                path,
                reason: format!("storage `{}` is not supported (only mcap)", m.storage_identifier),
            });
        }
        Ok(m)
    }

    pub fn to_yaml(&self) -> String {
        serde_yaml::to_string(&MetadataFile { rosbag2_bagfile_information: self.clone() }).unwrap_or_default()
    }
}

/// rosbag2's QoS entry for one publisher (version 9 layout).
pub fn qos_entry(reliable: bool, transient_local: bool, depth: u32) -> serde_yaml::Value {
    let text = format!(
        "history: keep_last\ndepth: {depth}\nreliability: {}\ndurability: {}\n\
         deadline: {{sec: 9223372036, nsec: 854775807}}\nlifespan: {{sec: 9223372036, nsec: 854775807}}\n\
         liveliness: automatic\nliveliness_lease_duration: {{sec: 9223372036, nsec: 854775807}}\n\
         avoid_ros_namespace_conventions: false\n",
        if reliable { "reliable" } else { "best_effort" },
        if transient_local { "transient_local" } else { "volatile" },
    );
    serde_yaml::from_str(&text).unwrap_or(serde_yaml::Value::Null)
}
