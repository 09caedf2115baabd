//! Reads a rosbag2 MCAP bag written by us or by `ros2 bag record`.
//!
//! The reader streams: opening a bag reads metadata.yaml and each storage file's summary
//! section (channels, schemas, chunk indexes), never the messages; [`BagReader::stream`]
//! then reads one chunk at a time per file, so a bag of any size is played or inspected in
//! memory bounded by its largest chunk (the writer's 4 MiB, `ros2 bag record`'s default
//! alike) times the number of files. A split bag (several files in `relative_file_paths`)
//! is read as one: the files' messages are merged in log-time order.
//!
//! A bag whose recording was cut off (the recorder killed, the disk full) has no
//! metadata.yaml, and its last storage file no summary section. Such a folder is read as
//! `ros2 bag reindex` would rebuild it: its `.mcap` files in name order, a file without a
//! summary record by record from its start up to where it was cut off (the chunk being
//! written then is lost), and the metadata counted from the messages themselves
//! ([`BagReader::rebuilt`] says so).

use std::fs::File;
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use mcap::sans_io::indexed_reader::{IndexedReadEvent, IndexedReader, IndexedReaderOptions};
use mcap::sans_io::message_reader::{MessageReadEvent, MessageReader};
use mcap::sans_io::summary_reader::{SummaryReadEvent, SummaryReader, SummaryReaderOptions};
use mcap::sans_io::LinearReaderOptions;

use super::error::BagError;
use super::metadata::{
    BagMetadata, FileInfo, Nanoseconds, NanosecondsSinceEpoch, TopicMetadata, TopicWithCount, ROSBAG2_VERSION,
};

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

/// One storage file of a bag: where it is, how big, and its summary section (None: the file
/// was cut off before its summary was written, and is read from its start).
struct StorageFile {
    path: PathBuf,
    size: u64,
    summary: Option<Arc<mcap::Summary>>,
}

/// An opened bag: its metadata and the summaries of its storage files.
pub struct BagReader {
    pub folder: PathBuf,
    pub metadata: BagMetadata,
    files: Vec<StorageFile>,
    /// Why the metadata was rebuilt from the storage files (no metadata.yaml), if it was.
    pub rebuilt: Option<String>,
}

impl BagReader {
    /// Opens the folder, checks metadata.yaml and every storage file's summary section; a
    /// folder without metadata.yaml but with `.mcap` files is rebuilt from them (see the
    /// module doc).
    pub fn open(folder: &Path) -> Result<Self, BagError> {
        if folder.is_dir() && !folder.join("metadata.yaml").exists() {
            return Self::rebuild(folder);
        }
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
            .map(|rel| StorageFile::open(&folder.join(rel), false))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(BagReader { folder: folder.to_path_buf(), metadata, files, rebuilt: None })
    }

    /// A folder without metadata.yaml: its `.mcap` files in name order, the metadata counted
    /// from their messages.
    fn rebuild(folder: &Path) -> Result<Self, BagError> {
        let io = |source| BagError::Io { path: folder.to_path_buf(), source };
        let mut names: Vec<String> = std::fs::read_dir(folder)
            .map_err(io)?
            .filter_map(|e| e.ok())
            .filter(|e| e.path().is_file())
            .filter_map(|e| e.file_name().into_string().ok())
            .filter(|n| n.ends_with(".mcap"))
            .collect();
        names.sort();
        if names.is_empty() {
            return Err(BagError::NotRosbag2 {
                path: folder.to_path_buf(),
                reason: "no metadata.yaml and no .mcap file".into(),
            });
        }
        let files = names.iter().map(|n| StorageFile::open(&folder.join(n), true)).collect::<Result<Vec<_>, _>>()?;
        let cut_off: Vec<&str> =
            names.iter().zip(&files).filter(|(_, f)| f.summary.is_none()).map(|(n, _)| n.as_str()).collect();
        let rebuilt = Some(if cut_off.is_empty() {
            "no metadata.yaml: rebuilt from the storage files".to_string()
        } else {
            format!("no metadata.yaml: rebuilt from the storage files, {} cut off", cut_off.join(", "))
        });
        let metadata = counted_metadata(&files, &names)?;
        Ok(BagReader { folder: folder.to_path_buf(), metadata, files, rebuilt })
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
        if let Some(why) = &self.rebuilt {
            s.push_str(&format!("Metadata:          {why}\n"));
        }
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

/// The metadata of storage files `files` named `names`, counted from their messages.
fn counted_metadata(files: &[StorageFile], names: &[String]) -> Result<BagMetadata, BagError> {
    let mut topics: Vec<TopicWithCount> = Vec::new();
    let mut infos = Vec::new();
    for (name, f) in names.iter().zip(files) {
        let (mut first, mut last, mut count) = (u64::MAX, 0_u64, 0_u64);
        let mut cursor = FileCursor::new(f)?;
        while let Some(m) = cursor.next_message().transpose()? {
            first = first.min(m.log_time_ns);
            last = last.max(m.log_time_ns);
            count += 1;
            match topics.iter_mut().find(|t| t.topic_metadata.name == m.topic) {
                Some(t) => t.message_count += 1,
                None => topics.push(TopicWithCount {
                    topic_metadata: TopicMetadata {
                        name: m.topic.clone(),
                        type_name: m.ros_type.clone(),
                        serialization_format: "cdr".into(),
                        offered_qos_profiles: serde_yaml::Value::Sequence(Vec::new()),
                        type_description_hash: String::new(),
                    },
                    message_count: 1,
                }),
            }
        }
        let first = if count == 0 { 0 } else { first };
        infos.push(FileInfo {
            path: name.clone(),
            starting_time: NanosecondsSinceEpoch { nanoseconds_since_epoch: first },
            duration: Nanoseconds { nanoseconds: last.saturating_sub(first) },
            message_count: count,
        });
    }
    let start = infos.iter().filter(|f| f.message_count > 0).map(|f| f.starting_time.nanoseconds_since_epoch).min();
    let end = infos
        .iter()
        .filter(|f| f.message_count > 0)
        .map(|f| f.starting_time.nanoseconds_since_epoch + f.duration.nanoseconds)
        .max();
    let (start, end) = (start.unwrap_or(0), end.unwrap_or(0));
    Ok(BagMetadata {
        version: ROSBAG2_VERSION,
        storage_identifier: "mcap".into(),
        duration: Nanoseconds { nanoseconds: end.saturating_sub(start) },
        starting_time: NanosecondsSinceEpoch { nanoseconds_since_epoch: start },
        message_count: infos.iter().map(|f| f.message_count).sum(),
        topics_with_message_count: topics,
        compression_format: String::new(),
        compression_mode: String::new(),
        relative_file_paths: names.to_vec(),
        files: infos,
        custom_data: None,
        ros_distro: String::new(),
    })
}

impl StorageFile {
    /// Reads the file's footer and summary section; a file without one (a recording that
    /// was cut off) is damaged, unless `cut_off_allowed` (it is then read from its start).
    fn open(path: &Path, cut_off_allowed: bool) -> Result<Self, BagError> {
        let damaged = |reason: String| BagError::Damaged { path: path.to_path_buf(), reason };
        let io = |source| BagError::Io { path: path.to_path_buf(), source };
        let mut file = File::open(path).map_err(io)?;
        let size = file.metadata().map_err(io)?.len();
        let mut reader = SummaryReader::new_with_options(
            SummaryReaderOptions::default().with_file_size(size).with_record_length_limit(RECORD_LENGTH_LIMIT),
        );
        while let Some(event) = reader.next_event() {
            let event = match event {
                Ok(event) => event,
                Err(_) if cut_off_allowed => return Ok(StorageFile { path: path.to_path_buf(), size, summary: None }),
                Err(e) => return Err(damaged(e.to_string())),
            };
            match event {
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
        let Some(summary) = reader.finish() else {
            if cut_off_allowed {
                return Ok(StorageFile { path: path.to_path_buf(), size, summary: None });
            }
            return Err(damaged("no summary section (not finished?)".into()));
        };
        if summary.chunk_indexes.is_empty() && summary.stats.as_ref().is_some_and(|s| s.message_count > 0) {
            return Err(damaged("messages outside chunks (an unchunked MCAP file is not read)".into()));
        }
        Ok(StorageFile { path: path.to_path_buf(), size, summary: Some(Arc::new(summary)) })
    }
}

/// Reads one storage file's messages: by its chunk indexes in log-time order, or, a file cut
/// off before its summary, in file order from its start.
enum FileCursor {
    Indexed(IndexedCursor),
    CutOff(CutOffCursor),
}

impl FileCursor {
    fn new(f: &StorageFile) -> Result<Self, BagError> {
        let file = File::open(&f.path).map_err(|source| BagError::Io { path: f.path.clone(), source })?;
        let Some(summary) = &f.summary else {
            let options = LinearReaderOptions::default().with_record_length_limit(RECORD_LENGTH_LIMIT);
            return Ok(FileCursor::CutOff(CutOffCursor { file, reader: MessageReader::new_with_options(options) }));
        };
        let reader = IndexedReader::new_with_options(
            summary,
            IndexedReaderOptions::new().with_record_length_limit(RECORD_LENGTH_LIMIT),
        )
        .map_err(|e| BagError::Damaged { path: f.path.clone(), reason: e.to_string() })?;
        Ok(FileCursor::Indexed(IndexedCursor {
            path: f.path.clone(),
            file,
            size: f.size,
            summary: summary.clone(),
            reader,
            chunk: Vec::new(),
        }))
    }

    fn next_message(&mut self) -> Option<Result<BagMessage, BagError>> {
        match self {
            FileCursor::Indexed(c) => c.next_message(),
            FileCursor::CutOff(c) => c.next_message().map(Ok),
        }
    }
}

/// A cut-off file read record by record: its messages up to the first record it cannot read
/// (where the recording stopped), then nothing.
struct CutOffCursor {
    file: File,
    reader: MessageReader,
}

impl CutOffCursor {
    fn next_message(&mut self) -> Option<BagMessage> {
        loop {
            match self.reader.next_event()? {
                Ok(MessageReadEvent::ReadRequest(n)) => {
                    let read = self.file.read(self.reader.insert(n)).unwrap_or(0);
                    self.reader.notify_read(read);
                }
                Ok(MessageReadEvent::Message(m)) => {
                    return Some(BagMessage {
                        topic: m.channel.topic.clone(),
                        ros_type: m.channel.schema.as_ref().map(|s| s.name.clone()).unwrap_or_default(),
                        log_time_ns: m.log_time,
                        data: m.data.into_owned(),
                    });
                }
                // the end of what was written
                Err(_) => return None,
            }
        }
    }
}

/// An indexed file read one chunk at a time, in log-time order.
struct IndexedCursor {
    path: PathBuf,
    file: File,
    size: u64,
    summary: Arc<mcap::Summary>,
    reader: IndexedReader,
    chunk: Vec<u8>,
}

impl IndexedCursor {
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
