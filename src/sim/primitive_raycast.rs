//! Ray–primitive intersection for MuJoCo geoms, in the geom's own frame, and a
//! screen-space bound that limits each geom to the pixels it can cover.
//!
//! Ray `o + t·d`, `t > 0`, `d` of any length; each function returns the nearest `t`, and
//! [`normal_at`] the outward normal at a surface point (local frame). Geom sizes follow
//! MuJoCo: sphere `[r]`, capsule/cylinder `[r, h]` with half-length `h` along z, ellipsoid
//! and box half-sizes `[a, b, c]`, plane `[hx, hy]` (0 = infinite, visible from +z only).
//! Meshes and height fields are not drawn.

use nalgebra::Vector3;

/// MuJoCo geom types (mjtGeom).
pub const PLANE: i32 = 0;
pub const SPHERE: i32 = 2;
pub const CAPSULE: i32 = 3;
pub const ELLIPSOID: i32 = 4;
pub const CYLINDER: i32 = 5;
pub const BOX: i32 = 6;

const EPS: f64 = 1e-9;

/// Nearest positive root of `a t² + 2 b t + c = 0`.
#[inline(always)]
fn nearest_root(a: f64, b: f64, c: f64) -> Option<f64> {
    let disc = b * b - a * c;
    if disc < 0.0 || a.abs() < EPS {
        return None;
    }
    let s = disc.sqrt();
    let t0 = (-b - s) / a;
    if t0 > EPS {
        return Some(t0);
    }
    let t1 = (-b + s) / a;
    (t1 > EPS).then_some(t1)
}

#[inline(always)]
pub fn sphere(o: &Vector3<f64>, d: &Vector3<f64>, r: f64) -> Option<f64> {
    nearest_root(d.dot(d), o.dot(d), o.dot(o) - r * r)
}

#[inline(always)]
pub fn ellipsoid(o: &Vector3<f64>, d: &Vector3<f64>, s: &[f64; 3]) -> Option<f64> {
    let inv = Vector3::new(1.0 / s[0], 1.0 / s[1], 1.0 / s[2]);
    let (os, ds) = (o.component_mul(&inv), d.component_mul(&inv));
    nearest_root(ds.dot(&ds), os.dot(&ds), os.dot(&os) - 1.0)
}

/// A box of half-sizes `h` about the origin (slab test; a ray starting inside enters no
/// face and misses).
#[inline(always)]
pub fn aabox(o: &Vector3<f64>, d: &Vector3<f64>, h: &[f64; 3]) -> Option<f64> {
    let (mut t_near, mut t_far) = (f64::NEG_INFINITY, f64::INFINITY);
    for k in 0..3 {
        if d[k].abs() < EPS {
            if o[k].abs() > h[k] {
                return None;
            }
            continue;
        }
        let (a, b) = ((-h[k] - o[k]) / d[k], (h[k] - o[k]) / d[k]);
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        t_near = t_near.max(lo);
        t_far = t_far.min(hi);
    }
    (t_near <= t_far && t_far >= EPS && t_near >= EPS).then_some(t_near)
}

/// Whether the ray passes outside the infinite z-axis cylinder of radius `r` (and is not
/// parallel to it): then it misses every shape inside, a capsule or cylinder with its caps.
#[inline(always)]
fn misses_infinite_tube(o: &Vector3<f64>, d: &Vector3<f64>, r: f64) -> bool {
    let (a, b, c) = (d.x * d.x + d.y * d.y, o.x * d.x + o.y * d.y, o.x * o.x + o.y * o.y - r * r);
    a >= EPS && b * b - a * c < 0.0
}

/// Side of a z-axis cylinder of radius `r`, `|z| ≤ h`.
#[inline(always)]
fn tube(o: &Vector3<f64>, d: &Vector3<f64>, r: f64, h: f64) -> Option<f64> {
    let t = nearest_root(d.x * d.x + d.y * d.y, o.x * d.x + o.y * d.y, o.x * o.x + o.y * o.y - r * r)?;
    ((o.z + d.z * t).abs() <= h).then_some(t)
}

#[inline(always)]
fn nearer(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(x), Some(y)) => Some(x.min(y)),
        (x, None) => x,
        (None, y) => y,
    }
}

#[inline(always)]
pub fn cylinder(o: &Vector3<f64>, d: &Vector3<f64>, r: f64, h: f64) -> Option<f64> {
    if misses_infinite_tube(o, d, r) {
        return None;
    }
    let mut best = tube(o, d, r, h);
    if d.z.abs() > EPS {
        for z in [h, -h] {
            let t = (z - o.z) / d.z;
            if t > EPS {
                let p = o + d * t;
                if p.x * p.x + p.y * p.y <= r * r {
                    best = nearer(best, Some(t));
                }
            }
        }
    }
    best
}

#[inline(always)]
pub fn capsule(o: &Vector3<f64>, d: &Vector3<f64>, r: f64, h: f64) -> Option<f64> {
    if misses_infinite_tube(o, d, r) {
        return None;
    }
    let mut best = tube(o, d, r, h);
    for z in [h, -h] {
        let c = Vector3::new(0.0, 0.0, z);
        best = nearer(best, sphere(&(o - c), d, r));
    }
    best
}

#[inline(always)]
pub fn plane(o: &Vector3<f64>, d: &Vector3<f64>, s: &[f64; 3]) -> Option<f64> {
    if o.z <= 0.0 || d.z >= -EPS {
        return None;
    }
    let t = -o.z / d.z;
    let p = o + d * t;
    let inside = |half: f64, v: f64| half <= 0.0 || v.abs() <= half;
    (inside(s[0], p.x) && inside(s[1], p.y)).then_some(t)
}

/// Outward unit normal (geom frame) of a geom of type `ty` at a point `p` on its surface:
/// a sphere `p/r`; an ellipsoid `∇(Σ pₖ²/sₖ²)`; a capsule the direction from the nearest
/// point of its axis segment; a cylinder or a box the face `p` is on, the one whose
/// coordinate is nearest its bound relative to its size (cap vs. side: `|z|/h` vs.
/// `√(x²+y²)/r`); a plane `+z`.
#[inline(always)]
pub fn normal_at(ty: i32, size: &[f64; 3], p: &Vector3<f64>) -> Vector3<f64> {
    match ty {
        SPHERE => p / size[0],
        ELLIPSOID => {
            Vector3::new(p.x / (size[0] * size[0]), p.y / (size[1] * size[1]), p.z / (size[2] * size[2])).normalize()
        }
        CAPSULE => (p - Vector3::new(0.0, 0.0, p.z.clamp(-size[1], size[1]))) / size[0],
        CYLINDER => {
            let radial = (p.x * p.x + p.y * p.y).sqrt();
            if p.z.abs() * size[0] > radial * size[1] {
                Vector3::new(0.0, 0.0, p.z.signum())
            } else {
                Vector3::new(p.x / radial, p.y / radial, 0.0)
            }
        }
        BOX => {
            // |pₖ|/sₖ compared as |pₖ|·Π_{j≠k} sⱼ (no division)
            let [s0, s1, s2] = *size;
            let rel = [p.x.abs() * s1 * s2, p.y.abs() * s0 * s2, p.z.abs() * s0 * s1];
            let k = if rel[0] >= rel[1] && rel[0] >= rel[2] {
                0
            } else if rel[1] >= rel[2] {
                1
            } else {
                2
            };
            let mut n = Vector3::zeros();
            n[k] = p[k].signum();
            n
        }
        _ => Vector3::z(),
    }
}

/// Pixel rectangle `[u0, u1) × [v0, v1)` that a sphere (centre `p` in the optical frame,
/// z forward, radius `r`) can cover; the whole image when the camera is near or inside it.
pub fn screen_bound(
    p: &Vector3<f64>,
    r: f64,
    fx: f64,
    fy: f64,
    cx: f64,
    cy: f64,
    w: usize,
    h: usize,
) -> Option<[usize; 4]> {
    if p.z + r <= 0.0 {
        return None;
    }
    let near = p.z - r;
    if near <= NEAR {
        return Some([0, w, 0, h]);
    }
    let far = p.z + r;
    let span = |lo: f64, hi: f64, f: f64, c: f64, n: usize| -> Option<(usize, usize)> {
        let (a, b) = pixel_span(c + f * (lo / near).min(lo / far), c + f * (hi / near).max(hi / far), n);
        (a < b).then_some((a, b))
    };
    let (u0, u1) = span(p.x - r, p.x + r, fx, cx, w)?;
    let (v0, v1) = span(p.y - r, p.y + r, fy, cy, h)?;
    Some([u0, u1, v0, v1])
}

/// Half extents of the box that encloses a geom in its own frame (`size` as MuJoCo gives
/// it, see the module doc), or None for a plane.
pub fn half_extents(ty: i32, size: &[f64; 3]) -> Option<[f64; 3]> {
    match ty {
        SPHERE => Some([size[0]; 3]),
        CAPSULE => Some([size[0], size[0], size[1] + size[0]]),
        CYLINDER => Some([size[0], size[0], size[1]]),
        ELLIPSOID | BOX => Some(*size),
        _ => None,
    }
}

/// Pixel rectangle `[u0, u1) × [v0, v1)` that a box can cover, from its eight corners in
/// the optical frame (z forward): the projections' bounding rectangle, with the margins of
/// [`screen_bound`]; None when a corner is at or behind the near distance (the caller keeps
/// the sphere's bound then). A convex shape inside the box projects inside the corners'
/// hull, so this bounds it; for a long capsule it is far tighter than its bounding sphere's.
pub fn box_screen_bound(
    corners: &[Vector3<f64>; 8],
    fx: f64,
    fy: f64,
    cx: f64,
    cy: f64,
    w: usize,
    h: usize,
) -> Option<[usize; 4]> {
    let (mut u_lo, mut u_hi, mut v_lo, mut v_hi) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for c in corners {
        if c.z <= NEAR {
            return None;
        }
        let (u, v) = (cx + fx * c.x / c.z, cy + fy * c.y / c.z);
        (u_lo, u_hi, v_lo, v_hi) = (u_lo.min(u), u_hi.max(u), v_lo.min(v), v_hi.max(v));
    }
    let (u0, u1) = pixel_span(u_lo, u_hi, w);
    let (v0, v1) = pixel_span(v_lo, v_hi, h);
    Some([u0, u1.max(u0), v0, v1.max(v0)])
}

/// The planes of the pyramid that holds every pixel's ray (through the pixel centres
/// `u ∈ [0, w−1]`, `v ∈ [0, h−1]`, with a pixel of margin: `u` from −1 to `w`, `v` from −1
/// to `h`), as inward unit normals through the camera in the optical frame (z forward): the
/// four sides and the image plane `z = 0`. A ray point `z·(a, b, 1)`, `z > 0`, with
/// `a ∈ [a₀, a₁]` satisfies `x − a₀·z ≥ 0` and `a₁·z − x ≥ 0` (likewise in y), so a shape
/// wholly outside one plane is on no pixel.
#[derive(Debug, Clone, Copy)]
pub struct Frustum {
    inward: [Vector3<f64>; 5],
}

impl Frustum {
    pub fn new(fx: f64, fy: f64, cx: f64, cy: f64, w: usize, h: usize) -> Self {
        let (a0, a1) = ((-1.0 - cx) / fx, (w as f64 - cx) / fx);
        let (b0, b1) = ((-1.0 - cy) / fy, (h as f64 - cy) / fy);
        let inward = [
            Vector3::new(1.0, 0.0, -a0),
            Vector3::new(-1.0, 0.0, a1),
            Vector3::new(0.0, 1.0, -b0),
            Vector3::new(0.0, -1.0, b1),
            Vector3::z(),
        ]
        .map(|n| n.normalize());
        Frustum { inward }
    }

    /// Whether the sphere (centre in the optical frame, radius `r`) lies wholly outside one
    /// of the planes.
    pub fn excludes_sphere(&self, centre: &Vector3<f64>, r: f64) -> bool {
        self.inward.iter().any(|n| n.dot(centre) < -r)
    }

    /// Whether every point (optical frame) lies outside one and the same plane: then
    /// their convex hull does too.
    pub fn excludes_points(&self, points: &[Vector3<f64>]) -> bool {
        self.inward.iter().any(|n| points.iter().all(|p| n.dot(p) < 0.0))
    }
}

/// Nearest distance in front of the camera [m] a bound is computed for; closer, a shape may
/// cover any pixel.
const NEAR: f64 = 0.02;

/// Pixels `[a, b)` of a row or column of `n` that a projection spanning `lo..hi` (pixel
/// coordinates) can touch, with a pixel of margin before and two after, within `0..=n`.
fn pixel_span(lo: f64, hi: f64, n: usize) -> (usize, usize) {
    let a = (lo.floor() - 1.0).clamp(0.0, n as f64);
    let b = (hi.ceil() + 2.0).clamp(0.0, n as f64);
    (a as usize, b as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primitives_hit_where_expected() {
        let o = Vector3::new(0.0, 0.0, 5.0);
        let d = Vector3::new(0.0, 0.0, -1.0);
        let normal =
            |ty: i32, size: [f64; 3], o: &Vector3<f64>, d: &Vector3<f64>, t: f64| normal_at(ty, &size, &(o + d * t));
        let t = sphere(&o, &d, 1.0).unwrap();
        assert!((t - 4.0).abs() < 1e-12 && (normal(SPHERE, [1.0; 3], &o, &d, t) - Vector3::z()).norm() < 1e-12);
        let t = aabox(&o, &d, &[1.0, 2.0, 0.5]).unwrap();
        assert!((t - 4.5).abs() < 1e-12 && normal(BOX, [1.0, 2.0, 0.5], &o, &d, t) == Vector3::z());
        let t = cylinder(&o, &d, 0.5, 1.0).unwrap();
        assert!((t - 4.0).abs() < 1e-12 && normal(CYLINDER, [0.5, 1.0, 0.0], &o, &d, t) == Vector3::z());
        let t = capsule(&o, &d, 0.5, 1.0).unwrap();
        assert!((t - 3.5).abs() < 1e-12 && (normal(CAPSULE, [0.5, 1.0, 0.0], &o, &d, t) - Vector3::z()).norm() < 1e-12);
        let t = plane(&o, &d, &[0.0, 0.0, 0.0]).unwrap();
        assert!((t - 5.0).abs() < 1e-12);
        assert!(plane(&-o, &-d, &[0.0, 0.0, 0.0]).is_none(), "planes are one-sided");
        let side = Vector3::new(5.0, 0.0, 0.0);
        let left = Vector3::new(-1.0, 0.0, 0.0);
        let t = cylinder(&side, &left, 0.5, 1.0).unwrap();
        assert!(
            (t - 4.5).abs() < 1e-12
                && (normal(CYLINDER, [0.5, 1.0, 0.0], &side, &left, t) - Vector3::x()).norm() < 1e-12
        );
        let t = capsule(&side, &left, 0.5, 1.0).unwrap();
        assert!(
            (t - 4.5).abs() < 1e-12
                && (normal(CAPSULE, [0.5, 1.0, 0.0], &side, &left, t) - Vector3::x()).norm() < 1e-12
        );
        let t = aabox(&side, &(left * 2.0), &[1.0, 2.0, 0.5]).unwrap();
        assert!((t - 2.0).abs() < 1e-12 && normal(BOX, [1.0, 2.0, 0.5], &side, &left, 2.0 * t) == Vector3::x());
        assert!(sphere(&o, &Vector3::new(1.0, 0.0, 0.0), 1.0).is_none());
        assert!(aabox(&Vector3::zeros(), &d, &[1.0, 1.0, 1.0]).is_none(), "a ray from inside a box enters no face");
        let t = ellipsoid(&o, &d, &[1.0, 1.0, 2.0]).unwrap();
        assert!(
            (t - 3.0).abs() < 1e-12 && (normal(ELLIPSOID, [1.0, 1.0, 2.0], &o, &d, t) - Vector3::z()).norm() < 1e-12
        );
        // a ray twice as long meets the same point at half the parameter
        assert!((sphere(&o, &(d * 2.0), 1.0).unwrap() - 2.0).abs() < 1e-12);
    }

    #[test]
    fn rays_pass_beside_a_tube_they_do_not_reach() {
        let o = Vector3::new(2.0, 0.0, 0.0);
        let d = Vector3::new(0.0, 1.0, 0.1);
        assert!(capsule(&o, &d, 0.5, 10.0).is_none() && cylinder(&o, &d, 0.5, 10.0).is_none());
        // along the axis: parallel rays still reach the caps
        let above = Vector3::new(0.1, 0.0, 3.0);
        let down = Vector3::new(0.0, 0.0, -1.0);
        assert!((cylinder(&above, &down, 0.5, 1.0).unwrap() - 2.0).abs() < 1e-12);
        assert!((capsule(&above, &down, 0.5, 1.0).unwrap() - (2.0 - (0.25f64 - 0.01).sqrt())).abs() < 1e-12);
    }

    #[test]
    fn the_frustum_excludes_what_no_pixel_sees() {
        let f = Frustum::new(100.0, 100.0, 49.5, 49.5, 100, 100);
        assert!(!f.excludes_sphere(&Vector3::new(0.0, 0.0, 1.0), 0.1), "straight ahead");
        assert!(f.excludes_sphere(&Vector3::new(0.0, 0.0, -1.0), 0.1), "behind");
        assert!(f.excludes_sphere(&Vector3::new(2.0, 0.0, 1.0), 0.1), "far right of a 53° view");
        assert!(!f.excludes_sphere(&Vector3::new(0.5, 0.0, 1.0), 0.1), "inside the right edge");
        let behind = [Vector3::new(0.1, 0.1, -0.01), Vector3::new(-0.1, -0.1, -0.2)];
        assert!(f.excludes_points(&behind));
        let straddling = [Vector3::new(0.0, 0.0, -0.1), Vector3::new(0.0, 0.0, 0.1)];
        assert!(!f.excludes_points(&straddling));
        // two points outside different planes: their segment may cross the view
        let across = [Vector3::new(-2.0, 0.0, 1.0), Vector3::new(2.0, 0.0, 1.0)];
        assert!(!f.excludes_points(&across));
    }
}
