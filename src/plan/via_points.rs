//! The via point by which the palm passes a tagged obstacle, and the approach point after it
//! (the geometry: [`super::tagging`]'s module doc).

use nalgebra::Point3;

use super::passing::{PassSide, TaggingParams};
use super::shape::{Grown, ObjectCylinder};

/// The via point by which the palm passes `obstacle` on `side` (see the module doc).
pub fn via_point(obstacle: &ObjectCylinder, side: PassSide, params: &TaggingParams) -> Point3<f64> {
    let sign = if side == PassSide::Anterior { -1.0 } else { 1.0 };
    let c = obstacle.centre;
    Point3::new(c.x + sign * params.safety_distance, c.y, c.z + 0.5 * obstacle.height + params.pass_height)
}

/// The pre-grasp approach point on the way from the via point `via`, by which the palm passed
/// `obstacle`, to the grasp pose `grasp`, if the straight way between them enters the obstacle's
/// cylinder grown by `margin` (see the module doc); `None` when the straight way is clear.
pub fn approach_point(
    via: &Point3<f64>,
    grasp: &Point3<f64>,
    obstacle: &ObjectCylinder,
    margin: f64,
) -> Option<Point3<f64>> {
    let grown = Grown::new(obstacle, margin);
    grown.meets_path(&[*via, *grasp]).then(|| approach_point_between(via, grasp))
}

/// The approach point a = (v.x, g.y, v.z) between the via point `via` and the grasp pose
/// `grasp`, whether or not the straight way needs it.
pub fn approach_point_between(via: &Point3<f64>, grasp: &Point3<f64>) -> Point3<f64> {
    Point3::new(via.x, grasp.y, via.z)
}
