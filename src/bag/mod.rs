//! rosbag2 bags in MCAP storage: a folder with `metadata.yaml` and one `.mcap` file
//! whose schemas are the ROS 2 message definitions (`ros2msg`), so that `ros2 bag`,
//! Foxglove, `rosbags` and `mcap` read them without our code; a bag of the running suite read
//! as an eye–arm–hand demonstration ([`demonstration`]).

pub mod demonstration;
pub mod error;
pub mod metadata;
pub mod play;
pub mod reader;
pub mod record;
pub mod writer;

pub use error::BagError;
pub use metadata::BagMetadata;
pub use reader::{BagMessage, BagReader, BagStream};
pub use writer::{BagWriter, ChunkCompression};
