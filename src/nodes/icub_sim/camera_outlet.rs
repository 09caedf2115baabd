//! The camera topics (`image_raw`, `camera_info`, and through the [`Compressor`]
//! `image_raw/compressed`), published off the simulator's step thread.
//!
//! A raw 320×240 image leaves RustDDS as ~900 datagrams of 256 bytes, each a system call:
//! publishing one costs the step thread more than casting it. The step thread hands each
//! frame to one publishing thread through a channel of [`QUEUE`] frames and steps on; when
//! the channel is full it waits (every frame is published, in order: a simulator running
//! as fast as it can is then held to the pace its images leave at, as it was when it
//! published them itself).

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;

use crossbeam_channel::{bounded, Sender};
use ros2_client::Publisher;

use super::compressor::Compressor;
use crate::msgs::sensor_msgs::{CameraInfo, Image};
use crate::types::{Side, Stereo};

/// Frames on their way to the publishing thread, both eyes together.
const QUEUE: usize = 4;

/// One eye's frame: the image and its camera info.
pub struct CameraFrame {
    pub eye: Side,
    pub image: Image,
    pub info: CameraInfo,
}

/// The publishing thread and the way to it.
pub struct CameraOutlet {
    frames: Option<Sender<CameraFrame>>,
    worker: Option<JoinHandle<()>>,
    published: Arc<AtomicU64>,
}

impl CameraOutlet {
    /// Starts the publishing thread; `compressor`, if any, gets every frame too.
    pub fn start(
        images: Stereo<Publisher<Image>>,
        infos: Stereo<Publisher<CameraInfo>>,
        compressor: Option<Compressor>,
    ) -> std::io::Result<Self> {
        let (tx, rx) = bounded::<CameraFrame>(QUEUE);
        let published = Arc::new(AtomicU64::new(0));
        let count = Arc::clone(&published);
        let worker = std::thread::Builder::new().name("camera outlet".into()).spawn(move || {
            for CameraFrame { eye, image, info } in rx {
                if let Some(c) = &compressor {
                    c.submit(eye, &image);
                }
                if images[eye].publish(image).is_ok() {
                    count.fetch_add(1, Ordering::Relaxed);
                }
                let _ = infos[eye].publish(info);
            }
            if let Some(c) = compressor {
                let n = c.counts();
                let load = |a: &AtomicU64| a.load(Ordering::Relaxed);
                tracing::info!(
                    "compressed images: {} published, {} dropped (encoder behind), {} failed",
                    load(&n.published),
                    load(&n.dropped),
                    load(&n.failed)
                );
            }
        })?;
        Ok(Self { frames: Some(tx), worker: Some(worker), published })
    }

    /// Hands `frame` to the publishing thread, waiting while [`QUEUE`] frames are ahead of it.
    pub fn submit(&self, frame: CameraFrame) {
        if let Some(tx) = &self.frames {
            let _ = tx.send(frame);
        }
    }

    /// Publishes what is queued, ends the thread, and returns the raw images published.
    pub fn finish(mut self) -> u64 {
        self.close();
        self.published.load(Ordering::Relaxed)
    }

    fn close(&mut self) {
        self.frames = None;
        if let Some(w) = self.worker.take() {
            let _ = w.join();
        }
    }
}

impl Drop for CameraOutlet {
    /// Publishes what is queued (and lets the encoder finish), then ends the thread.
    fn drop(&mut self) {
        self.close();
    }
}
