//! Reads a rosbag2 MCAP bag written by us or by `ros2 bag record`.

use std::path::{Path, PathBuf};

use super::error::BagError;
use super::metadata::BagMetadata;

/// One recorded message.
#[derive(Debug, Clone, PartialEq)]
pub struct BagMessage {
    pub topic: String,
    pub ros_type: String,
    pub log_time_ns: u64,
    /// CDR with its 4-byte encapsulation header.
    pub data: Vec<u8>,
}

/// An opened bag: its metadata and the bytes of its MCAP file.
pub struct BagReader {
    pub folder: PathBuf,
    pub metadata: BagMetadata,
    mcap_path: PathBuf,
    bytes: Vec<u8>,
}

impl BagReader {
    /// Opens the folder, checks metadata.yaml and the MCAP file's structure.
    pub fn open(folder: &Path) -> Result<Self, BagError> {
        let metadata = BagMetadata::load(folder)?;
        let rel = metadata.relative_file_paths.first().ok_or_else(|| BagError::NotRosbag2 {
            path: folder.to_path_buf(),
            reason: "metadata.yaml lists no storage file".into(),
        })?;
        let mcap_path = folder.join(rel);
        let bytes = std::fs::read(&mcap_path).map_err(|source| BagError::Io { path: mcap_path.clone(), source })?;
        // A finished file has a summary; a truncated one does not.
        match mcap::Summary::read(&bytes) {
            Ok(Some(_)) => {}
            Ok(None) => {
                return Err(BagError::Damaged { path: mcap_path, reason: "no summary section (not finished?)".into() })
            }
            Err(e) => return Err(BagError::Damaged { path: mcap_path, reason: e.to_string() }),
        }
        Ok(BagReader { folder: folder.to_path_buf(), metadata, mcap_path, bytes })
    }

    /// All messages in log-time order.
    pub fn messages(&self) -> Result<Vec<BagMessage>, BagError> {
        let stream = mcap::MessageStream::new(&self.bytes)
            .map_err(|e| BagError::Damaged { path: self.mcap_path.clone(), reason: e.to_string() })?;
        let mut out = Vec::new();
        for m in stream {
            let m = m.map_err(|e| BagError::Damaged { path: self.mcap_path.clone(), reason: e.to_string() })?;
            out.push(BagMessage {
                topic: m.channel.topic.clone(),
                ros_type: m.channel.schema.as_ref().map(|s| s.name.clone()).unwrap_or_default(),
                log_time_ns: m.log_time,
                data: m.data.into_owned(),
            });
        }
        out.sort_by_key(|m| m.log_time_ns);
        Ok(out)
    }

    /// A human summary like `ros2 bag info`.
    pub fn info(&self) -> String {
        let m = &self.metadata;
        let mut s = String::new();
        s.push_str(&format!("Files:             {}\n", m.relative_file_paths.join(", ")));
        s.push_str(&format!("Bag size:          {} B\n", self.bytes.len()));
        s.push_str(&format!("Storage id:        {}\n", m.storage_identifier));
        s.push_str(&format!("ROS distro:        {}\n", m.ros_distro));
        s.push_str(&format!("Duration:          {:.3} s\n", m.duration.nanoseconds as f64 * 1e-9));
        s.push_str(&format!("Start:             {} ns\n", m.starting_time.nanoseconds_since_epoch));
        s.push_str(&format!("Messages:          {}\n", m.message_count));
        s.push_str("Topic information:\n");
        for t in &m.topics_with_message_count {
            let rate = if m.duration.nanoseconds > 0 {
                t.message_count as f64 / (m.duration.nanoseconds as f64 * 1e-9)
            } else {
                0.0
            };
            s.push_str(&format!(
                "  {} | {} | {} msgs | {:.1} Hz | {}\n",
                t.topic_metadata.name,
                t.topic_metadata.type_name,
                t.message_count,
                rate,
                t.topic_metadata.serialization_format
            ));
        }
        s
    }
}
