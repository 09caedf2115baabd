//! Pixel-by-pixel colour classification per object class (seed 002 §3.4: "a pixel-by-pixel
//! color segmentation algorithm", the same procedure for target and obstacle).
//!
//! # Colour space: normalised rg chromaticity
//! A pixel `(R, G, B)` with `S = R + G + B` has chromaticity `r = R/S`, `g = G/S`
//! (`b = 1 − r − g`). A class is an axis-aligned box in `(r, g)` plus a minimum brightness
//! `S/3 ≥ min_brightness`. Why rg rather than raw RGB thresholds or hue/saturation:
//! shading and the distance to the light scale `(R, G, B)` by a common factor, which
//! leaves `(r, g)` unchanged, so one box holds for the lit and the shaded side of a glass;
//! rg is as shading-robust as hue/saturation for saturated object colours but needs no
//! trigonometry and no hue wrap-around, and the box test runs in integers without a
//! division: `r_min ≤ R/S ⇔ 1024·R ≥ ⌈1024·r_min⌉·S` (thresholds quantised to 1/1024).
//! Dark pixels are refused by `min_brightness` because their chromaticity is noise;
//! white specular highlights have `r ≈ g ≈ ⅓` and fall outside saturated boxes (the
//! morphological close fills such small holes).

use serde::{Deserialize, Serialize};

use super::error::ConfigError;

/// A box in normalised rg chromaticity, bounds inclusive, each in `[0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChromaBox {
    /// `[min, max]` of `r = R/(R+G+B)`.
    pub r: [f64; 2],
    /// `[min, max]` of `g = G/(R+G+B)`.
    pub g: [f64; 2],
}

/// Known physical size of an object's silhouette, for the verification cue.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KnownSize {
    /// Width across the image (m), e.g. the glass's maximum diameter.
    pub width_m: f64,
    /// Height along the image vertical (m).
    pub height_m: f64,
}

/// One object class as the node's parameter YAML gives it.
///
/// ```yaml
/// - label: target            # wine glass, red
///   chroma: { r: [0.55, 1.0], g: [0.0, 0.25] }
///   min_brightness: 25
///   known_size: { width_m: 0.06, height_m: 0.10 }   # optional: verification cue
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ColourClassConfig {
    pub label: String,
    pub chroma: ChromaBox,
    /// Minimum mean channel value `(R+G+B)/3`, 0 … 255.
    #[serde(default = "default_min_brightness")]
    pub min_brightness: f64,
    /// Silhouette size for the second cue; `None` = the class is never cue-checked.
    #[serde(default)]
    pub known_size: Option<KnownSize>,
}

fn default_min_brightness() -> f64 {
    25.0
}

/// A [`ColourClassConfig`] compiled to integer thresholds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ColourClassifier {
    r_min: u32,
    r_max: u32,
    g_min: u32,
    g_max: u32,
    min_sum: u32,
}

const SCALE: f64 = 1024.0;

impl ColourClassifier {
    /// Checks and compiles one class; `index` names it in errors.
    pub fn new(config: &ColourClassConfig, index: usize) -> Result<Self, ConfigError> {
        let field = |f: &str| format!("classes[{index}] ({}).{f}", config.label);
        for (name, [lo, hi]) in [("chroma.r", config.chroma.r), ("chroma.g", config.chroma.g)] {
            if !(lo.is_finite() && hi.is_finite() && (0.0..=1.0).contains(&lo) && (0.0..=1.0).contains(&hi) && lo <= hi)
            {
                return Err(ConfigError::invalid(field(name), format!("need 0 ≤ min ≤ max ≤ 1, got [{lo}, {hi}]")));
            }
        }
        let b = config.min_brightness;
        if !(b.is_finite() && (0.0..=255.0).contains(&b)) {
            return Err(ConfigError::invalid(field("min_brightness"), format!("need 0 … 255, got {b}")));
        }
        if let Some(size) = config.known_size {
            if !(size.width_m.is_finite() && size.height_m.is_finite() && size.width_m > 0.0 && size.height_m > 0.0) {
                return Err(ConfigError::invalid(field("known_size"), "width_m and height_m must be > 0"));
            }
        }
        if config.label.is_empty() {
            return Err(ConfigError::invalid(field("label"), "must not be empty"));
        }
        Ok(Self {
            r_min: (config.chroma.r[0] * SCALE).ceil() as u32,
            r_max: (config.chroma.r[1] * SCALE).floor() as u32,
            g_min: (config.chroma.g[0] * SCALE).ceil() as u32,
            g_max: (config.chroma.g[1] * SCALE).floor() as u32,
            // S ≥ 3·min_brightness, never 0 (black has no chromaticity)
            min_sum: ((3.0 * b).ceil() as u32).max(1),
        })
    }

    /// Whether pixel `(R, G, B)` belongs to the class (module doc for the test).
    #[inline(always)]
    pub fn matches(&self, rgb: [u8; 3]) -> bool {
        let (r, g, b) = (rgb[0] as u32, rgb[1] as u32, rgb[2] as u32);
        let s = r + g + b;
        let (r, g) = (r * 1024, g * 1024);
        // non-short-circuit `&`: branch-free, so the mask loop vectorises
        (s >= self.min_sum)
            & (r >= self.r_min * s)
            & (r <= self.r_max * s)
            & (g >= self.g_min * s)
            & (g <= self.g_max * s)
    }

    /// Writes 1 for class pixels and 0 otherwise, for a packed rgb8 buffer.
    pub fn classify(&self, rgb: &[u8], mask: &mut [u8]) {
        for (m, px) in mask.iter_mut().zip(rgb.chunks_exact(3)) {
            *m = self.matches([px[0], px[1], px[2]]) as u8;
        }
    }

    /// Writes 1 for class pixels and 0 otherwise, for planar r, g, b. The same test as
    /// [`Self::matches`] in `f32`, exact here (all products are integers < 2²⁴), because
    /// `f32` multiplies vectorise on baseline x86-64 where 32-bit integer ones do not.
    pub fn classify_planes(&self, r: &[u8], g: &[u8], b: &[u8], mask: &mut [u8]) {
        let n = mask.len();
        let (r, g, b) = (&r[..n], &g[..n], &b[..n]);
        let (r_min, r_max) = (self.r_min as f32, self.r_max as f32);
        let (g_min, g_max) = (self.g_min as f32, self.g_max as f32);
        let min_sum = self.min_sum as f32;
        for k in 0..n {
            let (rv, gv, bv) = (r[k] as f32, g[k] as f32, b[k] as f32);
            let s = rv + gv + bv;
            let (r1, g1) = (rv * 1024.0, gv * 1024.0);
            let m = (s >= min_sum) & (r1 >= r_min * s) & (r1 <= r_max * s) & (g1 >= g_min * s) & (g1 <= g_max * s);
            mask[k] = m as u8;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn red() -> ColourClassConfig {
        ColourClassConfig {
            label: "target".into(),
            chroma: ChromaBox { r: [0.55, 1.0], g: [0.0, 0.25] },
            min_brightness: 20.0,
            known_size: None,
        }
    }

    #[test]
    fn shading_does_not_change_the_class() {
        let c = ColourClassifier::new(&red(), 0).expect("class");
        for k in [1.0, 0.6, 0.3] {
            let px = [(200.0 * k) as u8, (30.0 * k) as u8, (25.0 * k) as u8];
            assert!(c.matches(px), "{px:?}");
        }
        assert!(!c.matches([8, 1, 1]), "too dark");
        assert!(!c.matches([250, 240, 240]), "specular highlight");
        assert!(!c.matches([30, 200, 30]), "green");
        assert!(!c.matches([0, 0, 0]));
    }

    #[test]
    fn planar_f32_path_equals_the_integer_test() {
        let c = ColourClassifier::new(&red(), 0).expect("class");
        let vals: Vec<u8> = (0..=255u32).step_by(3).map(|v| v as u8).collect();
        let (mut r, mut g, mut b) = (vec![], vec![], vec![]);
        for &x in &vals {
            for &y in &vals {
                for &z in vals.iter().step_by(4) {
                    r.push(x);
                    g.push(y);
                    b.push(z);
                }
            }
        }
        let mut mask = vec![0u8; r.len()];
        c.classify_planes(&r, &g, &b, &mut mask);
        let mut hits = 0;
        for k in 0..r.len() {
            assert_eq!(mask[k] == 1, c.matches([r[k], g[k], b[k]]), "{:?}", (r[k], g[k], b[k]));
            hits += mask[k] as usize;
        }
        assert!(hits > 100, "the test covers class pixels");
    }

    #[test]
    fn bounds_are_inclusive_at_the_quantisation() {
        let mut cfg = red();
        cfg.chroma.r = [0.5, 1.0];
        let c = ColourClassifier::new(&cfg, 0).expect("class");
        assert!(c.matches([100, 50, 50]), "r = 0.5 exactly");
        assert!(!c.matches([99, 51, 50]));
    }

    #[test]
    fn refuses_bad_config_naming_the_field() {
        let mut cfg = red();
        cfg.chroma.g = [0.3, 0.2];
        let e = ColourClassifier::new(&cfg, 1).unwrap_err();
        assert!(e.to_string().contains("classes[1] (target).chroma.g"), "{e}");
        let mut cfg = red();
        cfg.min_brightness = f64::NAN;
        assert!(ColourClassifier::new(&cfg, 0).is_err());
        let mut cfg = red();
        cfg.known_size = Some(KnownSize { width_m: 0.0, height_m: 0.1 });
        assert!(ColourClassifier::new(&cfg, 0).is_err());
    }

    #[test]
    fn reads_from_yaml() {
        let yaml =
            "label: obstacle\nchroma: { r: [0.0, 0.3], g: [0.5, 1.0] }\nknown_size: { width_m: 0.05, height_m: 0.2 }\n";
        let cfg: ColourClassConfig = serde_yaml::from_str(yaml).expect("yaml");
        assert_eq!(cfg.min_brightness, 25.0);
        assert_eq!(cfg.known_size, Some(KnownSize { width_m: 0.05, height_m: 0.2 }));
        assert!(serde_yaml::from_str::<ColourClassConfig>("label: x\nchroma: { r: [0, 1], g: [0, 1] }\ncolour: red\n")
            .is_err());
    }
}
