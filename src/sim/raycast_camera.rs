//! Camera images by ray casting MuJoCo's geoms on the CPU, no OpenGL needed.
//!
//! Each pixel casts one ray through its centre against the geoms' primitives (exact
//! shapes, [`super::primitive_raycast`]), each geom tested only over the pixels its
//! bounding sphere and its enclosing box can both cover, the frame cut into bands of rows
//! cast on every core. The geoms go nearest first, and a pixel whose hit is already nearer
//! than a geom can be (its bounding sphere's, or a plane's, least distance from the camera)
//! skips it. The loop keeps only the nearest hit's geom and distance; its normal is found
//! once per pixel afterwards. The nearest hit's colour is shaded by the surface normal
//! (Lambert from a fixed key light plus a head-light term), so colours stay saturated for
//! colour segmentation while shapes read as 3-D. Agrees with MuJoCo's own `mj_multiRay`
//! pixel for pixel (tests/sim_core.rs) at a fraction of its cost with this scene's 82
//! geoms (`cargo bench --bench sim`); OSMesa OpenGL took ~40 ms a frame here.
//!
//! Pinhole model (ROS `CameraInfo` convention, pixel centres at integer coordinates):
//! `u = fx·x/z + cx`, `v = fy·y/z + cy` in the optical frame (z forward, x right,
//! y down), with `fy = (H/2) / tan(fovy/2)`, `fx = fy`, `cx = (W−1)/2`, `cy = (H−1)/2`.
//!
//! Rays: pixel `(u, v)` casts along `r(u, v) = ((u − cx)/fx, −(v − cy)/fy, −1)` in the MuJoCo
//! camera frame (x right, y up, looking along −z), not normalised; in a geom's frame that is
//! `R·r = R₀·(u − cx)/fx + (R₁·(−(v − cy)/fy) − R₂)` with `R` = world→geom · camera→world and
//! `Rₖ` its columns, so a row costs three multiply-adds per pixel and geom. A hit at ray
//! parameter `t` lies `t·‖r(u, v)‖` from the camera.

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_model::traits::ModelType;
use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;

use super::camera_view::{row_major, CameraView, ViewGeom};
use super::primitive_raycast::{
    aabox, box_screen_bound, capsule, cylinder, ellipsoid, half_extents, normal_at, plane, screen_bound, sphere,
    Frustum, BOX, CAPSULE, CYLINDER, ELLIPSOID, PLANE, SPHERE,
};

use crate::types::PinholeCamera;

/// A ray-cast camera with its buffers (no allocation per frame).
pub struct RaycastCamera {
    pub intrinsics: PinholeCamera,
    rays: Rays,
    /// Ray parameter of each pixel's nearest hit so far (distance / ray length).
    depth: Vec<f64>,
    /// Index into `visible` of each pixel's nearest hit (−1: none), then the geom's id.
    hit: Vec<i32>,
    geom_mask: [u8; 6],
    rgb: Vec<u8>,
    /// The geoms of the current frame that can show, with their screen bounds.
    visible: Vec<GeomView>,
    bounds: Bounds,
    frustum: Frustum,
    /// The view [`Self::render`] captures into.
    view: CameraView,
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
    /// Camera frame → geom frame (`R` of the module doc).
    cam_to_geom: Matrix3<f64>,
    /// The key light's direction in the geom's frame.
    light: Vector3<f64>,
    /// Its rgb, 0–255.
    colour: [u32; 3],
    /// The camera's position in the geom's frame.
    origin: Vector3<f64>,
    size: [f64; 3],
    /// No point of the geom is nearer the camera than this [m] (0 when unknown).
    nearest: f64,
}

/// The pixels' rays `r(u, v) = (xᵤ, yᵥ, −1)` in the MuJoCo camera frame (module doc).
struct Rays {
    /// `xᵤ = (u − cx)/fx` of each column.
    columns: Vec<f64>,
    /// `yᵥ = −(v − cy)/fy` of each row.
    rows: Vec<f64>,
    /// `1/‖r(u, v)‖` of each pixel, row major.
    inverse_lengths: Vec<f64>,
}

impl Rays {
    fn new(k: &PinholeCamera) -> Self {
        let columns: Vec<f64> = (0..k.width as usize).map(|u| (u as f64 - k.cx) / k.fx).collect();
        let rows: Vec<f64> = (0..k.height as usize).map(|v| -(v as f64 - k.cy) / k.fy).collect();
        let inverse_lengths =
            rows.iter().flat_map(|y| columns.iter().map(move |x| 1.0 / (x * x + y * y + 1.0).sqrt())).collect();
        Rays { columns, rows, inverse_lengths }
    }

    /// The unit ray of every pixel, row major, in the camera frame.
    fn unit(&self) -> impl Iterator<Item = Vector3<f64>> + '_ {
        self.rows.iter().flat_map(|&y| self.columns.iter().map(move |&x| Vector3::new(x, y, -1.0).normalize()))
    }
}

/// Rows of pixels one worker casts at a time (the frame is cut into bands of this many rows,
/// shared out over the cores by rayon).
const BAND_ROWS: usize = 16;

const BACKGROUND: [f64; 3] = [0.62, 0.70, 0.80];

/// Shading factors are fixed point with this many fractional bits (`SHADE_ONE` = 1.0):
/// a channel `c·s` (`c` ≤ 255, `s` ≤ 1) is `(c·s₁₆ + ½) >> 16`, at most 255.
const SHADE_BITS: u32 = 16;
const SHADE_ONE: u32 = 1 << SHADE_BITS;

/// Unit direction towards the key light, world frame.
fn key_light() -> Vector3<f64> {
    Vector3::new(0.5, -0.2, 1.0).normalize()
}

impl RaycastCamera {
    /// A camera that sees the geom groups flagged in `geom_mask`.
    pub fn new(intrinsics: PinholeCamera, geom_mask: [u8; 6]) -> Self {
        let (w, h) = (intrinsics.width as usize, intrinsics.height as usize);
        RaycastCamera {
            intrinsics,
            rays: Rays::new(&intrinsics),
            depth: vec![f64::INFINITY; w * h],
            hit: vec![-1; w * h],
            geom_mask,
            rgb: vec![0; w * h * 3],
            visible: Vec::new(),
            bounds: Bounds::Tight,
            frustum: Frustum::new(intrinsics.fx, intrinsics.fy, intrinsics.cx, intrinsics.cy, w, h),
            view: CameraView::default(),
        }
    }

    /// A camera with the same intrinsics, geom groups and bounds, and buffers of its own.
    pub fn twin(&self) -> Self {
        let mut twin = Self::new(self.intrinsics, self.geom_mask);
        twin.bounds = self.bounds;
        twin
    }

    /// Casts each geom's rays over the pixels `bounds` gives (the default: [`Bounds::Tight`]).
    pub fn set_bounds(&mut self, bounds: Bounds) {
        self.bounds = bounds;
    }

    /// Casts the rays of camera `cam_id` in `data`'s present state: [`Self::render_view`] of
    /// its [`CameraView`].
    pub fn render<M: ModelType>(&mut self, data: &MjData<M>, cam_id: usize) -> &[u8] {
        let mut view = std::mem::take(&mut self.view);
        view.recapture(data, cam_id);
        self.render_view(&view);
        self.view = view;
        &self.rgb
    }

    /// Casts the rays of a view against its geoms of the groups this camera sees (each only
    /// over the pixels its bounding sphere and its enclosing box can cover, see
    /// [`screen_bound`] and [`box_screen_bound`]) and returns rgb8. The frame is cast in
    /// bands of rows on every core.
    pub fn render_view(&mut self, view: &CameraView) -> &[u8] {
        let k = self.intrinsics;
        let (w, h) = (k.width as usize, k.height as usize);
        let (cam_pos, rc) = (view.position, view.rotation);
        self.visible.clear();
        for geom in &view.geoms {
            let ViewGeom { id: g, ty, size, rbound, group, rgba, position: gp, rotation: rot } = *geom;
            let shown = usize::try_from(group).ok().and_then(|grp| self.geom_mask.get(grp)).is_some_and(|m| *m != 0);
            if !shown {
                continue;
            }
            let rot_t = rot.transpose();
            // the camera in the geom's frame
            let origin = rot_t * (cam_pos - gp);
            let rect = match (self.bounds, half_extents(ty, &size)) {
                (Bounds::WholeImage, _) | (_, None) => Some([0, w, 0, h]),
                (Bounds::Tight, Some(e)) => {
                    // optical frame: x right, y down, z forward
                    let optical = |p: Vector3<f64>| {
                        let c = rc.transpose() * (p - cam_pos);
                        Vector3::new(c.x, -c.y, -c.z)
                    };
                    let centre = optical(gp);
                    let corners =
                        CORNERS.map(|s| optical(gp + rot * Vector3::new(s[0] * e[0], s[1] * e[1], s[2] * e[2])));
                    let camera_in_box = ty == BOX && (0..3).all(|a| origin[a].abs() < e[a]);
                    // no ray reaches a geom beside or behind the pyramid of rays, and a ray
                    // starting inside a box enters none of its faces
                    if camera_in_box
                        || self.frustum.excludes_sphere(&centre, rbound)
                        || self.frustum.excludes_points(&corners)
                    {
                        continue;
                    }
                    let sphere = screen_bound(&centre, rbound, k.fx, k.fy, k.cx, k.cy, w, h);
                    match (sphere, box_screen_bound(&corners, k.fx, k.fy, k.cx, k.cy, w, h)) {
                        (Some(a), Some(b)) => Some([a[0].max(b[0]), a[1].min(b[1]), a[2].max(b[2]), a[3].min(b[3])]),
                        (a, _) => a,
                    }
                }
            };
            let Some(rect) = rect.filter(|r| r[0] < r[1] && r[2] < r[3]) else { continue };
            let nearest = if ty == PLANE { origin.z } else { origin.norm() - rbound };
            self.visible.push(GeomView {
                id: g,
                ty,
                rect,
                cam_to_geom: rot_t * rc,
                light: rot_t * key_light(),
                // `as` saturates: channels outside 0..=1 are clamped
                colour: [0, 1, 2].map(|c| (255.0 * rgba[c] + 0.5) as u8 as u32),
                origin,
                size,
                // a hair nearer, so that rounding never culls a geom that is in front
                nearest: (nearest * (1.0 - 1e-9) - 1e-9).max(0.0),
            });
        }
        self.visible.sort_by(|a, b| a.nearest.total_cmp(&b.nearest));
        let (visible, rays) = (&self.visible, &self.rays);
        // the reference casts every pixel against every geom
        let cull = self.bounds == Bounds::Tight;
        let band = BAND_ROWS * w;
        self.depth
            .par_chunks_mut(band)
            .zip(self.hit.par_chunks_mut(band))
            .zip(self.rgb.par_chunks_mut(3 * band))
            .enumerate()
            .for_each(|(b, ((depth, hit), rgb))| {
                depth.fill(f64::INFINITY);
                hit.fill(-1);
                let (row0, row1) = (b * BAND_ROWS, b * BAND_ROWS + depth.len() / w);
                let mut nearest = Nearest { rays, row0, row1, depth, hit, cull };
                for (index, geom) in visible.iter().enumerate() {
                    let (o, [s0, s1, _]) = (&geom.origin, geom.size);
                    // one loop per primitive, so that each is inlined
                    match geom.ty {
                        PLANE => nearest.cast(geom, index, |d| plane(o, d, &geom.size)),
                        SPHERE => nearest.cast(geom, index, |d| sphere(o, d, s0)),
                        CAPSULE => nearest.cast(geom, index, |d| capsule(o, d, s0, s1)),
                        ELLIPSOID => nearest.cast(geom, index, |d| ellipsoid(o, d, &geom.size)),
                        CYLINDER => nearest.cast(geom, index, |d| cylinder(o, d, s0, s1)),
                        BOX => nearest.cast(geom, index, |d| aabox(o, d, &geom.size)),
                        _ => {}
                    }
                }
                let Nearest { depth, hit, .. } = nearest;
                shade(rays, visible, row0, hit, depth, rgb);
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
        let rc = row_major(&data.cam_xmat()[cam_id]);
        let rays: Vec<[f64; 3]> = self.rays.unit().map(|r| (rc * r).into()).collect();
        let Ok((geoms, _)) = data.try_multi_ray(&pos, &rays, Some(&self.geom_mask), true, None, 1e6, None) else {
            return 0.0;
        };
        let same = geoms.iter().zip(&self.hit).filter(|(m, ours)| m.map_or(-1, |g| g as i32) == **ours).count();
        same as f64 / self.hit.len().max(1) as f64
    }
}

/// One band's nearest hits so far.
struct Nearest<'a> {
    rays: &'a Rays,
    /// The band's rows, half-open.
    row0: usize,
    row1: usize,
    depth: &'a mut [f64],
    hit: &'a mut [i32],
    /// Whether a pixel already nearer than a geom's `nearest` skips it (not for
    /// [`Bounds::WholeImage`], the reference).
    cull: bool,
}

impl Nearest<'_> {
    /// Casts the band's pixels within `geom`'s rectangle against it (`distance`: ray
    /// direction in the geom's frame → ray parameter of the hit), keeping each pixel's
    /// nearest hit; a pixel already nearer than the geom can be skips it.
    #[inline(always)]
    fn cast(&mut self, geom: &GeomView, index: usize, distance: impl Fn(&Vector3<f64>) -> Option<f64>) {
        let [u0, u1, v0, v1] = geom.rect;
        let Rays { columns, rows, inverse_lengths } = self.rays;
        let w = columns.len();
        let m = &geom.cam_to_geom;
        let (per_u, y_axis, z_axis) = (m.column(0).into_owned(), m.column(1), m.column(2));
        for v in v0.max(self.row0)..v1.min(self.row1) {
            let row = y_axis * rows[v] - z_axis;
            let first = (v - self.row0) * w;
            for u in u0..u1 {
                let i = first + u;
                if self.cull && self.depth[i] <= geom.nearest * inverse_lengths[self.row0 * w + i] {
                    continue;
                }
                if let Some(t) = distance(&(per_u * columns[u] + row)) {
                    if t < self.depth[i] {
                        self.depth[i] = t;
                        self.hit[i] = index as i32;
                    }
                }
            }
        }
    }
}

/// rgb8 of a band of pixels (its first row `row0`) from the geom each hit (an index into
/// `visible`, −1: background) and the hit's ray parameter, which then turns each hit into
/// the geom's id: the geom's colour shaded by the surface normal `n` at the hit, from a
/// fixed key light `l` (Lambert) and a head light along the ray `r`,
/// `s = 0.3 + 0.4·max(n·l, 0) + 0.3·|n·r|/‖r‖`, all in the geom's frame.
fn shade(rays: &Rays, visible: &[GeomView], row0: usize, hit: &mut [i32], depth: &[f64], rgb: &mut [u8]) {
    let w = rays.columns.len();
    let background = BACKGROUND.map(|c| (255.0 * c + 0.5) as u8);
    let inverse_lengths = &rays.inverse_lengths[row0 * w..];
    let rows = hit.chunks_mut(w).zip(depth.chunks(w)).zip(inverse_lengths.chunks(w)).zip(rgb.chunks_mut(3 * w));
    for (r, (((hit, depth), inverse_lengths), rgb)) in rows.enumerate() {
        let y = rays.rows[row0 + r];
        let pixels = hit.iter_mut().zip(depth).zip(inverse_lengths).zip(&rays.columns).zip(rgb.chunks_exact_mut(3));
        for ((((hit, &t), inverse_length), &x), px) in pixels {
            let geom = usize::try_from(*hit).ok().and_then(|index| visible.get(index));
            let colour = match geom {
                None => background,
                Some(geom) => {
                    *hit = geom.id as i32;
                    let m = &geom.cam_to_geom;
                    let d = m.column(0) * x + m.column(1) * y - m.column(2);
                    let n = normal_at(geom.ty, &geom.size, &(geom.origin + d * t));
                    let lambert = n.dot(&geom.light).max(0.0);
                    let head = n.dot(&d).abs() * inverse_length;
                    let s = 0.3 + 0.4 * lambert + 0.3 * head;
                    // s ∈ [0.3, 1] in 16-bit fixed point, rounded; one float conversion a pixel
                    let s = (s * SHADE_ONE as f64 + 0.5) as u32;
                    geom.colour.map(|c| ((c * s + SHADE_ONE / 2) >> SHADE_BITS).min(255) as u8)
                }
            };
            px.copy_from_slice(&colour);
        }
    }
}
