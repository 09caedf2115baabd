//! Writes a rosbag2 folder: `<folder>/<name>_0.mcap` and `metadata.yaml` on finish.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use super::error::BagError;
use super::metadata::{self, BagMetadata, FileInfo, Nanoseconds, NanosecondsSinceEpoch, TopicMetadata, TopicWithCount};
use crate::msgs::msg_def::MsgResolver;

/// How the MCAP chunks of a bag are compressed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ChunkCompression {
    #[default]
    None,
    Zstd,
    Lz4,
}

impl ChunkCompression {
    fn mcap(self) -> Option<mcap::Compression> {
        match self {
            ChunkCompression::None => None,
            ChunkCompression::Zstd => Some(mcap::Compression::Zstd),
            ChunkCompression::Lz4 => Some(mcap::Compression::Lz4),
        }
    }
}

impl std::str::FromStr for ChunkCompression {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "none" | "" => Ok(ChunkCompression::None),
            "zstd" => Ok(ChunkCompression::Zstd),
            "lz4" => Ok(ChunkCompression::Lz4),
            other => Err(format!("compression `{other}` is not one of zstd, lz4, none")),
        }
    }
}

struct TopicEntry {
    channel_id: u16,
    metadata: TopicMetadata,
    count: u64,
}

/// An open bag being written. Dropping it without [`BagWriter::finish`] leaves an
/// MCAP file without summary and no metadata.yaml (readers report it truncated).
pub struct BagWriter {
    folder: PathBuf,
    file_name: String,
    mcap: mcap::Writer<BufWriter<File>>,
    topics: BTreeMap<String, TopicEntry>,
    schemas: BTreeMap<String, u16>,
    resolver: MsgResolver,
    first_ns: Option<u64>,
    last_ns: u64,
    sequence: u32,
    custom_data: BTreeMap<String, String>,
}

impl BagWriter {
    /// Creates the folder; refuses one that exists. Chunks are not compressed.
    pub fn create(folder: &Path) -> Result<Self, BagError> {
        Self::create_compressed(folder, ChunkCompression::None)
    }

    /// As [`BagWriter::create`], each MCAP chunk compressed as `compression` says (what
    /// rosbag2's MCAP storage presets do; `metadata.yaml` names no compression, as theirs).
    pub fn create_compressed(folder: &Path, compression: ChunkCompression) -> Result<Self, BagError> {
        if folder.exists() {
            return Err(BagError::Exists(folder.to_path_buf()));
        }
        std::fs::create_dir_all(folder).map_err(|source| BagError::Io { path: folder.to_path_buf(), source })?;
        let stem = folder.file_name().and_then(|s| s.to_str()).unwrap_or("bag").to_string();
        let file_name = format!("{stem}_0.mcap");
        let path = folder.join(&file_name);
        let file = File::create(&path).map_err(|source| BagError::Io { path: path.clone(), source })?;
        let mcap = mcap::WriteOptions::new()
            .profile("ros2")
            .library("cds_reach")
            .compression(compression.mcap())
            .chunk_size(Some(4 * 1024 * 1024))
            .create(BufWriter::with_capacity(1 << 20, file))?;
        Ok(BagWriter {
            folder: folder.to_path_buf(),
            file_name,
            mcap,
            topics: BTreeMap::new(),
            schemas: BTreeMap::new(),
            resolver: MsgResolver::from_env(),
            first_ns: None,
            last_ns: 0,
            sequence: 0,
            custom_data: BTreeMap::new(),
        })
    }

    /// Adds a topic of `ros_type` (`pkg/msg/Type`); its definition is looked up
    /// with [`MsgResolver`] and stored as the channel's schema.
    pub fn add_topic(&mut self, topic: &str, ros_type: &str, qos: serde_yaml::Value) -> Result<(), BagError> {
        if self.topics.contains_key(topic) {
            return Ok(());
        }
        let (pkg, name) = crate::msgs::msg_def::split_type_name(ros_type)?;
        let ros_type = format!("{pkg}/msg/{name}");
        let schema_id = match self.schemas.get(&ros_type) {
            Some(id) => *id,
            None => {
                let text = self.resolver.full_definition_text(&ros_type)?;
                let id = self.mcap.add_schema(&ros_type, "ros2msg", text.as_bytes())?;
                self.schemas.insert(ros_type.clone(), id);
                id
            }
        };
        let qos_list = serde_yaml::Value::Sequence(vec![qos]);
        let mut channel_meta = BTreeMap::new();
        channel_meta.insert("offered_qos_profiles".to_string(), serde_yaml::to_string(&qos_list).unwrap_or_default());
        let channel_id = self.mcap.add_channel(schema_id, topic, "cdr", &channel_meta)?;
        self.topics.insert(
            topic.to_string(),
            TopicEntry {
                channel_id,
                metadata: TopicMetadata {
                    name: topic.to_string(),
                    type_name: ros_type,
                    serialization_format: "cdr".into(),
                    offered_qos_profiles: qos_list,
                    type_description_hash: String::new(),
                },
                count: 0,
            },
        );
        Ok(())
    }

    /// Writes one serialised message (CDR with its 4-byte header) received at `log_time_ns`.
    pub fn write(&mut self, topic: &str, log_time_ns: u64, data: &[u8]) -> Result<(), BagError> {
        let entry = self.topics.get_mut(topic).ok_or_else(|| BagError::UnknownTopic(topic.to_string()))?;
        entry.count += 1;
        self.sequence = self.sequence.wrapping_add(1);
        self.mcap.write_to_known_channel(
            &mcap::records::MessageHeader {
                channel_id: entry.channel_id,
                sequence: self.sequence,
                log_time: log_time_ns,
                publish_time: log_time_ns,
            },
            data,
        )?;
        self.first_ns = Some(self.first_ns.map_or(log_time_ns, |f| f.min(log_time_ns)));
        self.last_ns = self.last_ns.max(log_time_ns);
        Ok(())
    }

    /// Sets `key` of the metadata's `custom_data` (rosbag2's free-form strings).
    pub fn set_custom_data(&mut self, key: &str, value: &str) {
        self.custom_data.insert(key.to_string(), value.to_string());
    }

    /// Messages written so far.
    pub fn message_count(&self) -> u64 {
        self.topics.values().map(|t| t.count).sum()
    }

    /// Closes the MCAP file and writes `metadata.yaml`.
    pub fn finish(mut self) -> Result<BagMetadata, BagError> {
        let start = self.first_ns.unwrap_or(0);
        let duration = self.last_ns.saturating_sub(start);
        let count = self.message_count();
        let meta = BagMetadata {
            version: metadata::ROSBAG2_VERSION,
            storage_identifier: "mcap".into(),
            duration: Nanoseconds { nanoseconds: duration },
            starting_time: NanosecondsSinceEpoch { nanoseconds_since_epoch: start },
            message_count: count,
            topics_with_message_count: self
                .topics
                .values()
                .map(|t| TopicWithCount { topic_metadata: t.metadata.clone(), message_count: t.count })
                .collect(),
            compression_format: String::new(),
            compression_mode: String::new(),
            relative_file_paths: vec![self.file_name.clone()],
            files: vec![FileInfo {
                path: self.file_name.clone(),
                starting_time: NanosecondsSinceEpoch { nanoseconds_since_epoch: start },
                duration: Nanoseconds { nanoseconds: duration },
                message_count: count,
            }],
            custom_data: (!self.custom_data.is_empty()).then(|| std::mem::take(&mut self.custom_data)),
            ros_distro: "jazzy".into(),
        };
        let yaml = meta.to_yaml();
        let mut md = BTreeMap::new();
        md.insert("serialized_metadata".to_string(), yaml.clone());
        self.mcap.write_metadata(&mcap::records::Metadata { name: "rosbag2".into(), metadata: md })?;
        self.mcap.finish()?;
        let path = self.folder.join("metadata.yaml");
        std::fs::write(&path, yaml).map_err(|source| BagError::Io { path, source })?;
        Ok(meta)
    }
}
