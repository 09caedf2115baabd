//! Shared by the integration tests and the benchmark: the rendered stereo set of
//! `tests/data/stereo/` (made by `tests/peers/render_stereo_set.py`) and the default config.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use cds_reach::types::PinholeCamera;
use cds_reach::vision::triangulation::StereoIntrinsics;
use cds_reach::vision::{ImageView, StereoPipeline, StereoPipelineConfig};
use nalgebra::{Isometry3, Matrix3, Point2, Point3, Rotation3, Translation3, UnitQuaternion};

pub const CONFIG_YAML: &str = include_str!("../../config/vision_pipeline.yaml");

pub fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/stereo")
}

pub fn config() -> StereoPipelineConfig {
    StereoPipelineConfig::from_yaml(CONFIG_YAML).expect("config/vision_pipeline.yaml")
}

pub fn pipeline() -> StereoPipeline {
    StereoPipeline::new(config()).expect("pipeline")
}

#[derive(Debug, Clone)]
pub struct GroundTruth {
    pub label: String,
    pub position: Point3<f64>,
    pub projected_left: Point2<f64>,
    pub projected_right: Point2<f64>,
    pub distance_right_m: f64,
    pub fully_visible: bool,
    /// Exact silhouette centroid per camera (MuJoCo segmentation rendering), if visible.
    pub silhouette_left: Option<Point2<f64>>,
    pub silhouette_right: Option<Point2<f64>>,
    /// The silhouette centroids triangulated: what a perfect blob detector would report.
    pub silhouette_point: Option<Point3<f64>>,
}

pub struct Pair {
    pub name: String,
    pub fixated_object: Option<String>,
    pub left: Vec<u8>,
    pub right: Vec<u8>,
    pub left_pose: Isometry3<f64>,
    pub right_pose: Isometry3<f64>,
    pub objects: Vec<GroundTruth>,
}

impl Pair {
    pub fn left_view(&self) -> ImageView<'_> {
        ImageView::packed(320, 240, &self.left).expect("left view")
    }
    pub fn right_view(&self) -> ImageView<'_> {
        ImageView::packed(320, 240, &self.right).expect("right view")
    }
    pub fn truth(&self, label: &str) -> &GroundTruth {
        self.objects.iter().find(|o| o.label == label).expect("label in pairs.json")
    }
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().expect("number")
}

fn point2(v: &serde_json::Value) -> Point2<f64> {
    Point2::new(f(&v[0]), f(&v[1]))
}

fn pose(cam: &serde_json::Value) -> Isometry3<f64> {
    let p = &cam["position"];
    let r = &cam["rotation"];
    let m = Matrix3::from_fn(|i, j| f(&r[i][j]));
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix(&m));
    Isometry3::from_parts(Translation3::new(f(&p[0]), f(&p[1]), f(&p[2])), q)
}

fn load_png(path: &Path) -> Vec<u8> {
    let img = image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).to_rgb8();
    assert_eq!(img.dimensions(), (320, 240), "{}", path.display());
    img.into_raw()
}

/// The intrinsics and all pairs of `pairs.json`.
pub fn load_pairs() -> (StereoIntrinsics, Vec<Pair>) {
    let dir = data_dir();
    let text = std::fs::read_to_string(dir.join("pairs.json")).expect("tests/data/stereo/pairs.json");
    let json: serde_json::Value = serde_json::from_str(&text).expect("pairs.json");
    let i = &json["intrinsics"];
    let intrinsics = StereoIntrinsics::same(PinholeCamera {
        width: 320,
        height: 240,
        fx: f(&i["fx"]),
        fy: f(&i["fy"]),
        cx: f(&i["cx"]),
        cy: f(&i["cy"]),
    });
    let pairs = json["pairs"]
        .as_array()
        .expect("pairs")
        .iter()
        .map(|p| {
            let cams = &p["cameras"];
            let objects = p["objects"]
                .as_object()
                .expect("objects")
                .iter()
                .map(|(label, o)| GroundTruth {
                    label: label.clone(),
                    position: {
                        let q = &o["position"];
                        Point3::new(f(&q[0]), f(&q[1]), f(&q[2]))
                    },
                    projected_left: point2(&o["projected"]["left"]),
                    projected_right: point2(&o["projected"]["right"]),
                    distance_right_m: f(&o["distance_right_m"]),
                    fully_visible: o["fully_visible"].as_bool().expect("bool"),
                    silhouette_left: o["silhouette"]["left"].get("centroid").map(point2),
                    silhouette_right: o["silhouette"]["right"].get("centroid").map(point2),
                    silhouette_point: o["silhouette_point"]
                        .as_array()
                        .map(|q| Point3::new(f(&q[0]), f(&q[1]), f(&q[2]))),
                })
                .collect();
            Pair {
                name: p["name"].as_str().expect("name").to_string(),
                fixated_object: p["fixated_object"].as_str().map(str::to_string),
                left: load_png(&dir.join(cams["left"]["image"].as_str().expect("image"))),
                right: load_png(&dir.join(cams["right"]["image"].as_str().expect("image"))),
                left_pose: pose(&cams["left"]),
                right_pose: pose(&cams["right"]),
                objects,
            }
        })
        .collect();
    (intrinsics, pairs)
}
