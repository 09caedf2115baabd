//! `vision_segmentation`: stereo colour segmentation of the eye cameras (seed 002 §3.4): the
//! pure [`core`] (pairing by stamp, camera poses, the pipeline), what the node says while
//! pairs are silent ([`silence`]), the live colour classes ([`live_classes`]), the messages
//! ([`adapter`]) and the ROS [`shell`].

pub mod adapter;
pub mod core;
pub mod live_classes;
pub mod pairing;
pub mod params;
pub mod pose_history;
pub mod shell;
pub mod silence;
