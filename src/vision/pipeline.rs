//! The whole stereo step of the `vision_segmentation` core (seed 002 §3.4, and Algorithm 1
//! for where its outputs go): both images → log-polar → colour masks → open/close →
//! biggest blob per class → back-projected centroids → right-camera retinal error `ξe`
//! → triangulated 3-D position → every N cycles the size cue → status per class.
//!
//! # Status, in order of precedence
//! `BadImage` (a camera image unusable) · `NotSeen` · `SeenOneCamera` ·
//! `NoTriangulation` (poses/intrinsics make rays meet nowhere in front) ·
//! `CamerasDisagree` (ray gap > `max_ray_gap_m`) · `CueDisagreement` · `Ok`.
//! Only `Ok` carries a [`PositionEstimate::Fresh`] position; every other status carries the
//! last agreed position as [`PositionEstimate::Held`] with its age, or `Unknown`, so a
//! stale position can never pass for a fresh one. Centroids, areas and the retinal error
//! are reported whenever the camera in question saw the blob (the gaze DS can servo on
//! the right camera alone).
//!
//! # Confidence (heuristic, `Ok` only, else 0)
//! `c = (1 − gap / max_ray_gap_m) · 1 / (1 + (e / e½)²)` with `e` the larger centroid
//! eccentricity of the two cameras (px) and `e½ = confidence_eccentricity_px`: the
//! log-polar resolution, hence the estimate, degrades away from the fixation point
//! (seed 002 §3.4).
//!
//! # When the cue runs
//! Every `verification.every_n_cycles` cycles per class (seed 002 §3.4: 4), and at once
//! when the class was lost or disagreed on the previous cycle, or when the blob areas
//! are implausible for the known size at the triangulated depth
//! (`area·Z² / (f_x f_y W H)` outside `[min_fill, max_fill]`, a test that costs nothing),
//! so that a wrong stereo match is not reported as fresh until the next scheduled check.
//!
//! # Fixated
//! `‖ξe‖ < fixation_threshold_px`; seed 002 §2 uses a 5-pixel tolerance.
//!
//! # Centroid noise (for studies)
//! With [`StereoPipeline::with_centroid_noise`], every blob centroid of both cameras gets an
//! independent draw of N(0, σ²) px in x and in y before anything uses it (the retinal error,
//! the triangulation, the size cue), from a generator seeded once: the same seed, the same
//! draws. Off by default.

use std::fmt;

use nalgebra::{Isometry3, Point3, Vector2};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::colour_class::{ColourClassConfig, ColourClassifier, KnownSize};
use super::components::{Blob, BlobWeights, Components};
use super::error::{ConfigError, ImageError, TriangulationError};
use super::image_view::ImageView;
use super::log_polar::{LogPolarConfig, LogPolarMap};
use super::morphology::{Morphology, MorphologyConfig};
use super::triangulation::{triangulate, StereoIntrinsics, StereoPoint};
use super::verification::{check_blob_size, SizeCheck, VerificationConfig};
use crate::types::{Normal, PinholeCamera, Side, Stereo};

/// The node's parameters (one YAML document, see `config/vision_pipeline.yaml`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StereoPipelineConfig {
    pub image_width: u32,
    pub image_height: u32,
    #[serde(default)]
    pub log_polar: LogPolarConfig,
    #[serde(default)]
    pub morphology: MorphologyConfig,
    /// Blobs of smaller Cartesian area (px²) are ignored.
    #[serde(default = "defaults::min_blob_area_px2")]
    pub min_blob_area_px2: f64,
    #[serde(default = "defaults::fixation_threshold_px")]
    pub fixation_threshold_px: f64,
    #[serde(default = "defaults::max_ray_gap_m")]
    pub max_ray_gap_m: f64,
    #[serde(default = "defaults::confidence_eccentricity_px")]
    pub confidence_eccentricity_px: f64,
    #[serde(default)]
    pub verification: VerificationConfig,
    pub classes: Vec<ColourClassConfig>,
}

mod defaults {
    pub fn min_blob_area_px2() -> f64 {
        20.0
    }
    pub fn fixation_threshold_px() -> f64 {
        5.0
    }
    pub fn max_ray_gap_m() -> f64 {
        0.02
    }
    pub fn confidence_eccentricity_px() -> f64 {
        60.0
    }
}

impl StereoPipelineConfig {
    pub fn from_yaml(yaml: &str) -> Result<Self, ConfigError> {
        serde_yaml::from_str(yaml).map_err(|e| ConfigError::Yaml(e.to_string()))
    }
}

/// What became of one class in one stereo step (module doc for the precedence).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ObjectStatus {
    Ok,
    NotSeen,
    SeenOneCamera(Side),
    NoTriangulation(TriangulationError),
    CamerasDisagree { ray_gap_m: f64 },
    BadImage { camera: Side, error: ImageError },
    CueDisagreement { fill: f64, concentration: f64 },
}

impl ObjectStatus {
    /// The `status` code of `cds_reach_msgs/ObjectEstimate` (`STATUS_*` constants).
    pub fn code(&self) -> u8 {
        match self {
            ObjectStatus::Ok => 0,
            ObjectStatus::NotSeen => 1,
            ObjectStatus::SeenOneCamera(_) => 2,
            ObjectStatus::CamerasDisagree { .. } => 3,
            ObjectStatus::NoTriangulation(
                TriangulationError::ParallelRays { .. } | TriangulationError::BehindCamera { .. },
            ) => 3,
            ObjectStatus::NoTriangulation(_) => 4,
            ObjectStatus::CueDisagreement { .. } => 5,
            ObjectStatus::BadImage { .. } => 6,
        }
    }
    pub fn is_ok(&self) -> bool {
        matches!(self, ObjectStatus::Ok)
    }
}

impl fmt::Display for ObjectStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ObjectStatus::Ok => f.write_str("ok"),
            ObjectStatus::NotSeen => f.write_str("not seen"),
            ObjectStatus::SeenOneCamera(c) => write!(f, "seen by the {c} camera only"),
            ObjectStatus::NoTriangulation(e) => write!(f, "no triangulation: {e}"),
            ObjectStatus::CamerasDisagree { ray_gap_m } => write!(f, "cameras disagree: ray gap {ray_gap_m:.4} m"),
            ObjectStatus::BadImage { camera, error } => write!(f, "bad {camera} image: {error}"),
            ObjectStatus::CueDisagreement { fill, concentration } => {
                write!(f, "size cue disagrees (fill {fill:.2}, concentration {concentration:.2}); holding last agreed position")
            }
        }
    }
}

/// A 3-D position in the root frame, typed by whether it is this frame's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PositionEstimate {
    /// Triangulated from this step's images and agreed by the cue.
    Fresh(Point3<f64>),
    /// The last agreed position, `age_cycles` steps old.
    Held { position: Point3<f64>, age_cycles: u64 },
    /// Never agreed yet.
    Unknown,
}

impl PositionEstimate {
    pub fn fresh(&self) -> Option<Point3<f64>> {
        match self {
            PositionEstimate::Fresh(p) => Some(*p),
            _ => None,
        }
    }
}

/// One class in one step.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassEstimate {
    pub label: String,
    pub status: ObjectStatus,
    pub left: Option<Blob>,
    pub right: Option<Blob>,
    /// `ξe`: right-camera centroid minus its principal point (px), when the right camera
    /// sees the blob.
    pub retinal_error_px: Option<Vector2<f64>>,
    pub position: PositionEstimate,
    /// Triangulation of this step (also when the status refuses it), for diagnostics.
    pub stereo: Option<StereoPoint>,
    /// The size cue if it ran this step: (left, right).
    pub cue: Option<(SizeCheck, SizeCheck)>,
    pub confidence: f64,
    pub fixated: bool,
}

/// Everything one step produced; reused between steps (no allocation).
#[derive(Debug, Clone, PartialEq)]
pub struct StereoResult {
    /// Steps since construction, starting at 1.
    pub cycle: u64,
    pub left_image: Result<(), ImageError>,
    pub right_image: Result<(), ImageError>,
    /// In the order of the configured classes.
    pub classes: Vec<ClassEstimate>,
}

#[derive(Debug, Clone, Default)]
struct ClassMemory {
    last_agreed: Option<(Point3<f64>, u64)>,
    /// The last cue check agreed and the class has been triangulated ever since.
    verified: bool,
    cycles_since_check: u32,
}

fn checked_size(image: Result<ImageView<'_>, ImageError>, w: u32, h: u32) -> Result<ImageView<'_>, ImageError> {
    let v = image?;
    v.expect_size(w, h)?;
    // the log-polar table stores byte offsets as u32
    if v.step().checked_mul(h as usize).is_none_or(|n| n > u32::MAX as usize) {
        return Err(ImageError::SizeOverflow);
    }
    Ok(v)
}

/// The stereo pipeline with all its buffers.
#[derive(Debug, Clone)]
pub struct StereoPipeline {
    config: StereoPipelineConfig,
    classifiers: Vec<ColourClassifier>,
    map: LogPolarMap,
    weights: BlobWeights,
    morphology: Morphology,
    components: Components,
    /// Per camera: log-polar planes r, g, b (`wedges × rings` each, concatenated), then
    /// one mask per class.
    log_polar_planes: [Vec<u8>; 2],
    masks: [Vec<u8>; 2],
    blobs: [Vec<Option<Blob>>; 2],
    memory: Vec<ClassMemory>,
    result: StereoResult,
    /// Noise on the centroids, and its generator.
    centroid_noise: Option<(Normal, ChaCha8Rng)>,
}

impl StereoPipeline {
    /// Checks the configuration and allocates every buffer.
    pub fn new(config: StereoPipelineConfig) -> Result<Self, ConfigError> {
        if config.classes.is_empty() {
            return Err(ConfigError::invalid("classes", "at least one class is needed"));
        }
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(ConfigError::invalid(name, format!("must be finite and > 0, got {v}")))
            }
        };
        positive("fixation_threshold_px", config.fixation_threshold_px)?;
        positive("max_ray_gap_m", config.max_ray_gap_m)?;
        positive("confidence_eccentricity_px", config.confidence_eccentricity_px)?;
        if !(config.min_blob_area_px2.is_finite() && config.min_blob_area_px2 >= 0.0) {
            return Err(ConfigError::invalid("min_blob_area_px2", "must be finite and ≥ 0"));
        }
        let v = &config.verification;
        if v.every_n_cycles == 0 || v.stride == 0 {
            return Err(ConfigError::invalid("verification.every_n_cycles/stride", "must be ≥ 1"));
        }
        for (name, x) in
            [("verification.min_fill", v.min_fill), ("verification.min_concentration", v.min_concentration)]
        {
            if !(x.is_finite() && (0.0..=1.0).contains(&x)) {
                return Err(ConfigError::invalid(name, format!("must be in [0, 1], got {x}")));
            }
        }
        let mut labels = std::collections::HashSet::new();
        for c in &config.classes {
            if !labels.insert(c.label.as_str()) {
                return Err(ConfigError::invalid("classes", format!("label {:?} twice", c.label)));
            }
        }
        let classifiers = config
            .classes
            .iter()
            .enumerate()
            .map(|(i, c)| ColourClassifier::new(c, i))
            .collect::<Result<Vec<_>, _>>()?;
        let map = LogPolarMap::new(config.image_width, config.image_height, &config.log_polar)?;
        let (rows, cols, n, k) = (map.wedges(), map.rings(), map.len(), config.classes.len());
        let result = StereoResult {
            cycle: 0,
            left_image: Ok(()),
            right_image: Ok(()),
            classes: config
                .classes
                .iter()
                .map(|c| ClassEstimate {
                    label: c.label.clone(),
                    status: ObjectStatus::NotSeen,
                    left: None,
                    right: None,
                    retinal_error_px: None,
                    position: PositionEstimate::Unknown,
                    stereo: None,
                    cue: None,
                    confidence: 0.0,
                    fixated: false,
                })
                .collect(),
        };
        Ok(Self {
            classifiers,
            morphology: Morphology::new(rows, cols),
            components: Components::new(rows, cols),
            log_polar_planes: [vec![0; 3 * n], vec![0; 3 * n]],
            masks: [vec![0; k * n], vec![0; k * n]],
            blobs: [vec![None; k], vec![None; k]],
            memory: vec![ClassMemory::default(); k],
            centroid_noise: None,
            weights: map.blob_weights(),
            map,
            result,
            config,
        })
    }

    pub fn config(&self) -> &StereoPipelineConfig {
        &self.config
    }

    /// Noise of `sd_px` on every centroid, drawn from `seed` (see the module's doc); an
    /// `sd_px` that is not above 0 (or not finite) leaves the centroids as found.
    pub fn with_centroid_noise(mut self, sd_px: f64, seed: u64) -> Self {
        self.centroid_noise =
            (sd_px.is_finite() && sd_px > 0.0).then(|| (Normal::new(0.0, sd_px), ChaCha8Rng::seed_from_u64(seed)));
        self
    }

    /// New colours, brightness thresholds and sizes for the classes, while running. The labels
    /// and their order stay (the buffers are sized by them); each class is checked as at the
    /// start, and on an error nothing changes.
    pub fn set_classes(&mut self, classes: Vec<ColourClassConfig>) -> Result<(), ConfigError> {
        let same_labels = classes.len() == self.config.classes.len()
            && classes.iter().zip(&self.config.classes).all(|(a, b)| a.label == b.label);
        if !same_labels {
            return Err(ConfigError::invalid("classes", "a change while running keeps the labels and their order"));
        }
        let classifiers =
            classes.iter().enumerate().map(|(i, c)| ColourClassifier::new(c, i)).collect::<Result<Vec<_>, _>>()?;
        self.classifiers = classifiers;
        self.config.classes = classes;
        Ok(())
    }

    /// Whether an image is one this pipeline can take (encoding, step, length, size).
    pub fn check_image(&self, image: Result<ImageView<'_>, ImageError>) -> Result<(), ImageError> {
        checked_size(image, self.config.image_width, self.config.image_height).map(|_| ())
    }
    pub fn log_polar_map(&self) -> &LogPolarMap {
        &self.map
    }
    /// The last log-polar image of a camera as planes `(r, g, b)`, each `wedges × rings`
    /// bytes, row = angle.
    pub fn log_polar_planes(&self, camera: Side) -> (&[u8], &[u8], &[u8]) {
        let n = self.map.len();
        let p = &self.log_polar_planes[camera.index()];
        (&p[..n], &p[n..2 * n], &p[2 * n..])
    }
    /// The last cleaned mask of class `class` in a camera (`wedges × rings`, 0/1).
    pub fn mask(&self, camera: Side, class: usize) -> &[u8] {
        let n = self.map.len();
        &self.masks[camera.index()][class * n..(class + 1) * n]
    }
    pub fn result(&self) -> &StereoResult {
        &self.result
    }

    /// One stereo step on two valid views (see [`Self::step_frames`]).
    pub fn step(
        &mut self,
        left: ImageView<'_>,
        right: ImageView<'_>,
        left_pose: &Isometry3<f64>,
        right_pose: &Isometry3<f64>,
        intrinsics: &StereoIntrinsics,
    ) -> &StereoResult {
        self.step_frames(Ok(left), Ok(right), left_pose, right_pose, intrinsics)
    }

    /// One stereo step; either image may already have failed validation
    /// ([`ImageView::rgb8`]). Camera poses are camera → root frame.
    pub fn step_frames(
        &mut self,
        left: Result<ImageView<'_>, ImageError>,
        right: Result<ImageView<'_>, ImageError>,
        left_pose: &Isometry3<f64>,
        right_pose: &Isometry3<f64>,
        intrinsics: &StereoIntrinsics,
    ) -> &StereoResult {
        let (w, h) = (self.config.image_width, self.config.image_height);
        let views = [checked_size(left, w, h), checked_size(right, w, h)];
        for cam in Side::BOTH {
            match &views[cam.index()] {
                Ok(view) => self.segment_camera(cam, view),
                Err(_) => self.blobs[cam.index()].iter_mut().for_each(|b| *b = None),
            }
        }
        if let Some((noise, rng)) = self.centroid_noise.as_mut() {
            for blob in self.blobs.iter_mut().flatten().flatten() {
                blob.centroid.x += noise.sample(rng);
                blob.centroid.y += noise.sample(rng);
            }
        }
        self.result.cycle += 1;
        self.result.left_image = views[0].as_ref().map(|_| ()).map_err(|e| *e);
        self.result.right_image = views[1].as_ref().map(|_| ()).map_err(|e| *e);
        for c in 0..self.classifiers.len() {
            self.estimate_class(c, &views, left_pose, right_pose, intrinsics);
        }
        &self.result
    }

    /// Log-polar, colour masks, open/close and biggest blob of every class in one camera.
    fn segment_camera(&mut self, cam: Side, view: &ImageView<'_>) {
        let ci = cam.index();
        let n = self.map.len();
        let (r, rest) = self.log_polar_planes[ci].split_at_mut(n);
        let (g, b) = rest.split_at_mut(n);
        self.map.sample_planes(view, r, g, b);
        for (k, class) in self.classifiers.iter().enumerate() {
            let mask = &mut self.masks[ci][k * n..(k + 1) * n];
            class.classify_planes(r, g, b, mask);
            self.morphology.open_close(mask, self.config.morphology);
            self.blobs[ci][k] = self.components.biggest_blob(mask, &self.weights, self.config.min_blob_area_px2);
        }
    }

    fn estimate_class(
        &mut self,
        c: usize,
        views: &[Result<ImageView<'_>, ImageError>; 2],
        left_pose: &Isometry3<f64>,
        right_pose: &Isometry3<f64>,
        intrinsics: &StereoIntrinsics,
    ) {
        let (left, right) = (self.blobs[0][c], self.blobs[1][c]);
        let mut stereo = None;
        let mut cue = None;
        let status = match (views, left, right) {
            ([Err(error), _], _, _) => ObjectStatus::BadImage { camera: Side::Left, error: *error },
            ([_, Err(error)], _, _) => ObjectStatus::BadImage { camera: Side::Right, error: *error },
            (_, None, None) => ObjectStatus::NotSeen,
            (_, Some(_), None) => ObjectStatus::SeenOneCamera(Side::Left),
            (_, None, Some(_)) => ObjectStatus::SeenOneCamera(Side::Right),
            ([Ok(lv), Ok(rv)], Some(l), Some(r)) => {
                match triangulate(left_pose, &l.centroid, right_pose, &r.centroid, intrinsics) {
                    Err(e) => ObjectStatus::NoTriangulation(e),
                    Ok(sp) => {
                        stereo = Some(sp);
                        let (status, check) =
                            self.check_triangulation(c, Stereo::new(lv, rv), Stereo::new(l, r), &sp, intrinsics);
                        cue = check;
                        status
                    }
                }
            }
        };
        if !matches!(status, ObjectStatus::Ok | ObjectStatus::CueDisagreement { .. }) {
            // lost or unusable: the next triangulated frame is checked again
            self.memory[c].verified = false;
        }
        let position = match (status, stereo) {
            (ObjectStatus::Ok, Some(sp)) => {
                self.memory[c].last_agreed = Some((sp.position, self.result.cycle));
                PositionEstimate::Fresh(sp.position)
            }
            _ => match self.memory[c].last_agreed {
                Some((position, at)) => PositionEstimate::Held { position, age_cycles: self.result.cycle - at },
                None => PositionEstimate::Unknown,
            },
        };
        let confidence = match (position, stereo) {
            (PositionEstimate::Fresh(_), Some(sp)) => self.confidence(&sp, Stereo::new(left, right), intrinsics),
            _ => 0.0,
        };
        let retinal_error_px = right.map(|b| b.centroid - intrinsics.right.principal_point());
        let est = &mut self.result.classes[c];
        est.left = left;
        est.right = right;
        est.fixated = retinal_error_px.is_some_and(|e| e.norm() < self.config.fixation_threshold_px);
        est.retinal_error_px = retinal_error_px;
        est.stereo = stereo;
        est.cue = cue;
        est.status = status;
        est.position = position;
        est.confidence = confidence;
    }

    /// A triangulated class: refused when the rays pass far apart; otherwise checked by
    /// the size cue when a check is due (never verified, implausible blob areas, or every
    /// `every_n_cycles`).
    fn check_triangulation(
        &mut self,
        c: usize,
        views: Stereo<&ImageView<'_>>,
        blobs: Stereo<Blob>,
        sp: &StereoPoint,
        intrinsics: &StereoIntrinsics,
    ) -> (ObjectStatus, Option<(SizeCheck, SizeCheck)>) {
        if sp.ray_gap_m > self.config.max_ray_gap_m {
            return (ObjectStatus::CamerasDisagree { ray_gap_m: sp.ray_gap_m }, None);
        }
        let Some(size) = self.config.classes[c].known_size else {
            self.memory[c].verified = true;
            return (ObjectStatus::Ok, None);
        };
        let plausible = self.size_plausible(&size, blobs, sp, intrinsics);
        let memory = &mut self.memory[c];
        let due =
            !memory.verified || !plausible || memory.cycles_since_check + 1 >= self.config.verification.every_n_cycles;
        if !due {
            memory.cycles_since_check += 1;
            return (ObjectStatus::Ok, None);
        }
        let cfg = &self.config.verification;
        let class = &self.classifiers[c];
        let lc =
            check_blob_size(views.left, class, &size, &blobs.left.centroid, sp.depth_left_m, &intrinsics.left, cfg);
        let rc =
            check_blob_size(views.right, class, &size, &blobs.right.centroid, sp.depth_right_m, &intrinsics.right, cfg);
        memory.cycles_since_check = 0;
        memory.verified = lc.agrees && rc.agrees;
        let status = if memory.verified {
            ObjectStatus::Ok
        } else {
            ObjectStatus::CueDisagreement {
                fill: lc.fill.min(rc.fill),
                concentration: lc.concentration.min(rc.concentration),
            }
        };
        (status, Some((lc, rc)))
    }

    /// Cheap per-cycle plausibility: blob areas against the known size at the triangulated
    /// depth, `area · z² / (f_x f_y w h)` within the verification's fill range.
    fn size_plausible(
        &self,
        size: &KnownSize,
        blobs: Stereo<Blob>,
        sp: &StereoPoint,
        intrinsics: &StereoIntrinsics,
    ) -> bool {
        let cfg = &self.config.verification;
        [
            (blobs.left.area_px2, sp.depth_left_m, &intrinsics.left),
            (blobs.right.area_px2, sp.depth_right_m, &intrinsics.right),
        ]
        .iter()
        .all(|&(area, z, i)| {
            let ratio = area * z * z / (i.fx * i.fy * size.width_m * size.height_m);
            ratio >= cfg.min_fill && ratio <= cfg.max_fill
        })
    }

    /// Confidence of a fresh position: small ray gap, blobs near the image centres (acuity).
    fn confidence(&self, sp: &StereoPoint, blobs: Stereo<Option<Blob>>, intrinsics: &StereoIntrinsics) -> f64 {
        let ecc = |b: &Option<Blob>, i: &PinholeCamera| b.map_or(0.0, |b| (b.centroid - i.principal_point()).norm());
        let e = ecc(&blobs.left, &intrinsics.left).max(ecc(&blobs.right, &intrinsics.right));
        let gap_term = (1.0 - sp.ray_gap_m / self.config.max_ray_gap_m).clamp(0.0, 1.0);
        let acuity_term = 1.0 / (1.0 + (e / self.config.confidence_eccentricity_px).powi(2));
        gap_term * acuity_term
    }
}
