//! Ray–primitive intersection for MuJoCo geoms, in the geom's own frame, and a
//! screen-space bound that limits each geom to the pixels it can cover.
//!
//! Ray `o + t·d`, `t > 0`; each function returns the nearest `t` and the outward normal
//! (local frame). Geom sizes follow MuJoCo: sphere `[r]`, capsule/cylinder `[r, h]` with
//! half-length `h` along z, ellipsoid and box half-sizes `[a, b, c]`, plane `[hx, hy]`
//! (0 = infinite, visible from +z only). Meshes and height fields are not drawn.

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
#[inline]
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

#[inline]
pub fn sphere(o: &Vector3<f64>, d: &Vector3<f64>, r: f64) -> Option<(f64, Vector3<f64>)> {
    let t = nearest_root(d.dot(d), o.dot(d), o.dot(o) - r * r)?;
    Some((t, (o + d * t) / r))
}

#[inline]
pub fn ellipsoid(o: &Vector3<f64>, d: &Vector3<f64>, s: &[f64; 3]) -> Option<(f64, Vector3<f64>)> {
    let inv = Vector3::new(1.0 / s[0], 1.0 / s[1], 1.0 / s[2]);
    let (os, ds) = (o.component_mul(&inv), d.component_mul(&inv));
    let t = nearest_root(ds.dot(&ds), os.dot(&ds), os.dot(&os) - 1.0)?;
    let p = o + d * t;
    Some((t, p.component_mul(&inv).component_mul(&inv).normalize()))
}

#[inline]
pub fn aabox(o: &Vector3<f64>, d: &Vector3<f64>, h: &[f64; 3]) -> Option<(f64, Vector3<f64>)> {
    let (mut t_near, mut t_far) = (f64::NEG_INFINITY, f64::INFINITY);
    let mut axis = 0;
    let mut sign = 1.0;
    for k in 0..3 {
        if d[k].abs() < EPS {
            if o[k].abs() > h[k] {
                return None;
            }
            continue;
        }
        let (a, b) = ((-h[k] - o[k]) / d[k], (h[k] - o[k]) / d[k]);
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        if lo > t_near {
            t_near = lo;
            axis = k;
            sign = if d[k] > 0.0 { -1.0 } else { 1.0 };
        }
        t_far = t_far.min(hi);
    }
    if t_near > t_far || t_far < EPS || t_near < EPS {
        return None;
    }
    let mut n = Vector3::zeros();
    n[axis] = sign;
    Some((t_near, n))
}

/// Side of a z-axis cylinder of radius `r`, `|z| ≤ h`.
#[inline]
fn tube(o: &Vector3<f64>, d: &Vector3<f64>, r: f64, h: f64) -> Option<(f64, Vector3<f64>)> {
    let t = nearest_root(d.x * d.x + d.y * d.y, o.x * d.x + o.y * d.y, o.x * o.x + o.y * o.y - r * r)?;
    let p = o + d * t;
    (p.z.abs() <= h).then(|| (t, Vector3::new(p.x / r, p.y / r, 0.0)))
}

#[inline]
fn nearer(a: Option<(f64, Vector3<f64>)>, b: Option<(f64, Vector3<f64>)>) -> Option<(f64, Vector3<f64>)> {
    match (a, b) {
        (Some(x), Some(y)) => Some(if x.0 <= y.0 { x } else { y }),
        (x, None) => x,
        (None, y) => y,
    }
}

#[inline]
pub fn cylinder(o: &Vector3<f64>, d: &Vector3<f64>, r: f64, h: f64) -> Option<(f64, Vector3<f64>)> {
    let mut best = tube(o, d, r, h);
    if d.z.abs() > EPS {
        for (z, nz) in [(h, 1.0), (-h, -1.0)] {
            let t = (z - o.z) / d.z;
            if t > EPS {
                let p = o + d * t;
                if p.x * p.x + p.y * p.y <= r * r {
                    best = nearer(best, Some((t, Vector3::new(0.0, 0.0, nz))));
                }
            }
        }
    }
    best
}

#[inline]
pub fn capsule(o: &Vector3<f64>, d: &Vector3<f64>, r: f64, h: f64) -> Option<(f64, Vector3<f64>)> {
    let mut best = tube(o, d, r, h);
    for z in [h, -h] {
        let c = Vector3::new(0.0, 0.0, z);
        best = nearer(best, sphere(&(o - c), d, r));
    }
    best
}

#[inline]
pub fn plane(o: &Vector3<f64>, d: &Vector3<f64>, s: &[f64; 3]) -> Option<(f64, Vector3<f64>)> {
    if o.z <= 0.0 || d.z >= -EPS {
        return None;
    }
    let t = -o.z / d.z;
    let p = o + d * t;
    let inside = |half: f64, v: f64| half <= 0.0 || v.abs() <= half;
    (inside(s[0], p.x) && inside(s[1], p.y)).then(|| (t, Vector3::z()))
}

/// Intersects a ray (geom frame) with a geom of MuJoCo type `ty` and size `size`.
#[inline]
pub fn intersect(ty: i32, size: &[f64; 3], o: &Vector3<f64>, d: &Vector3<f64>) -> Option<(f64, Vector3<f64>)> {
    match ty {
        PLANE => plane(o, d, size),
        SPHERE => sphere(o, d, size[0]),
        CAPSULE => capsule(o, d, size[0], size[1]),
        ELLIPSOID => ellipsoid(o, d, size),
        CYLINDER => cylinder(o, d, size[0], size[1]),
        BOX => aabox(o, d, size),
        _ => None,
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
        let (t, n) = sphere(&o, &d, 1.0).unwrap();
        assert!((t - 4.0).abs() < 1e-12 && (n - Vector3::z()).norm() < 1e-12);
        let (t, n) = aabox(&o, &d, &[1.0, 2.0, 0.5]).unwrap();
        assert!((t - 4.5).abs() < 1e-12 && n.z == 1.0);
        let (t, _) = cylinder(&o, &d, 0.5, 1.0).unwrap();
        assert!((t - 4.0).abs() < 1e-12);
        let (t, _) = capsule(&o, &d, 0.5, 1.0).unwrap();
        assert!((t - 3.5).abs() < 1e-12);
        let (t, _) = plane(&o, &d, &[0.0, 0.0, 0.0]).unwrap();
        assert!((t - 5.0).abs() < 1e-12);
        assert!(plane(&-o, &-d, &[0.0, 0.0, 0.0]).is_none(), "planes are one-sided");
        let side = Vector3::new(5.0, 0.0, 0.0);
        let (t, n) = cylinder(&side, &Vector3::new(-1.0, 0.0, 0.0), 0.5, 1.0).unwrap();
        assert!((t - 4.5).abs() < 1e-12 && (n - Vector3::x()).norm() < 1e-12);
        assert!(sphere(&o, &Vector3::new(1.0, 0.0, 0.0), 1.0).is_none());
        let (t, _) = ellipsoid(&o, &d, &[1.0, 1.0, 2.0]).unwrap();
        assert!((t - 3.0).abs() < 1e-12);
    }
}
