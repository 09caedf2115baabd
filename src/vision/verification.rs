//! The second, independent cue (seed 002 §3.4: on the real iCub a Viola–Jones detector on
//! the Cartesian image verifies the colour detection every 4 cycles; "when both detectors
//! agree, we update information about positions of the objects in the workspace, when the
//! detectors do not agree we rely on the previous agreed position").
//!
//! Our cue is geometric and works on the full-resolution Cartesian image, not on the
//! log-polar mask: an object of known silhouette `W × H` (m) at the triangulated depth `Z`
//! covers at most `a = (f_x W / Z)·(f_y H / Z)` px² and fits, whatever its tilt in the
//! image, in the square of side `L = 2·max(f_x W, f_y H)/Z` around its centroid. Count the
//! class pixels in that square (`n_in`, clipped to the image) and in the square of side
//! `2L` (`n_out`). The cue agrees when
//!
//! ```text
//! min_fill ≤ n_in / a ≤ max_fill       (what is there has the expected size)
//! n_in / n_out ≥ min_concentration       (and is not part of something bigger)
//! ```
//!
//! A red wall or a large cloth (too much, not concentrated), a red speck (too little), or
//! a wrong stereo match (wrong depth: the expected size scales with `1/Z²`) fail. The
//! count samples every `stride`-th row and column (scaled back by the sampled fraction),
//! with the stride grown so that the outer square samples at most 6000 pixels.
//! Clipping at the image border lowers `n_in`; objects cut by the border may fail, which
//! only means "hold the last agreed position" for them.

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

use super::colour_class::{ColourClassifier, KnownSize};
use super::image_view::ImageView;
use crate::types::PinholeCamera;

/// When and how strictly the cue runs; from the parameter YAML.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VerificationConfig {
    /// Run every N cycles per class (seed 002 §3.4: 4). While a class disagrees, and for
    /// the first triangulated frame after it was lost, it runs every cycle.
    pub every_n_cycles: u32,
    pub min_fill: f64,
    pub max_fill: f64,
    pub min_concentration: f64,
    /// Sample every `stride`-th row and column of the boxes (≥ 1).
    pub stride: u32,
}

impl Default for VerificationConfig {
    fn default() -> Self {
        Self { every_n_cycles: 4, min_fill: 0.3, max_fill: 1.5, min_concentration: 0.6, stride: 2 }
    }
}

/// Upper bound of pixels sampled in the outer square (the stride grows beyond it).
const MAX_SAMPLES: f64 = 6000.0;

/// Outcome of one check in one camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SizeCheck {
    pub agrees: bool,
    /// `n_in / a`.
    pub fill: f64,
    /// `n_in / n_out`.
    pub concentration: f64,
    /// Expected silhouette box `(f_x W / Z, f_y H / Z)` in px.
    pub expected_box_px: (f64, f64),
}

/// Counts class pixels in the box `[x0, x1) × [y0, y1)` clipped to the image; returns
/// (class pixels, sampled pixels).
fn count_in_box(
    image: &ImageView<'_>,
    class: &ColourClassifier,
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
    stride: usize,
) -> (u32, u32) {
    let clip = |v: f64, max: u32| v.round().clamp(0.0, max as f64) as u32;
    let (x0, x1) = (clip(x0, image.width()), clip(x1, image.width()));
    let (y0, y1) = (clip(y0, image.height()), clip(y1, image.height()));
    let (mut hits, mut total) = (0u32, 0u32);
    let data = image.data();
    // on the image-wide grid of multiples of `stride`, so the inner square's samples are a
    // subset of the outer square's
    let s = stride as u32;
    for y in (y0.next_multiple_of(s)..y1).step_by(stride) {
        let row = y as usize * image.step();
        for x in (x0.next_multiple_of(s)..x1).step_by(stride) {
            let i = row + x as usize * 3;
            hits += class.matches([data[i], data[i + 1], data[i + 2]]) as u32;
            total += 1;
        }
    }
    (hits, total)
}

/// The size cue in one camera (module doc). `depth_m` is the camera-frame z of the
/// triangulated point.
pub fn check_blob_size(
    image: &ImageView<'_>,
    class: &ColourClassifier,
    size: &KnownSize,
    centroid: &Point2<f64>,
    depth_m: f64,
    intrinsics: &PinholeCamera,
    config: &VerificationConfig,
) -> SizeCheck {
    let disagree = |w: f64, h: f64| SizeCheck { agrees: false, fill: 0.0, concentration: 0.0, expected_box_px: (w, h) };
    if !(depth_m.is_finite() && depth_m > 0.0 && centroid.x.is_finite() && centroid.y.is_finite()) {
        return disagree(f64::NAN, f64::NAN);
    }
    let (w, h) = (intrinsics.fx * size.width_m / depth_m, intrinsics.fy * size.height_m / depth_m);
    // an object larger than 4 images at this depth is not what we are looking for
    if !(w.is_finite() && h.is_finite()) || w > 4.0 * image.width() as f64 || h > 4.0 * image.height() as f64 {
        return disagree(w, h);
    }
    let half = w.max(h); // half of the side L
                         // at least `stride`, and coarse enough that the outer square samples ≤ MAX_SAMPLES
    let outer_px = (4.0 * half).min(image.width() as f64) * (4.0 * half).min(image.height() as f64);
    let stride = (config.stride.max(1) as usize).max((outer_px / MAX_SAMPLES).sqrt().ceil() as usize);
    let (cx, cy) = (centroid.x, centroid.y);
    let (n_in, sampled_in) = count_in_box(image, class, cx - half, cy - half, cx + half, cy + half, stride);
    let (n_out, _) =
        count_in_box(image, class, cx - 2.0 * half, cy - 2.0 * half, cx + 2.0 * half, cy + 2.0 * half, stride);
    if sampled_in == 0 || n_out == 0 {
        return disagree(w, h);
    }
    // sampled counts scaled back to pixels of the clipped square
    let clipped_area = {
        let clip = |lo: f64, hi: f64, max: u32| {
            (hi.round().clamp(0.0, max as f64) - lo.round().clamp(0.0, max as f64)).max(0.0)
        };
        clip(cx - half, cx + half, image.width()) * clip(cy - half, cy + half, image.height())
    };
    let fill = n_in as f64 / sampled_in as f64 * clipped_area / (w * h);
    let concentration = n_in as f64 / n_out as f64;
    SizeCheck {
        agrees: fill >= config.min_fill && fill <= config.max_fill && concentration >= config.min_concentration,
        fill,
        concentration,
        expected_box_px: (w, h),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vision::colour_class::{ChromaBox, ColourClassConfig};

    fn red_class() -> ColourClassifier {
        ColourClassifier::new(
            &ColourClassConfig {
                label: "t".into(),
                chroma: ChromaBox { r: [0.55, 1.0], g: [0.0, 0.25] },
                min_brightness: 20.0,
                known_size: None,
            },
            0,
        )
        .expect("class")
    }

    /// 320×240 grey image with a red rectangle.
    fn image_with_rect(x0: u32, y0: u32, x1: u32, y1: u32) -> Vec<u8> {
        let mut d = vec![120u8; 320 * 240 * 3];
        for y in y0..y1 {
            for x in x0..x1 {
                let i = ((y * 320 + x) * 3) as usize;
                d[i..i + 3].copy_from_slice(&[200, 20, 20]);
            }
        }
        d
    }

    #[test]
    fn agrees_with_the_expected_size_and_refuses_others() {
        let intr = PinholeCamera::from_fovy(320, 240, 50f64.to_radians());
        let size = KnownSize { width_m: 0.06, height_m: 0.09 };
        let z = 0.4; // expected box ≈ 38.6 × 57.9 px
        let cfg = VerificationConfig::default();
        let c = red_class();
        let good = image_with_rect(141, 91, 179, 149);
        let v = ImageView::packed(320, 240, &good).expect("view");
        let centre = Point2::new(159.5, 119.5);
        let r = check_blob_size(&v, &c, &size, &centre, z, &intr, &cfg);
        assert!(r.agrees && (r.fill - 1.0).abs() < 0.1 && r.concentration > 0.99, "{r:?}");
        // the same rectangle tilted by 90° (a lying glass) still agrees
        let lying = image_with_rect(130, 100, 189, 139);
        let v = ImageView::packed(320, 240, &lying).expect("view");
        let r = check_blob_size(&v, &c, &size, &centre, z, &intr, &cfg);
        assert!(r.agrees, "{r:?}");
        // the right size at the wrong depth (a wrong stereo match) does not
        let v = ImageView::packed(320, 240, &good).expect("view");
        assert!(!check_blob_size(&v, &c, &size, &centre, 0.6, &intr, &cfg).agrees);
        assert!(!check_blob_size(&v, &c, &size, &centre, 0.2, &intr, &cfg).agrees);
        // a red wall: fill high, concentration low
        let wall = image_with_rect(0, 0, 320, 240);
        let v = ImageView::packed(320, 240, &wall).expect("view");
        let r = check_blob_size(&v, &c, &size, &centre, z, &intr, &cfg);
        assert!(!r.agrees && r.fill > 1.5 && r.concentration < 0.5, "{r:?}");
        // a speck
        let speck = image_with_rect(155, 115, 164, 124);
        let v = ImageView::packed(320, 240, &speck).expect("view");
        let r = check_blob_size(&v, &c, &size, &centre, z, &intr, &cfg);
        assert!(!r.agrees && r.fill < 0.1, "{r:?}");
        // nonsense depth
        assert!(!check_blob_size(&v, &c, &size, &centre, -1.0, &intr, &cfg).agrees);
        assert!(!check_blob_size(&v, &c, &size, &centre, 1e-9, &intr, &cfg).agrees);
    }
}
