//! Log-polar resampling of a Cartesian camera image around its centre (seed 002 §3.4:
//! "we convert 320 × 240 images streamed from the cameras to 150 × 150 log-polar images",
//! after Metta et al. 2004), and the inverse map of a log-polar pixel back to Cartesian
//! pixel coordinates.
//!
//! # The map
//! Log-polar pixel (row `i`, column `j`) of an `N_θ × N_ρ` image (rows = angle, columns =
//! log radius, the layout of OpenCV's `warpPolar`) samples the Cartesian point
//!
//! ```text
//! r(j) = exp(j · K) − 1,   K = ln(R_max) / N_ρ,   φ(i) = 2π i / N_θ
//! x = c_x + r cos φ,   y = c_y + r sin φ        (y down, φ from +x toward +y)
//! ```
//!
//! with the nearest Cartesian pixel (pixel centres at integer coordinates). `R_max`
//! defaults to the half-diagonal, so the whole field of view is kept (samples beyond the
//! image border read black); resolution is finest at the fixation point and coarsens as
//! `dr/dj = K (r + 1)` (≈ 1.8 px at r = 50 px, 5.3 px at 150 px for the defaults), the
//! non-uniform acuity that seed 002 §3.4 relies on. This is exactly OpenCV's
//! `warpPolar(..., WARP_POLAR_LOG | INTER_NEAREST)`, so the OpenCV peer is comparable.
//!
//! # Area weights for back-projection
//! Each log-polar pixel stands for the Cartesian annulus sector between `r(j − ½)` and
//! `r(j + ½)` (clamped at 0) over `2π / N_θ`, of area
//! `A(j) = (π / N_θ) · (r(j + ½)² − r(j − ½)²)` px². A blob's Cartesian area is `Σ A`, its
//! back-projected centroid `Σ A·(x, y) / Σ A` with the exact (unrounded) `(x, y)` of each
//! sample. Without the weights the oversampled fovea would pull every centroid toward the
//! image centre.

use serde::{Deserialize, Serialize};

use super::components::BlobWeights;
use super::error::ConfigError;
use super::image_view::ImageView;

/// Size of the log-polar image; from the node's parameter YAML.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LogPolarConfig {
    /// `N_ρ`, columns (log radius). Seed 002 §3.4: 150.
    pub rings: usize,
    /// `N_θ`, rows (angle). Seed 002 §3.4: 150.
    pub wedges: usize,
    /// `R_max` in px; `None` = half the image diagonal (whole field of view).
    #[serde(default)]
    pub max_radius_px: Option<f64>,
}

impl Default for LogPolarConfig {
    fn default() -> Self {
        Self { rings: 150, wedges: 150, max_radius_px: None }
    }
}

/// Marks a log-polar sample that falls outside the Cartesian image.
const OUTSIDE: u32 = u32::MAX;

/// Precomputed lookup table Cartesian → log-polar for one image size.
#[derive(Debug, Clone)]
pub struct LogPolarMap {
    rings: usize,
    wedges: usize,
    src_width: u32,
    src_height: u32,
    centre: (f64, f64),
    k: f64,
    /// Nearest source pixel (x, y) per log-polar pixel, or `None` outside the image.
    src_xy: Vec<Option<(u16, u16)>>,
    /// Byte offset of the source pixel for rows of `step` bytes, or [`OUTSIDE`].
    src_offset: Vec<u32>,
    step: usize,
    /// Exact back-projected Cartesian coordinates and area weight per log-polar pixel.
    back_x: Vec<f32>,
    back_y: Vec<f32>,
    area: Vec<f32>,
}

impl LogPolarMap {
    /// Builds the table for `src_width × src_height` images, centred at
    /// `((W − 1)/2, (H − 1)/2)`.
    pub fn new(src_width: u32, src_height: u32, config: &LogPolarConfig) -> Result<Self, ConfigError> {
        if src_width == 0 || src_height == 0 || src_width > u16::MAX as u32 || src_height > u16::MAX as u32 {
            return Err(ConfigError::invalid("image_width/image_height", "must be 1 ..= 65535"));
        }
        if config.rings < 2 || config.wedges < 3 {
            return Err(ConfigError::invalid("log_polar.rings/wedges", "need rings ≥ 2 and wedges ≥ 3"));
        }
        let n = config.rings.checked_mul(config.wedges).filter(|&n| n < (1 << 24));
        let Some(n) = n else {
            return Err(ConfigError::invalid("log_polar.rings/wedges", "rings × wedges must be < 2^24"));
        };
        let centre = ((src_width as f64 - 1.0) / 2.0, (src_height as f64 - 1.0) / 2.0);
        let half_diagonal = (centre.0 * centre.0 + centre.1 * centre.1).sqrt().max(1.5);
        let max_radius = config.max_radius_px.unwrap_or(half_diagonal);
        if !(max_radius.is_finite() && max_radius > 1.0) {
            return Err(ConfigError::invalid("log_polar.max_radius_px", "must be finite and > 1"));
        }
        let k = max_radius.ln() / config.rings as f64;
        let dphi = std::f64::consts::TAU / config.wedges as f64;
        let radius = |j: f64| ((j * k).exp() - 1.0).max(0.0);

        let mut map = Self {
            rings: config.rings,
            wedges: config.wedges,
            src_width,
            src_height,
            centre,
            k,
            src_xy: Vec::with_capacity(n),
            src_offset: vec![OUTSIDE; n],
            step: 0,
            back_x: Vec::with_capacity(n),
            back_y: Vec::with_capacity(n),
            area: Vec::with_capacity(n),
        };
        for i in 0..config.wedges {
            let (s, c) = (i as f64 * dphi).sin_cos();
            for j in 0..config.rings {
                let r = radius(j as f64);
                let (x, y) = (centre.0 + r * c, centre.1 + r * s);
                let (xn, yn) = (x.round(), y.round());
                let inside = xn >= 0.0 && yn >= 0.0 && xn < src_width as f64 && yn < src_height as f64;
                map.src_xy.push(inside.then_some((xn as u16, yn as u16)));
                map.back_x.push(x as f32);
                map.back_y.push(y as f32);
                let (r_in, r_out) = (radius(j as f64 - 0.5), radius(j as f64 + 0.5));
                map.area.push((0.5 * dphi * (r_out * r_out - r_in * r_in)) as f32);
            }
        }
        map.bind_step(src_width as usize * 3);
        Ok(map)
    }

    /// Recomputes the byte offsets for rows of `step` bytes (no allocation).
    fn bind_step(&mut self, step: usize) {
        for (off, xy) in self.src_offset.iter_mut().zip(&self.src_xy) {
            *off = match xy {
                Some((x, y)) => (*y as usize * step + *x as usize * 3) as u32,
                None => OUTSIDE,
            };
        }
        self.step = step;
    }

    /// Resamples `image` into three planes `r`, `g`, `b` (each `wedges × rings` bytes,
    /// row = angle). Samples outside the image are black. Planes rather than interleaved
    /// rgb so that the per-pixel classification vectorises.
    ///
    /// # Panics
    /// If a plane has the wrong length or the image is not of the size of the map (both
    /// programming errors, checked by the pipeline).
    pub fn sample_planes(&mut self, image: &ImageView<'_>, r: &mut [u8], g: &mut [u8], b: &mut [u8]) {
        let n = self.len();
        assert!(r.len() == n && g.len() == n && b.len() == n, "log-polar plane size");
        assert!(image.width() == self.src_width && image.height() == self.src_height, "image size");
        if image.step() != self.step {
            // Offsets must fit u32: step·height < 4 GiB for any real camera image.
            self.bind_step(image.step());
        }
        let data = image.data();
        for (k, &off) in self.src_offset.iter().enumerate() {
            let px = if off == OUTSIDE {
                [0, 0, 0]
            } else {
                let o = off as usize;
                [data[o], data[o + 1], data[o + 2]]
            };
            r[k] = px[0];
            g[k] = px[1];
            b[k] = px[2];
        }
    }

    /// Resamples `image` into interleaved rgb8 `out` (`wedges × rings × 3` bytes), for
    /// debug drawings and tests only (allocates); see [`Self::sample_planes`].
    pub fn sample_rgb(&mut self, image: &ImageView<'_>, out: &mut [u8]) {
        assert_eq!(out.len(), self.len() * 3, "log-polar output buffer size");
        let n = self.len();
        let (mut r, mut g, mut b) = (vec![0; n], vec![0; n], vec![0; n]);
        self.sample_planes(image, &mut r, &mut g, &mut b);
        for (k, px) in out.chunks_exact_mut(3).enumerate() {
            px.copy_from_slice(&[r[k], g[k], b[k]]);
        }
    }

    /// Number of log-polar pixels, `rings × wedges`.
    #[inline]
    pub fn len(&self) -> usize {
        self.rings * self.wedges
    }
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    #[inline]
    pub fn rings(&self) -> usize {
        self.rings
    }
    #[inline]
    pub fn wedges(&self) -> usize {
        self.wedges
    }
    /// The log-polar centre in Cartesian pixels.
    pub fn centre(&self) -> (f64, f64) {
        self.centre
    }
    /// Exact back-projected Cartesian x of each log-polar pixel (row-major).
    pub fn back_x(&self) -> &[f32] {
        &self.back_x
    }
    /// Exact back-projected Cartesian y of each log-polar pixel (row-major).
    pub fn back_y(&self) -> &[f32] {
        &self.back_y
    }
    /// Cartesian area (px²) each log-polar pixel stands for.
    pub fn area(&self) -> &[f32] {
        &self.area
    }
    /// The per-row prefix sums of the weights for [`super::components::Components`].
    pub fn blob_weights(&self) -> BlobWeights {
        BlobWeights::from_per_pixel(self.wedges, self.rings, &self.back_x, &self.back_y, &self.area)
    }

    /// Inverse map: Cartesian coordinates of the continuous log-polar point
    /// (`ring` = j, `wedge` = i), as in the module doc.
    pub fn to_cartesian(&self, ring: f64, wedge: f64) -> (f64, f64) {
        let r = ((ring * self.k).exp() - 1.0).max(0.0);
        let phi = std::f64::consts::TAU * wedge / self.wedges as f64;
        (self.centre.0 + r * phi.cos(), self.centre.1 + r * phi.sin())
    }

    /// Forward map of a Cartesian point: continuous (ring, wedge) with wedge in
    /// `[0, N_θ)`.
    pub fn from_cartesian(&self, x: f64, y: f64) -> (f64, f64) {
        let (dx, dy) = (x - self.centre.0, y - self.centre.1);
        let r = (dx * dx + dy * dy).sqrt();
        let ring = (r + 1.0).ln() / self.k;
        let phi = dy.atan2(dx).rem_euclid(std::f64::consts::TAU);
        (ring, phi * self.wedges as f64 / std::f64::consts::TAU)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map() -> LogPolarMap {
        LogPolarMap::new(320, 240, &LogPolarConfig::default()).expect("map")
    }

    #[test]
    fn inverse_and_forward_maps_round_trip() {
        let m = map();
        for &(j, i) in &[(10.0, 0.0), (75.0, 37.5), (120.0, 100.0), (149.0, 149.9)] {
            let (x, y) = m.to_cartesian(j, i);
            let (j2, i2) = m.from_cartesian(x, y);
            assert!((j - j2).abs() < 1e-9 && (i - i2).abs() < 1e-9, "{j},{i} -> {j2},{i2}");
        }
        // ring 0 is the centre, the last ring reaches the half diagonal
        assert_eq!(m.to_cartesian(0.0, 3.0), (159.5, 119.5));
        let (x, y) = m.to_cartesian(150.0, 0.0);
        let half_diagonal = 159.5f64.hypot(119.5);
        assert!((x - 159.5 - (half_diagonal - 1.0)).abs() < 1e-9 && (y - 119.5).abs() < 1e-9);
    }

    #[test]
    fn weights_sum_to_the_disc_of_radius_r_max() {
        let m = map();
        let total: f64 = m.area().iter().map(|&a| a as f64).sum();
        let r_out = ((149.5 * m.k).exp() - 1.0).max(0.0);
        let disc = std::f64::consts::PI * r_out * r_out;
        assert!((total - disc).abs() / disc < 1e-4, "{total} vs {disc}");
    }

    #[test]
    fn samples_the_nearest_pixel_and_black_outside() {
        let (w, h) = (320u32, 240u32);
        let mut img = vec![0u8; (w * h * 3) as usize];
        for y in 0..h {
            for x in 0..w {
                let i = ((y * w + x) * 3) as usize;
                img[i] = (x % 256) as u8;
                img[i + 1] = (y % 256) as u8;
                img[i + 2] = 255;
            }
        }
        let view = ImageView::packed(w, h, &img).expect("view");
        let mut m = map();
        let mut out = vec![0u8; m.len() * 3];
        m.sample_rgb(&view, &mut out);
        let (bx, by) = (m.back_x().to_vec(), m.back_y().to_vec());
        for k in 0..m.len() {
            let px = &out[3 * k..3 * k + 3];
            let (x, y) = (bx[k].round(), by[k].round());
            if x < 0.0 || y < 0.0 || x >= w as f32 || y >= h as f32 {
                assert_eq!(px, &[0, 0, 0]);
            } else {
                assert_eq!(px, &[(x as u32 % 256) as u8, y as u8, 255], "k={k}");
            }
        }
        // a padded-row view of the same pixels gives the same samples
        let step = w as usize * 3 + 7;
        let mut padded = vec![9u8; step * h as usize];
        for y in 0..h as usize {
            padded[y * step..y * step + w as usize * 3]
                .copy_from_slice(&img[y * w as usize * 3..(y + 1) * w as usize * 3]);
        }
        let pv = ImageView::rgb8("rgb8", w, h, step, &padded).expect("padded");
        let mut out2 = vec![0u8; m.len() * 3];
        m.sample_rgb(&pv, &mut out2);
        assert_eq!(out, out2);
    }

    #[test]
    fn refuses_bad_sizes() {
        assert!(LogPolarMap::new(0, 240, &LogPolarConfig::default()).is_err());
        let bad = LogPolarConfig { rings: 1, ..LogPolarConfig::default() };
        assert!(LogPolarMap::new(320, 240, &bad).is_err());
        let bad = LogPolarConfig { max_radius_px: Some(f64::NAN), ..LogPolarConfig::default() };
        assert!(LogPolarMap::new(320, 240, &bad).is_err());
    }
}
