//! The camera topics (`image_raw`, `camera_info`, and through the [`Compressor`]
//! `image_raw/compressed`), cast and published off the simulator's step thread.
//!
//! A raw 320×240 image leaves RustDDS as ~180 UDP datagrams, each a system call, and
//! casting one costs a millisecond or more: the step thread hands each eye's picture — a
//! [`CameraView`] to cast (ray-cast renderer) or a rendered frame (OpenGL) — to one outlet
//! thread through a channel of [`QUEUE`] pictures and steps on, so the physics runs while
//! the frame is cast. When the channel is full the step thread waits (every frame is
//! published, in order: a simulator running as fast as it can is then held to the pace
//! its images leave at).

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;

use crossbeam_channel::{bounded, Sender};
use ros2_client::Publisher;

use super::super::adapter;
use super::compressor::Compressor;
use crate::msgs::sensor_msgs::{CameraInfo, Image};
use crate::sim::camera_view::CameraView;
use crate::sim::raycast_camera::RaycastCamera;
use crate::types::{PinholeCamera, Side, Stereo};

/// Pictures on their way to the outlet thread, both eyes together.
const QUEUE: usize = 4;

/// One eye's picture at sim time `stamp_ns`.
pub struct CameraFrame {
    pub eye: Side,
    pub stamp_ns: i64,
    pub picture: Picture,
}

/// A frame as the step thread hands it over.
pub enum Picture {
    /// Rendered already (rgb8 of the camera's size).
    Rendered(Vec<u8>),
    /// To be cast by the outlet's ray-cast camera.
    View(CameraView),
}

/// The outlet thread and the way to it.
pub struct CameraOutlet {
    frames: Option<Sender<CameraFrame>>,
    worker: Option<JoinHandle<()>>,
    published: Arc<AtomicU64>,
}

impl CameraOutlet {
    /// Starts the outlet thread for cameras of `intrinsics`; `caster` casts the
    /// [`Picture::View`]s (without one they are dropped, once logged);
    /// `compressor`, if any, gets every frame too.
    pub fn start(
        images: Stereo<Publisher<Image>>,
        infos: Stereo<Publisher<CameraInfo>>,
        intrinsics: PinholeCamera,
        mut caster: Option<RaycastCamera>,
        compressor: Option<Compressor>,
    ) -> std::io::Result<Self> {
        let (tx, rx) = bounded::<CameraFrame>(QUEUE);
        let published = Arc::new(AtomicU64::new(0));
        let count = Arc::clone(&published);
        let worker = std::thread::Builder::new().name("camera outlet".into()).spawn(move || {
            let mut warned = false;
            for CameraFrame { eye, stamp_ns, picture } in rx {
                let rgb = match (&picture, caster.as_mut()) {
                    (Picture::Rendered(rgb), _) => rgb.as_slice(),
                    (Picture::View(view), Some(c)) => c.render_view(view),
                    (Picture::View(_), None) => {
                        if !std::mem::replace(&mut warned, true) {
                            tracing::error!("camera outlet: a view to cast and no camera to cast it; frames dropped");
                        }
                        continue;
                    }
                };
                let image = adapter::image(&intrinsics, eye, rgb, stamp_ns);
                let info = adapter::camera_info(&intrinsics, eye, stamp_ns);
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

    /// Hands `frame` to the outlet thread, waiting while [`QUEUE`] pictures are ahead of it.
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
