//! The `image_raw/compressed` topics, encoded off the simulator's step thread.
//!
//! The step thread hands each camera frame to one encoder thread through a channel of
//! sixteen frames (eight per eye, 0.27 s at 30 Hz: a JPEG takes ~3.5 ms, and a machine
//! busy with other nodes delays the encoder in bursts); a frame that finds the channel full
//! is dropped (and counted) rather than holding the simulation back. The encoder publishes each PNG (or JPEG)
//! ([`crate::ros::compressed_image`]) with the raw image's header.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;

use crossbeam_channel::{bounded, Sender, TrySendError};
use ros2_client::Publisher;

use crate::msgs::sensor_msgs::{CompressedImage, Image};
use crate::ros::compressed_image::{compress, Codec};
use crate::types::{Side, Stereo};

/// Frames waiting for the encoder, both eyes together.
const QUEUE: usize = 16;

/// Frames dropped and failed, for the log.
#[derive(Debug, Default)]
pub struct CompressorCounts {
    pub dropped: AtomicU64,
    pub failed: AtomicU64,
    pub published: AtomicU64,
}

/// The encoder thread and the way to it.
pub struct Compressor {
    frames: Option<Sender<(Side, Image)>>,
    worker: Option<JoinHandle<()>>,
    counts: Arc<CompressorCounts>,
}

impl Compressor {
    /// Starts the encoder thread compressing with `codec` and publishing on `publishers`.
    pub fn start(publishers: Stereo<Publisher<CompressedImage>>, codec: Codec) -> std::io::Result<Self> {
        let (tx, rx) = bounded::<(Side, Image)>(QUEUE);
        let counts = Arc::new(CompressorCounts::default());
        let c = Arc::clone(&counts);
        let worker = std::thread::Builder::new().name("image encoder".into()).spawn(move || {
            for (eye, image) in rx {
                match compress(&image, codec) {
                    Ok(msg) => {
                        if publishers[eye].publish(msg).is_ok() {
                            c.published.fetch_add(1, Ordering::Relaxed);
                        }
                    }
                    Err(e) => {
                        if c.failed.fetch_add(1, Ordering::Relaxed) == 0 {
                            tracing::warn!("compressed {eye} image not published: {e} (further failures counted)");
                        }
                    }
                }
            }
        })?;
        Ok(Self { frames: Some(tx), worker: Some(worker), counts })
    }

    /// Queues `image` of `eye` for encoding; drops it if the encoder is [`QUEUE`] frames behind.
    pub fn submit(&self, eye: Side, image: &Image) {
        if let Some(tx) = &self.frames {
            if let Err(TrySendError::Full(_)) = tx.try_send((eye, image.clone())) {
                self.counts.dropped.fetch_add(1, Ordering::Relaxed);
            }
        }
    }

    pub fn counts(&self) -> &CompressorCounts {
        &self.counts
    }
}

impl Drop for Compressor {
    /// Encodes what is queued, then ends the thread.
    fn drop(&mut self) {
        self.frames = None;
        if let Some(w) = self.worker.take() {
            let _ = w.join();
        }
    }
}
