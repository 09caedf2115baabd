//! Camera images from MuJoCo's own ray casting (`mj_multiRay`), no OpenGL needed.
//!
//! Each pixel casts one ray through its centre; the hit geom's colour is shaded by the
//! surface normal (Lambert from a fixed key light plus a head-light term), so colours
//! stay saturated for colour segmentation while shapes read as 3-D. Measured here:
//! ~4 ms for a 320×240 image against ~40 ms for OSMesa OpenGL; see `benches/sim.rs`.
//!
//! Pinhole model (ROS `CameraInfo` convention, pixel centres at integer coordinates):
//! `u = fx·x/z + cx`, `v = fy·y/z + cy` in the optical frame (z forward, x right,
//! y down), with `fy = (H/2) / tan(fovy/2)`, `fx = fy`, `cx = (W−1)/2`, `cy = (H−1)/2`.

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_model::traits::ModelType;

use crate::msgs::sensor_msgs::{CameraInfo, Image};
use crate::msgs::std_msgs::Header;

/// Intrinsics of an ideal pinhole camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PinholeIntrinsics {
    pub width: u32,
    pub height: u32,
    pub fx: f64,
    pub fy: f64,
    pub cx: f64,
    pub cy: f64,
}

impl PinholeIntrinsics {
    /// The intrinsics of a MuJoCo camera of vertical field of view `fovy_deg`.
    pub fn from_fovy(width: u32, height: u32, fovy_deg: f64) -> Self {
        let fy = (height as f64 / 2.0) / (fovy_deg.to_radians() / 2.0).tan();
        PinholeIntrinsics { width, height, fx: fy, fy, cx: (width as f64 - 1.0) / 2.0, cy: (height as f64 - 1.0) / 2.0 }
    }

    /// `sensor_msgs/CameraInfo` of this camera (no distortion).
    pub fn camera_info(&self, header: Header) -> CameraInfo {
        CameraInfo {
            header,
            height: self.height,
            width: self.width,
            distortion_model: "plumb_bob".into(),
            d: vec![0.0; 5],
            k: [self.fx, 0.0, self.cx, 0.0, self.fy, self.cy, 0.0, 0.0, 1.0],
            r: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
            p: [self.fx, 0.0, self.cx, 0.0, 0.0, self.fy, self.cy, 0.0, 0.0, 0.0, 1.0, 0.0],
            binning_x: 0,
            binning_y: 0,
            roi: Default::default(),
        }
    }
}

/// A ray-cast camera with its buffers (no allocation of its own per frame).
pub struct RaycastCamera {
    pub intrinsics: PinholeIntrinsics,
    /// Unit ray directions in the MuJoCo camera frame (x right, y up, looking along −z).
    rays_camera: Vec<[f64; 3]>,
    rays_world: Vec<[f64; 3]>,
    normals: Vec<[f64; 3]>,
    geom_mask: [u8; 6],
    rgb: Vec<u8>,
}

const BACKGROUND: [f64; 3] = [0.62, 0.70, 0.80];

impl RaycastCamera {
    /// A camera that sees the geom groups flagged in `geom_mask`.
    pub fn new(intrinsics: PinholeIntrinsics, geom_mask: [u8; 6]) -> Self {
        let (w, h) = (intrinsics.width as usize, intrinsics.height as usize);
        let mut rays_camera = Vec::with_capacity(w * h);
        for v in 0..h {
            for u in 0..w {
                let x = (u as f64 - intrinsics.cx) / intrinsics.fx;
                let y = (v as f64 - intrinsics.cy) / intrinsics.fy;
                let n = (x * x + y * y + 1.0).sqrt();
                rays_camera.push([x / n, -y / n, -1.0 / n]);
            }
        }
        RaycastCamera {
            intrinsics,
            rays_world: vec![[0.0; 3]; w * h],
            normals: vec![[0.0; 3]; w * h],
            rays_camera,
            geom_mask,
            rgb: vec![0; w * h * 3],
        }
    }

    /// Renders camera `cam_id` of `data` into the internal rgb8 buffer and returns it.
    pub fn render<M: ModelType>(&mut self, data: &mut MjData<M>, cam_id: usize) -> &[u8] {
        let pos = data.cam_xpos()[cam_id];
        let r = data.cam_xmat()[cam_id];
        for (dw, dc) in self.rays_world.iter_mut().zip(&self.rays_camera) {
            *dw = [
                r[0] * dc[0] + r[1] * dc[1] + r[2] * dc[2],
                r[3] * dc[0] + r[4] * dc[1] + r[5] * dc[2],
                r[6] * dc[0] + r[7] * dc[1] + r[8] * dc[2],
            ];
        }
        let (geoms, _dist) = match data.try_multi_ray(
            &pos,
            &self.rays_world,
            Some(&self.geom_mask),
            true,
            None,
            10.0,
            Some(&mut self.normals),
        ) {
            Ok(x) => x,
            Err(_) => {
                self.rgb.fill(0);
                return &self.rgb;
            }
        };
        let rgba = data.model().geom_rgba();
        let light = {
            let l = [0.5f64, -0.2, 1.0];
            let n = (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]).sqrt();
            [l[0] / n, l[1] / n, l[2] / n]
        };
        for (i, g) in geoms.iter().enumerate() {
            let px = &mut self.rgb[3 * i..3 * i + 3];
            let colour = match g {
                None => BACKGROUND,
                Some(id) => {
                    let c = rgba[*id];
                    let n = self.normals[i];
                    let d = self.rays_world[i];
                    let lambert = (n[0] * light[0] + n[1] * light[1] + n[2] * light[2]).max(0.0);
                    let head = (n[0] * d[0] + n[1] * d[1] + n[2] * d[2]).abs();
                    let s = 0.3 + 0.4 * lambert + 0.3 * head;
                    [c[0] as f64 * s, c[1] as f64 * s, c[2] as f64 * s]
                }
            };
            for k in 0..3 {
                px[k] = (colour[k].clamp(0.0, 1.0) * 255.0).round() as u8;
            }
        }
        &self.rgb
    }

    /// The last rendered frame as a ROS image.
    pub fn image(&self, header: Header) -> Image {
        rgb8_image(&self.intrinsics, &self.rgb, header)
    }
}

/// An rgb8 `sensor_msgs/Image` of a camera's frame.
pub fn rgb8_image(intrinsics: &PinholeIntrinsics, rgb: &[u8], header: Header) -> Image {
    Image {
        header,
        height: intrinsics.height,
        width: intrinsics.width,
        encoding: "rgb8".into(),
        is_bigendian: 0,
        step: intrinsics.width * 3,
        data: rgb.to_vec(),
    }
}
