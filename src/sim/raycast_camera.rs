//! Camera images by ray casting MuJoCo's geoms on the CPU, no OpenGL needed.
//!
//! Each pixel casts one ray through its centre against the geoms' primitives (exact
//! shapes, [`super::primitive_raycast`]), each geom tested only over the pixels its
//! bounding sphere can cover; the nearest hit's colour is shaded by the surface normal
//! (Lambert from a fixed key light plus a head-light term), so colours stay saturated for
//! colour segmentation while shapes read as 3-D. Agrees with MuJoCo's own `mj_multiRay`
//! pixel for pixel (tests/sim_core.rs) at a fraction of its cost with this scene's 82
//! geoms (`cargo bench --bench sim`); OSMesa OpenGL took ~40 ms a frame here.
//!
//! Pinhole model (ROS `CameraInfo` convention, pixel centres at integer coordinates):
//! `u = fx·x/z + cx`, `v = fy·y/z + cy` in the optical frame (z forward, x right,
//! y down), with `fy = (H/2) / tan(fovy/2)`, `fx = fy`, `cx = (W−1)/2`, `cy = (H−1)/2`.

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_model::traits::ModelType;
use nalgebra::{Matrix3, Vector3};

use super::primitive_raycast::{intersect, screen_bound, BOX, CAPSULE, CYLINDER, ELLIPSOID, PLANE, SPHERE};

use crate::types::PinholeCamera;

/// A ray-cast camera with its buffers (no allocation per frame).
pub struct RaycastCamera {
    pub intrinsics: PinholeCamera,
    /// Unit ray directions in the MuJoCo camera frame (x right, y up, looking along −z).
    rays_camera: Vec<Vector3<f64>>,
    rays_world: Vec<Vector3<f64>>,
    depth: Vec<f64>,
    hit: Vec<i32>,
    normals: Vec<Vector3<f64>>,
    geom_mask: [u8; 6],
    rgb: Vec<u8>,
}

const BACKGROUND: [f64; 3] = [0.62, 0.70, 0.80];

impl RaycastCamera {
    /// A camera that sees the geom groups flagged in `geom_mask`.
    pub fn new(intrinsics: PinholeCamera, geom_mask: [u8; 6]) -> Self {
        let (w, h) = (intrinsics.width as usize, intrinsics.height as usize);
        let mut rays_camera = Vec::with_capacity(w * h);
        for v in 0..h {
            for u in 0..w {
                let x = (u as f64 - intrinsics.cx) / intrinsics.fx;
                let y = (v as f64 - intrinsics.cy) / intrinsics.fy;
                rays_camera.push(Vector3::new(x, -y, -1.0).normalize());
            }
        }
        RaycastCamera {
            intrinsics,
            rays_world: vec![Vector3::zeros(); w * h],
            depth: vec![f64::INFINITY; w * h],
            hit: vec![-1; w * h],
            normals: vec![Vector3::zeros(); w * h],
            rays_camera,
            geom_mask,
            rgb: vec![0; w * h * 3],
        }
    }

    /// Casts the rays of camera `cam_id` against the visible geoms (each only over the
    /// pixels its bounding sphere can cover, see [`screen_bound`]) and returns rgb8.
    pub fn render<M: ModelType>(&mut self, data: &MjData<M>, cam_id: usize) -> &[u8] {
        let model = data.model();
        let k = self.intrinsics;
        let (w, h) = (k.width as usize, k.height as usize);
        let cam_pos = Vector3::from(data.cam_xpos()[cam_id]);
        let rc = row_major(&data.cam_xmat()[cam_id]);
        for (dw, dc) in self.rays_world.iter_mut().zip(&self.rays_camera) {
            *dw = rc * dc;
        }
        self.depth.fill(f64::INFINITY);
        self.hit.fill(-1);
        let (types, sizes, rbound, groups, rgba) =
            (model.geom_type(), model.geom_size(), model.geom_rbound(), model.geom_group(), model.geom_rgba());
        let (gpos, gmat) = (data.geom_xpos(), data.geom_xmat());
        for g in 0..types.len() {
            let ty = types[g] as i32;
            let visible =
                usize::try_from(groups[g]).ok().and_then(|grp| self.geom_mask.get(grp)).is_some_and(|m| *m != 0);
            if !visible || rgba[g][3] <= 0.0 || !matches!(ty, PLANE | SPHERE | CAPSULE | ELLIPSOID | CYLINDER | BOX) {
                continue;
            }
            let gp = Vector3::from(gpos[g]);
            let rect = if ty == PLANE {
                Some([0, w, 0, h])
            } else {
                let pc = rc.transpose() * (gp - cam_pos);
                screen_bound(&Vector3::new(pc.x, -pc.y, -pc.z), rbound[g], k.fx, k.fy, k.cx, k.cy, w, h)
            };
            let Some([u0, u1, v0, v1]) = rect else { continue };
            let gr = row_major(&gmat[g]);
            let grt = gr.transpose();
            let o = grt * (cam_pos - gp);
            let size = sizes[g];
            for v in v0..v1 {
                for u in u0..u1 {
                    let i = v * w + u;
                    let d = grt * self.rays_world[i];
                    if let Some((t, n)) = intersect(ty, &size, &o, &d) {
                        if t < self.depth[i] {
                            self.depth[i] = t;
                            self.hit[i] = g as i32;
                            self.normals[i] = gr * n;
                        }
                    }
                }
            }
        }
        let light = Vector3::new(0.5f64, -0.2, 1.0).normalize();
        for i in 0..w * h {
            let colour = match usize::try_from(self.hit[i]) {
                Err(_) => BACKGROUND,
                Ok(g) => {
                    let c = rgba[g];
                    let n = self.normals[i];
                    let lambert = n.dot(&light).max(0.0);
                    let head = n.dot(&self.rays_world[i]).abs();
                    let s = 0.3 + 0.4 * lambert + 0.3 * head;
                    [c[0] as f64 * s, c[1] as f64 * s, c[2] as f64 * s]
                }
            };
            for (k, ch) in colour.iter().enumerate() {
                self.rgb[3 * i + k] = (ch.clamp(0.0, 1.0) * 255.0).round() as u8;
            }
        }
        &self.rgb
    }

    /// The geom hit by each pixel's ray in the last frame (−1: none).
    pub fn geom_ids(&self) -> &[i32] {
        &self.hit
    }

    /// The share of pixels of the last frame whose geom is the one MuJoCo's own
    /// `mj_multiRay` finds for the same rays (a self-check against the reference).
    pub fn agreement_with_mujoco<M: ModelType>(&self, data: &mut MjData<M>, cam_id: usize) -> f64 {
        let pos = data.cam_xpos()[cam_id];
        let rays: Vec<[f64; 3]> = self.rays_world.iter().map(|d| [d.x, d.y, d.z]).collect();
        let Ok((geoms, _)) = data.try_multi_ray(&pos, &rays, Some(&self.geom_mask), true, None, 1e6, None) else {
            return 0.0;
        };
        let same = geoms.iter().zip(&self.hit).filter(|(m, ours)| m.map_or(-1, |g| g as i32) == **ours).count();
        same as f64 / self.hit.len().max(1) as f64
    }
}

/// A MuJoCo row-major 3×3 matrix.
#[inline]
fn row_major(m: &[f64; 9]) -> Matrix3<f64> {
    Matrix3::new(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8])
}
