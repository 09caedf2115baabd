//! Camera images by ray casting MuJoCo's geoms on the CPU, no OpenGL needed.
//!
//! Each pixel casts one ray through its centre against the geoms' primitives (exact
//! shapes, [`super::primitive_raycast`]), each geom tested only over the pixels its
//! bounding sphere and its enclosing box can both cover, the frame cut into bands of rows
//! cast on every core; the nearest hit's colour is shaded by the surface normal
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
use rayon::prelude::*;

use super::primitive_raycast::{
    box_screen_bound, half_extents, intersect, screen_bound, BOX, CAPSULE, CYLINDER, ELLIPSOID, PLANE, SPHERE,
};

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
    /// The geoms of the current frame that can show, with their screen bounds.
    visible: Vec<GeomView>,
    bounds: Bounds,
}

/// Which pixels each geom's rays are cast over.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bounds {
    /// Those its bounding sphere and its enclosing box can both cover.
    Tight,
    /// Every pixel (the reference the tight bounds are checked against).
    WholeImage,
}

/// The corners of the unit box, as signs.
const CORNERS: [[f64; 3]; 8] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [-1.0, 1.0, 1.0],
    [1.0, 1.0, 1.0],
];

/// A geom as one frame sees it: the pixel rectangle it can cover ([`Bounds`]) and the
/// camera in its frame.
#[derive(Debug, Clone, Copy)]
struct GeomView {
    id: usize,
    ty: i32,
    /// `[u0, u1, v0, v1]`, half-open.
    rect: [usize; 4],
    /// Geom frame → world, and back.
    rot: Matrix3<f64>,
    rot_t: Matrix3<f64>,
    /// The camera's position in the geom's frame.
    origin: Vector3<f64>,
    size: [f64; 3],
}

/// Rows of pixels one worker casts at a time (the frame is cut into bands of this many rows,
/// shared out over the cores by rayon).
const BAND_ROWS: usize = 16;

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
            visible: Vec::new(),
            bounds: Bounds::Tight,
        }
    }

    /// Casts each geom's rays over the pixels `bounds` gives (the default: [`Bounds::Tight`]).
    pub fn set_bounds(&mut self, bounds: Bounds) {
        self.bounds = bounds;
    }

    /// Casts the rays of camera `cam_id` against the visible geoms (each only over the
    /// pixels its bounding sphere and its enclosing box can cover, see [`screen_bound`] and
    /// [`box_screen_bound`]) and returns rgb8. The frame is cast in bands of rows on every
    /// core.
    pub fn render<M: ModelType>(&mut self, data: &MjData<M>, cam_id: usize) -> &[u8] {
        let model = data.model();
        let k = self.intrinsics;
        let (w, h) = (k.width as usize, k.height as usize);
        let cam_pos = Vector3::from(data.cam_xpos()[cam_id]);
        let rc = row_major(&data.cam_xmat()[cam_id]);
        let (types, sizes, rbound, groups, rgba) =
            (model.geom_type(), model.geom_size(), model.geom_rbound(), model.geom_group(), model.geom_rgba());
        let (gpos, gmat) = (data.geom_xpos(), data.geom_xmat());
        self.visible.clear();
        for g in 0..types.len() {
            let ty = types[g] as i32;
            let shown =
                usize::try_from(groups[g]).ok().and_then(|grp| self.geom_mask.get(grp)).is_some_and(|m| *m != 0);
            if !shown || rgba[g][3] <= 0.0 || !matches!(ty, PLANE | SPHERE | CAPSULE | ELLIPSOID | CYLINDER | BOX) {
                continue;
            }
            let gp = Vector3::from(gpos[g]);
            let rot = row_major(&gmat[g]);
            let rect = match (self.bounds, half_extents(ty, &sizes[g])) {
                (Bounds::WholeImage, _) | (_, None) => Some([0, w, 0, h]),
                (Bounds::Tight, Some(e)) => {
                    // optical frame: x right, y down, z forward
                    let optical = |p: Vector3<f64>| {
                        let c = rc.transpose() * (p - cam_pos);
                        Vector3::new(c.x, -c.y, -c.z)
                    };
                    let sphere = screen_bound(&optical(gp), rbound[g], k.fx, k.fy, k.cx, k.cy, w, h);
                    let corners =
                        CORNERS.map(|s| optical(gp + rot * Vector3::new(s[0] * e[0], s[1] * e[1], s[2] * e[2])));
                    match (sphere, box_screen_bound(&corners, k.fx, k.fy, k.cx, k.cy, w, h)) {
                        (Some(a), Some(b)) => Some([a[0].max(b[0]), a[1].min(b[1]), a[2].max(b[2]), a[3].min(b[3])]),
                        (a, _) => a,
                    }
                }
            };
            let Some(rect) = rect.filter(|r| r[0] < r[1] && r[2] < r[3]) else { continue };
            let rot_t = rot.transpose();
            self.visible.push(GeomView { id: g, ty, rect, rot, rot_t, origin: rot_t * (cam_pos - gp), size: sizes[g] });
        }
        let visible = &self.visible;
        let rays_camera = &self.rays_camera;
        let band = BAND_ROWS * w;
        self.rays_world
            .par_chunks_mut(band)
            .zip(self.depth.par_chunks_mut(band))
            .zip(self.hit.par_chunks_mut(band))
            .zip(self.normals.par_chunks_mut(band))
            .zip(self.rgb.par_chunks_mut(3 * band))
            .enumerate()
            .for_each(|(b, ((((rays, depth), hit), normals), rgb))| {
                let first = b * band;
                for (i, ray) in rays.iter_mut().enumerate() {
                    *ray = rc * rays_camera[first + i];
                }
                depth.fill(f64::INFINITY);
                hit.fill(-1);
                let (row0, row1) = (b * BAND_ROWS, b * BAND_ROWS + rays.len() / w);
                for geom in visible {
                    let [u0, u1, v0, v1] = geom.rect;
                    for v in v0.max(row0)..v1.min(row1) {
                        for u in u0..u1 {
                            let i = (v - row0) * w + u;
                            let d = geom.rot_t * rays[i];
                            if let Some((t, n)) = intersect(geom.ty, &geom.size, &geom.origin, &d) {
                                if t < depth[i] {
                                    depth[i] = t;
                                    hit[i] = geom.id as i32;
                                    normals[i] = geom.rot * n;
                                }
                            }
                        }
                    }
                }
                shade(hit, normals, rays, rgba, rgb);
            });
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

/// rgb8 of a band of pixels from the geom each hit (−1: background), its world normal and
/// its ray: the geom's colour shaded by a fixed key light (Lambert) and a head light.
fn shade(hit: &[i32], normals: &[Vector3<f64>], rays: &[Vector3<f64>], rgba: &[[f32; 4]], rgb: &mut [u8]) {
    let light = Vector3::new(0.5f64, -0.2, 1.0).normalize();
    for (i, px) in rgb.chunks_exact_mut(3).enumerate() {
        let colour = match usize::try_from(hit[i]) {
            Err(_) => BACKGROUND,
            Ok(g) => {
                let c = rgba[g];
                let n = normals[i];
                let lambert = n.dot(&light).max(0.0);
                let head = n.dot(&rays[i]).abs();
                let s = 0.3 + 0.4 * lambert + 0.3 * head;
                [c[0] as f64 * s, c[1] as f64 * s, c[2] as f64 * s]
            }
        };
        for (out, ch) in px.iter_mut().zip(colour) {
            // rounds half up, as `round` does for these non-negative values (no libm call)
            *out = (ch.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
        }
    }
}

/// A MuJoCo row-major 3×3 matrix.
#[inline]
fn row_major(m: &[f64; 9]) -> Matrix3<f64> {
    Matrix3::new(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8])
}
