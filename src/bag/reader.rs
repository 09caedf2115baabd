//! Reads a rosbag2 MCAP bag written by us or by `ros2 bag record`.
//!
//! The reader streams: opening a bag reads metadata.yaml and each storage file's summary
//! section (channels, schemas, chunk indexes), never the messages; [`BagReader::stream`]
//! then reads one chunk at a time per file, so a bag of any size is played or inspected in
//! memory bounded by its largest chunk (the writer's 4 MiB, `ros2 bag record`'s default
//! alike) times the number of files. A split bag (several files in `relative_file_paths`)
//! is read as one: the files' messages are merged in log-time order.

use std::fs::File;
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use mcap::sans_io::indexed_reader::{IndexedReadEvent, IndexedReader, IndexedReaderOptions};
use mcap::sans_io::summary_reader::{SummaryReadEvent, SummaryReader, SummaryReaderOptions};

use super::error::BagError;
use super::metadata::BagMetadata;

/// The longest record (chunk) a bag may hold: a damaged index cannot make the reader
/// allocate more than this.
const RECORD_LENGTH_LIMIT: usize = 1 << 30;

/// One recorded message.
#[derive(Debug, Clone, PartialEq)]
pub struct BagMessage {
    pub topic: String,
    pub ros_type: String,
    pub log_time_ns: u64,
    /// CDR with its 4-byte encapsulation header.
    pub data: Vec<u8>,
}

impl BagMessage {
    /// The message as type `M`, or `None` when its bytes are not one (a damaged or
    /// mistyped message is skipped, as a node's inbox skips what it cannot decode).
    pub fn decode<M: serde::de::DeserializeOwned>(&self) -> Option<M> {
        crate::ros::raw::from_raw(&crate::ros::raw::RawCdr(self.data.clone())).ok()
    }
}

/// One storage file of a bag: where it is, how big, and its summary section.
struct StorageFile {
    path: PathBuf,
    size: u64,
    summary: Arc<mcap::Summary>,
}

/// An opened bag: its metadata and the summaries of its storage files.
pub struct BagReader {
    pub folder: PathBuf,
    pub metadata: BagMetadata,
    files: Vec<StorageFile>,
}

impl BagReader {
    /// Opens the folder, checks metadata.yaml and every storage file's summary section.
    pub fn open(folder: &Path) -> Result<Self, BagError> {
        let metadata = BagMetadata::load(folder)?;
        if metadata.relative_file_paths.is_empty() {
            return Err(BagError::NotRosbag2 {
                path: folder.to_path_buf(),
                reason: "metadata.yaml lists no storage file".into(),
            });
        }
        let files = metadata
            .relative_file_paths
            .iter()
            .map(|rel| StorageFile::open(&folder.join(rel)))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(BagReader { folder: folder.to_path_buf(), metadata, files })
    }

    /// The bag's messages in log-time order, read as they are asked for.
    pub fn stream(&self) -> Result<BagStream, BagError> {
        let mut cursors = Vec::with_capacity(self.files.len());
        for f in &self.files {
            let mut cursor = FileCursor::new(f)?;
            let head = cursor.next_message().transpose()?;
            cursors.push((cursor, head));
        }
        Ok(BagStream { cursors })
    }

    /// All messages in log-time order, collected: for bags that fit in memory (a test's, a
    /// demo run's). Use [`Self::stream`] for anything recorded for minutes.
    pub fn messages(&self) -> Result<Vec<BagMessage>, BagError> {
        self.stream()?.collect()
    }

    /// The storage files' total size in bytes.
    pub fn size_bytes(&self) -> u64 {
        self.files.iter().map(|f| f.size).sum()
    }

    /// A human summary like `ros2 bag info`.
    pub fn info(&self) -> String {
        let m = &self.metadata;
        let mut s = String::new();
        s.push_str(&format!("Files:             {}\n", m.relative_file_paths.join(", ")));
        s.push_str(&format!("Bag size:          {} B\n", self.size_bytes()));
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

impl StorageFile {
    /// Reads the file's footer and summary section; a file without one (a recording that
    /// was cut off) is damaged.
    fn open(path: &Path) -> Result<Self, BagError> {
        let damaged = |reason: String| BagError::Damaged { path: path.to_path_buf(), reason };
        let io = |source| BagError::Io { path: path.to_path_buf(), source };
        let mut file = File::open(path).map_err(io)?;
        let size = file.metadata().map_err(io)?.len();
        let mut reader = SummaryReader::new_with_options(
            SummaryReaderOptions::default().with_file_size(size).with_record_length_limit(RECORD_LENGTH_LIMIT),
        );
        while let Some(event) = reader.next_event() {
            match event.map_err(|e| damaged(e.to_string()))? {
                SummaryReadEvent::ReadRequest(n) => {
                    let read = file.read(reader.insert(n)).map_err(io)?;
                    reader.notify_read(read);
                }
                SummaryReadEvent::SeekRequest(to) => {
                    let at = file.seek(to).map_err(io)?;
                    reader.notify_seeked(at);
                }
            }
        }
        let summary = reader.finish().ok_or_else(|| damaged("no summary section (not finished?)".into()))?;
        if summary.chunk_indexes.is_empty() && summary.stats.as_ref().is_some_and(|s| s.message_count > 0) {
            return Err(damaged("messages outside chunks (an unchunked MCAP file is not read)".into()));
        }
        Ok(StorageFile { path: path.to_path_buf(), size, summary: Arc::new(summary) })
    }
}

/// Reads one storage file's messages in log-time order, one chunk at a time.
struct FileCursor {
    path: PathBuf,
    file: File,
    size: u64,
    summary: Arc<mcap::Summary>,
    reader: IndexedReader,
    chunk: Vec<u8>,
}

impl FileCursor {
    fn new(f: &StorageFile) -> Result<Self, BagError> {
        let file = File::open(&f.path).map_err(|source| BagError::Io { path: f.path.clone(), source })?;
        let reader = IndexedReader::new_with_options(
            &f.summary,
            IndexedReaderOptions::new().with_record_length_limit(RECORD_LENGTH_LIMIT),
        )
        .map_err(|e| BagError::Damaged { path: f.path.clone(), reason: e.to_string() })?;
        Ok(FileCursor {
            path: f.path.clone(),
            file,
            size: f.size,
            summary: f.summary.clone(),
            reader,
            chunk: Vec::new(),
        })
    }

    fn damaged(&self, reason: impl Into<String>) -> BagError {
        BagError::Damaged { path: self.path.clone(), reason: reason.into() }
    }

    fn next_message(&mut self) -> Option<Result<BagMessage, BagError>> {
        loop {
            let event = match self.reader.next_event()? {
                Ok(event) => event,
                Err(e) => {
                    let reason = e.to_string();
                    return Some(Err(self.damaged(reason)));
                }
            };
            match event {
                IndexedReadEvent::ReadChunkRequest { offset, length } => {
                    if offset.saturating_add(length as u64) > self.size {
                        return Some(Err(self.damaged(format!(
                            "a chunk index points past the end of the file ({length} B at {offset})"
                        ))));
                    }
                    self.chunk.resize(length, 0);
                    let read =
                        self.file.seek(SeekFrom::Start(offset)).and_then(|_| self.file.read_exact(&mut self.chunk));
                    if let Err(source) = read {
                        return Some(Err(BagError::Io { path: self.path.clone(), source }));
                    }
                    if let Err(e) = self.reader.insert_chunk_record_data(offset, &self.chunk) {
                        let reason = e.to_string();
                        return Some(Err(self.damaged(reason)));
                    }
                }
                IndexedReadEvent::Message { header, data } => {
                    let data = data.to_vec();
                    let Some(channel) = self.summary.channels.get(&header.channel_id) else {
                        return Some(Err(self.damaged(format!("a message on unknown channel {}", header.channel_id))));
                    };
                    return Some(Ok(BagMessage {
                        topic: channel.topic.clone(),
                        ros_type: channel.schema.as_ref().map(|s| s.name.clone()).unwrap_or_default(),
                        log_time_ns: header.log_time,
                        data,
                    }));
                }
            }
        }
    }
}

/// A bag's messages in log-time order across all its files (see [`BagReader::stream`]).
pub struct BagStream {
    /// Each file's cursor and its next message, not yet yielded.
    cursors: Vec<(FileCursor, Option<BagMessage>)>,
}

impl Iterator for BagStream {
    type Item = Result<BagMessage, BagError>;

    fn next(&mut self) -> Option<Self::Item> {
        // The file whose next message is earliest; the earlier file on a tie.
        let (i, _) = self
            .cursors
            .iter()
            .enumerate()
            .filter_map(|(i, (_, head))| head.as_ref().map(|m| (i, m.log_time_ns)))
            .min_by_key(|&(i, t)| (t, i))?;
        let (cursor, head) = &mut self.cursors[i];
        let refill = match cursor.next_message().transpose() {
            Ok(next) => next,
            Err(e) => {
                *head = None;
                return Some(Err(e));
            }
        };
        std::mem::replace(head, refill).map(Ok)
    }
}
