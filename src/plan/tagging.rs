//! Obstacle tagging (seed 002 §3.2 end, §3.3), and the geometry of the via and approach
//! points ([`super::via_points`]).
//!
//! Given the palm path predicted by the reach dynamical system and the objects on the table, each object
//! other than the grasp target is tagged as a CERTAIN, LIKELY or no collision, and for a tagged object the
//! side on which the hand should pass it and the via point (intermediary target) that makes it do so.
//!
//! # Frame and conventions
//!
//! Everything is in the iCub root frame, in metres: x points backward (toward the body's back), y to the
//! robot's right, z up. The coronal plane of the body is x = 0 and the hand works in front of it, at x < 0.
//! *Anterior* means away from the body (−x), *ventral* toward the body (+x).
//!
//! # The geometry, written once
//!
//! * Every object is enclosed in an upright cylinder (axis along z) of centre c, radius r and height h. It is
//!   grown by the margin m in both directions: radius r + m and half-height h/2 + m (so the height grows by
//!   2m, one m at the top and one at the bottom). The palm is a point.
//! * **Certain**: a segment [p_i, p_{i+1}] of the predicted palm path meets the grown cylinder.
//! * **Likely** (only if not certain): the grown cylinder meets the ruled surface swept by the forearm, between
//!   the path and the coronal plane. With p' = (0, p.y, p.z) the projection of p onto x = 0, each pair of
//!   path points gives the quad p_i, p_{i+1}, p'_{i+1}, p'_i, tested as the two triangles
//!   (p_i, p_{i+1}, p'_{i+1}) and (p_i, p'_{i+1}, p'_i).
//! * **Closest approach**: horizontal (x-y) distances only. `closest_path_index` is the path point nearest
//!   the cylinder axis; `clearance` is the least horizontal distance from the polyline (its segments, not
//!   just its points) to the axis, and x_path is the x of the polyline point where that least distance is
//!   reached.
//! * **Side**: with Δ = c.x − x_path, a certain collision is passed ventrally when Δ < −τ (the obstacle lies
//!   beyond the path, away from the body) and anteriorly otherwise: the obstacle lies between the body and
//!   the path (Δ > τ), or within the tie band |Δ| ≤ τ, where most subjects went anterior. A likely collision
//!   is always passed anteriorly.
//! * **Via point**: v = c − d·x̂ when anterior, v = c + d·x̂ when ventral, d being the safety distance from
//!   the palm centre to the obstacle centre (seed 002 line 400), at the height c.z + h/2 + u, u above the
//!   obstacle's top. The paper leaves the height open; the robot's forearm runs back from the wrist at
//!   about the palm's height, 5–12 cm behind the palm and 2–6 cm to its right, so at d = 0.071 m in front
//!   of an obstacle it lies level with it and at the palm's height it touched its side in every random
//!   scene (MuJoCo, session 4). Above the top by u = 4 cm it passes over it.
//! * **Approach point** (after a via point): the straight way on from the via point v to the grasp pose g
//!   may cut back through the grown cylinder it was passed around (g lies beside the target, and a target
//!   near the obstacle puts g level with it in x). Then the palm first goes to a = (v.x, g.y, v.z): level
//!   with the via point, so still d from the obstacle along x and above it, and in line with the grasp
//!   pose, which it then reaches along x. Not in the paper, whose human hands pass an obstacle and close in
//!   on the target in one movement; the robot hand's grasp has one approach direction (the pre-grasp pose
//!   of grasp planning), and without it the palm met the obstacle in every random scene with one.
//!   The planner also takes it when the palm's way is clear but the arm's is not (the forearm, trailing
//!   over the obstacle as the palm comes down from the via point: `core`).
//!
//! Bounding boxes cull the segment and triangle tests before the exact parry queries; nothing is allocated
//! except the returned vector.

use nalgebra::Point3;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::Segment;

use super::passing::{PassSide, TaggingParams};
use super::shape::{Grown, ObjectCylinder};
use super::via_points::via_point;

/// How an object threatens the reach.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CollisionKind {
    /// Neither the palm path nor the forearm sweep meets the grown cylinder.
    None,
    /// The palm path enters the grown cylinder.
    Certain,
    /// The palm path misses it, but the forearm sweep between the path and the body meets it.
    Likely,
}

/// The tag of one non-target object.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObstacleTag {
    /// Index of the object in the input slice.
    pub object: usize,
    pub kind: CollisionKind,
    /// Side of passing; `None` when `kind` is [`CollisionKind::None`].
    pub side: Option<PassSide>,
    /// Intermediary target for the palm; `None` when `kind` is [`CollisionKind::None`].
    pub via_point: Option<Point3<f64>>,
    /// Index of the path point horizontally nearest the cylinder axis (the hand preshape is taken there).
    pub closest_path_index: usize,
    /// Least horizontal distance from the path polyline to the cylinder axis, in metres.
    pub clearance: f64,
}

impl ObstacleTag {
    /// Leaves the object untagged (no collision counted, no side, no via point), as a reach
    /// made without avoidance would.
    pub fn ignore(&mut self) {
        self.kind = CollisionKind::None;
        self.side = None;
        self.via_point = None;
    }
}

/// Invalid input to [`tag_objects`].
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TaggingError {
    #[error("the palm path has {len} point(s); at least 2 are needed")]
    PathTooShort { len: usize },
    #[error("palm path point {index} has a non-finite coordinate")]
    NonFinitePathPoint { index: usize },
    #[error("object {index} has a non-finite centre, radius or height")]
    NonFiniteObject { index: usize },
    #[error("object {index} has a non-positive radius ({radius})")]
    NonPositiveRadius { index: usize, radius: f64 },
    #[error("object {index} has a non-positive height ({height})")]
    NonPositiveHeight { index: usize, height: f64 },
    #[error("margin must be finite and non-negative, got {0}")]
    InvalidMargin(f64),
    #[error("safety distance must be finite and non-negative, got {0}")]
    InvalidSafetyDistance(f64),
    #[error("tie band must be finite and non-negative, got {0}")]
    InvalidTieBand(f64),
    #[error("pass height must be finite and non-negative, got {0}")]
    InvalidPassHeight(f64),
    #[error("target index {target} is out of range for {len} object(s)")]
    TargetOutOfRange { target: usize, len: usize },
}

/// Tags every object except `target` against the predicted palm `path` (which ends at the target).
///
/// Returns one [`ObstacleTag`] per non-target object, in object order. See the module doc for the geometry.
pub fn tag_objects(
    path: &[Point3<f64>],
    objects: &[ObjectCylinder],
    target: Option<usize>,
    params: &TaggingParams,
) -> Result<Vec<ObstacleTag>, TaggingError> {
    validate(path, objects, target, params)?;
    let count = objects.len() - usize::from(target.is_some());
    let mut tags = Vec::with_capacity(count);
    for (index, object) in objects.iter().enumerate() {
        if Some(index) == target {
            continue;
        }
        let grown = Grown::new(object, params.margin);
        let (closest_path_index, clearance, path_x) = closest_approach(path, &object.centre);
        let (kind, side) = if grown.meets_path(path) {
            let ventral = object.centre.x - path_x < -params.tie_band;
            (CollisionKind::Certain, Some(if ventral { PassSide::Ventral } else { PassSide::Anterior }))
        } else if grown.meets_sweep(path) {
            (CollisionKind::Likely, Some(PassSide::Anterior))
        } else {
            (CollisionKind::None, None)
        };
        let via_point = side.map(|side| via_point(object, side, params));
        tags.push(ObstacleTag { object: index, kind, side, via_point, closest_path_index, clearance });
    }
    Ok(tags)
}

/// The tagged (certain or likely) obstacle met first along the path: lowest `closest_path_index`, then
/// lowest object index.
pub fn first_obstacle(tags: &[ObstacleTag]) -> Option<&ObstacleTag> {
    tags.iter().filter(|tag| tag.kind != CollisionKind::None).min_by_key(|tag| (tag.closest_path_index, tag.object))
}

fn validate(
    path: &[Point3<f64>],
    objects: &[ObjectCylinder],
    target: Option<usize>,
    params: &TaggingParams,
) -> Result<(), TaggingError> {
    let finite_non_negative = |v: f64| v.is_finite() && v >= 0.0;
    if !finite_non_negative(params.margin) {
        return Err(TaggingError::InvalidMargin(params.margin));
    }
    if !finite_non_negative(params.safety_distance) {
        return Err(TaggingError::InvalidSafetyDistance(params.safety_distance));
    }
    if !finite_non_negative(params.tie_band) {
        return Err(TaggingError::InvalidTieBand(params.tie_band));
    }
    if !finite_non_negative(params.pass_height) {
        return Err(TaggingError::InvalidPassHeight(params.pass_height));
    }
    if path.len() < 2 {
        return Err(TaggingError::PathTooShort { len: path.len() });
    }
    if let Some(index) = path.iter().position(|p| !p.coords.iter().all(|v| v.is_finite())) {
        return Err(TaggingError::NonFinitePathPoint { index });
    }
    for (index, o) in objects.iter().enumerate() {
        if !(o.centre.coords.iter().all(|v| v.is_finite()) && o.radius.is_finite() && o.height.is_finite()) {
            return Err(TaggingError::NonFiniteObject { index });
        }
        if o.radius <= 0.0 {
            return Err(TaggingError::NonPositiveRadius { index, radius: o.radius });
        }
        if o.height <= 0.0 {
            return Err(TaggingError::NonPositiveHeight { index, height: o.height });
        }
    }
    match target {
        Some(t) if t >= objects.len() => Err(TaggingError::TargetOutOfRange { target: t, len: objects.len() }),
        _ => Ok(()),
    }
}

/// (index of the nearest path point, clearance, x of the nearest polyline point), all measured in x-y.
fn closest_approach(path: &[Point3<f64>], centre: &Point3<f64>) -> (usize, f64, f64) {
    let flat = |p: &Point3<f64>| Point3::new(p.x, p.y, 0.0);
    let axis = flat(centre);
    let mut nearest = (0, f64::INFINITY);
    for (i, p) in path.iter().enumerate() {
        let d = (flat(p) - axis).norm_squared();
        if d < nearest.1 {
            nearest = (i, d);
        }
    }
    let mut best = (f64::INFINITY, path[0].x);
    for pair in path.windows(2) {
        let projected = Segment::new(flat(&pair[0]), flat(&pair[1])).project_local_point(&axis, true).point;
        let d = (projected - axis).norm();
        if d < best.0 {
            best = (d, projected.x);
        }
    }
    (nearest.0, best.0, best.1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::via_points::approach_point;
    use nalgebra::Vector3;

    const LINE_X: f64 = -0.25;
    const PATH_Z: f64 = 0.05;
    const HAND_Y: f64 = 0.125;
    const TARGET_Y: f64 = -0.10;
    const EPS: f64 = 1e-12;

    /// Straight path along −y at x = LINE_X, z = PATH_Z, from the hand to the target, 5 mm steps.
    fn straight_path() -> Vec<Point3<f64>> {
        let n = 46;
        (0..n)
            .map(|i| {
                let s = i as f64 / (n - 1) as f64;
                Point3::new(LINE_X, HAND_Y + s * (TARGET_Y - HAND_Y), PATH_Z)
            })
            .collect()
    }

    /// The small object of the tests (r 0.0125, h 0.105, standing on the table z = 0) at (x, y).
    fn object_at(x: f64, y: f64) -> ObjectCylinder {
        ObjectCylinder { centre: Point3::new(x, y, 0.0525), radius: 0.0125, height: 0.105 }
    }

    fn tag_one(object: ObjectCylinder) -> ObstacleTag {
        let tags = tag_objects(&straight_path(), &[object], None, &TaggingParams::default()).expect("valid input");
        assert_eq!(tags.len(), 1);
        tags[0]
    }

    /// `p` at the via points' height: 4 cm above the test object's top.
    fn over_top(p: Point3<f64>) -> Point3<f64> {
        Point3::new(p.x, p.y, 0.105 + 0.04)
    }

    fn assert_point_eq(a: Point3<f64>, b: Point3<f64>) {
        assert!((a - b).norm() < EPS, "{a:?} != {b:?}");
    }

    #[test]
    fn obstacle_on_path_is_certain_anterior_by_tie() {
        let object = object_at(LINE_X, 0.0);
        let tag = tag_one(object);
        assert_eq!(tag.kind, CollisionKind::Certain);
        assert_eq!(tag.side, Some(PassSide::Anterior));
        assert_point_eq(tag.via_point.expect("via point"), over_top(object.centre - Vector3::x() * 0.071));
        assert!(tag.clearance.abs() < EPS);
        assert_eq!(tag.closest_path_index, 25); // y = 0.125 − 25 · 0.005 = 0
    }

    #[test]
    fn obstacle_just_beyond_path_is_certain_ventral() {
        let object = object_at(LINE_X - 0.04, 0.0);
        let tag = tag_one(object);
        assert_eq!(tag.kind, CollisionKind::Certain);
        assert_eq!(tag.side, Some(PassSide::Ventral));
        assert_point_eq(tag.via_point.expect("via point"), over_top(object.centre + Vector3::x() * 0.071));
        assert!((tag.clearance - 0.04).abs() < 1e-9);
    }

    #[test]
    fn the_way_on_from_a_via_point_goes_round_the_obstacle_only_when_it_would_cut_through_it() {
        let obstacle = object_at(-0.25, 0.10);
        let via = via_point(&obstacle, PassSide::Anterior, &TaggingParams::default());
        assert_point_eq(via, Point3::new(-0.321, 0.10, 0.105 + 0.04));
        // a grasp pose level with the obstacle in x, low: the straight way cuts through its grown cylinder
        let grasp = Point3::new(-0.235, 0.03, obstacle.centre.z);
        let a = approach_point(&via, &grasp, &obstacle, 0.05).expect("an approach point");
        assert_point_eq(a, Point3::new(via.x, grasp.y, via.z));
        let clear = |p: Point3<f64>, q: Point3<f64>| !Grown::new(&obstacle, 0.05).meets_path(&[p, q]);
        assert!(clear(via, a) && clear(a, grasp), "both legs of the way round are clear");
        // a grasp pose beyond the via point, away from the obstacle: straight on
        let far = Point3::new(-0.36, -0.05, obstacle.centre.z);
        assert_eq!(approach_point(&via, &far, &obstacle, 0.05), None);
    }

    #[test]
    fn obstacle_between_body_and_path_is_likely_anterior() {
        let object = object_at(LINE_X + 0.10, 0.0);
        let tag = tag_one(object);
        assert_eq!(tag.kind, CollisionKind::Likely);
        assert_eq!(tag.side, Some(PassSide::Anterior));
        assert_point_eq(tag.via_point.expect("via point"), over_top(object.centre - Vector3::x() * 0.071));
    }

    #[test]
    fn obstacle_far_beyond_path_is_none() {
        let tag = tag_one(object_at(LINE_X - 0.15, 0.0));
        assert_eq!(tag.kind, CollisionKind::None);
        assert_eq!(tag.side, None);
        assert_eq!(tag.via_point, None);
        assert!((tag.clearance - 0.15).abs() < 1e-9);
    }

    #[test]
    fn target_is_never_tagged() {
        let path = straight_path();
        let objects = [object_at(LINE_X, 0.0), object_at(LINE_X, TARGET_Y)];
        let tags = tag_objects(&path, &objects, Some(1), &TaggingParams::default()).expect("valid input");
        assert_eq!(tags.len(), 1);
        assert_eq!(tags[0].object, 0);
        // Without the target marked, the same object is a certain collision: the path ends inside it.
        let untargeted = tag_objects(&path, &objects, None, &TaggingParams::default()).expect("valid input");
        assert_eq!(untargeted[1].kind, CollisionKind::Certain);
    }

    #[test]
    fn obstacle_high_above_path_is_none() {
        let mut object = object_at(LINE_X, 0.0);
        object.centre.z += 0.5;
        let tag = tag_one(object);
        assert_eq!(tag.kind, CollisionKind::None);
        assert_eq!(tag.via_point, None);
    }

    #[test]
    fn margin_grows_the_height_too() {
        // Top of the object 3 cm below the path: inside the margin above it.
        let mut object = object_at(LINE_X, 0.0);
        object.centre.z = PATH_Z - 0.03 - 0.5 * object.height;
        assert_eq!(tag_one(object).kind, CollisionKind::Certain);
    }

    #[test]
    fn both_triangles_of_a_sweep_quad_count() {
        // One segment: the quad is split along its diagonal from the hand to the body end of the target.
        let path = [Point3::new(LINE_X, HAND_Y, PATH_Z), Point3::new(LINE_X, TARGET_Y, PATH_Z)];
        let params = TaggingParams::default();
        // Near the target end: only (p_0, p_1, p'_1) holds it. Near the body at the hand end: only (p_0, p'_1, p'_0).
        for object in [object_at(-0.15, -0.08), object_at(-0.10, 0.10)] {
            let tags = tag_objects(&path, &[object], None, &params).expect("valid input");
            assert_eq!(tags[0].kind, CollisionKind::Likely, "{object:?}");
        }
    }

    #[test]
    fn bad_input_is_an_error() {
        let params = TaggingParams::default();
        let objects = [object_at(LINE_X, 0.0)];
        let mut path = straight_path();
        path[3].y = f64::NAN;
        assert_eq!(tag_objects(&path, &objects, None, &params), Err(TaggingError::NonFinitePathPoint { index: 3 }));
        let short = [Point3::new(LINE_X, 0.0, PATH_Z)];
        assert_eq!(tag_objects(&short, &objects, None, &params), Err(TaggingError::PathTooShort { len: 1 }));
        let path = straight_path();
        let flat = [object_at(LINE_X, 0.0), ObjectCylinder { height: 0.0, ..object_at(LINE_X, 0.0) }];
        assert_eq!(
            tag_objects(&path, &flat, None, &params),
            Err(TaggingError::NonPositiveHeight { index: 1, height: 0.0 })
        );
        let thin = [ObjectCylinder { radius: -0.01, ..object_at(LINE_X, 0.0) }];
        assert_eq!(
            tag_objects(&path, &thin, None, &params),
            Err(TaggingError::NonPositiveRadius { index: 0, radius: -0.01 })
        );
        let nan_object = [ObjectCylinder { radius: f64::NAN, ..object_at(LINE_X, 0.0) }];
        assert_eq!(tag_objects(&path, &nan_object, None, &params), Err(TaggingError::NonFiniteObject { index: 0 }));
        let negative = TaggingParams { margin: -0.01, ..params };
        assert_eq!(tag_objects(&path, &objects, None, &negative), Err(TaggingError::InvalidMargin(-0.01)));
        assert_eq!(
            tag_objects(&path, &objects, Some(1), &params),
            Err(TaggingError::TargetOutOfRange { target: 1, len: 1 })
        );
    }

    #[test]
    fn first_obstacle_is_the_earliest_tagged_one() {
        let path = straight_path();
        // Object 0 is met late (y = −0.05), object 1 early (y = +0.05), object 2 is clear of the path.
        let objects = [object_at(LINE_X, -0.05), object_at(LINE_X, 0.05), object_at(LINE_X - 0.3, 0.1)];
        let tags = tag_objects(&path, &objects, None, &TaggingParams::default()).expect("valid input");
        assert_eq!(first_obstacle(&tags).map(|t| t.object), Some(1));
        assert_eq!(first_obstacle(&tags[2..]), None);
    }

    /// The eight obstacle positions of the human study at half scale: distances 3, 5, …, 17 cm from the
    /// table edge (toward the body), the hand-target line at 9 cm. Obstacles sit half-way between hand and
    /// target; the target object at the path end is marked as such.
    fn human_study_scene(k: usize) -> [ObjectCylinder; 2] {
        let d_k = 0.03 + 0.02 * (k - 1) as f64;
        let mid_y = 0.5 * (HAND_Y + TARGET_Y);
        [object_at(LINE_X + (0.09 - d_k), mid_y), object_at(LINE_X, TARGET_Y)]
    }

    #[test]
    fn human_study_pattern() {
        let path = straight_path();
        for margin in [0.05, 0.025] {
            let params = TaggingParams { margin, ..TaggingParams::default() };
            let mut line = format!("margin {margin}:");
            for k in 1..=8 {
                let tags = tag_objects(&path, &human_study_scene(k), Some(1), &params).expect("valid input");
                let tag = tags[0];
                line.push_str(&format!(" obs{k}={:?}/{:?}", tag.kind, tag.side));
                if k == 4 {
                    assert_eq!((tag.kind, tag.side), (CollisionKind::Certain, Some(PassSide::Anterior)));
                }
                if k == 8 && margin == 0.025 {
                    assert_eq!(tag.kind, CollisionKind::None);
                }
            }
            println!("{line}");
        }
    }

    /// Timing print only: `cargo test --release -- --ignored --nocapture timing`.
    #[test]
    #[ignore]
    fn timing() {
        use std::time::Instant;
        // ~200-point path bulging anteriorly and upward, from the hand to the target.
        let n = 200;
        let path: Vec<Point3<f64>> = (0..n)
            .map(|i| {
                let s = i as f64 / (n - 1) as f64;
                let bulge = (std::f64::consts::PI * s).sin();
                Point3::new(LINE_X - 0.03 * bulge, HAND_Y + s * (TARGET_Y - HAND_Y), PATH_Z + 0.02 * bulge)
            })
            .collect();
        let mut scene: Vec<ObjectCylinder> = (1..=8).map(|k| human_study_scene(k)[0]).collect();
        scene.push(object_at(LINE_X + 0.15, -0.05));
        scene.push(object_at(LINE_X, TARGET_Y)); // the target, index 9
        let clear = [object_at(LINE_X - 0.2, 0.0)];
        let params = TaggingParams::default();
        let cases = [
            ("1 object, certain", &scene[4..5], None),
            ("1 object, likely", &scene[8..9], None),
            ("1 object, none", &clear[..], None),
            ("1 object, certain, grazing", &scene[7..8], None),
            ("10 objects", &scene[..], Some(9)),
        ];
        for (label, objects, target) in cases {
            let runs = 2000;
            let start = Instant::now();
            for _ in 0..runs {
                let tags = tag_objects(std::hint::black_box(&path), objects, target, &params).expect("valid input");
                std::hint::black_box(tags);
            }
            let micros = start.elapsed().as_secs_f64() * 1e6 / runs as f64;
            let kinds: Vec<_> =
                tag_objects(&path, objects, target, &params).expect("valid input").iter().map(|t| t.kind).collect();
            println!("{label}, {n}-point path: {micros:.1} µs per call ({kinds:?})");
        }
    }
}
