//! `/planner/markers`: the plan as RViz / Foxglove markers (visualization_msgs/MarkerArray,
//! root frame). One array per plan: DELETEALL first (the markers of the previous plan
//! vanish), then one CYLINDER per object (the cylinder the tagging checks; red for a tagged
//! obstacle, grey for an untagged one, green for the target), one SPHERE per via point and
//! one LINE_STRIP of the predicted palm path.

use crate::msgs::builtin_interfaces::Time;
use crate::msgs::geometry_msgs::{Point, Pose, Vector3};
use crate::msgs::std_msgs::{ColorRGBA, Header};
use crate::msgs::visualization_msgs::{Marker, MarkerArray};
use crate::nodes::forward_planner::core::{Plan, PlannedObject};
use crate::plan::CollisionKind;
use crate::robot::names;

/// Marker namespaces (RViz lists and toggles them separately).
pub const NS_OBJECTS: &str = "objects";
pub const NS_VIA_POINTS: &str = "via_points";
pub const NS_PATH: &str = "predicted_path";

pub const COLOUR_TAGGED: ColorRGBA = ColorRGBA::new(0.9, 0.15, 0.1, 0.5);
pub const COLOUR_UNTAGGED: ColorRGBA = ColorRGBA::new(0.6, 0.6, 0.6, 0.4);
pub const COLOUR_TARGET: ColorRGBA = ColorRGBA::new(0.1, 0.8, 0.2, 0.5);
pub const COLOUR_VIA_POINT: ColorRGBA = ColorRGBA::new(1.0, 0.6, 0.0, 0.9);
/// A via point already passed.
pub const COLOUR_VIA_POINT_PASSED: ColorRGBA = ColorRGBA::new(1.0, 0.6, 0.0, 0.35);
pub const COLOUR_PATH: ColorRGBA = ColorRGBA::new(0.2, 0.4, 1.0, 1.0);

/// Diameter of a via point's sphere (m).
pub const VIA_POINT_DIAMETER: f64 = 0.02;
/// Width of the predicted path's line (m).
pub const PATH_WIDTH: f64 = 0.004;

fn marker(stamp: Time, ns: &str, id: usize, kind: i32) -> Marker {
    Marker {
        header: Header::new(stamp, names::ROOT),
        ns: ns.to_string(),
        id: i32::try_from(id).unwrap_or(i32::MAX),
        r#type: kind,
        action: Marker::ADD,
        // identity orientation (w = 1): RViz refuses a zero quaternion
        pose: Pose::default(),
        ..Default::default()
    }
}

fn object_colour(plan: &Plan, object: &PlannedObject) -> ColorRGBA {
    if object.target {
        return COLOUR_TARGET;
    }
    let tagged = plan.tags.iter().any(|t| t.label == object.label && t.kind != CollisionKind::None);
    if tagged {
        COLOUR_TAGGED
    } else {
        COLOUR_UNTAGGED
    }
}

/// The markers of `plan`: DELETEALL, the objects, the via points, the predicted path.
pub fn markers(plan: &Plan, stamp: Time) -> MarkerArray {
    let mut markers = Vec::with_capacity(2 + plan.objects.len() + plan.tags.len());
    markers.push(Marker { action: Marker::DELETEALL, ..marker(stamp, "", 0, Marker::ARROW) });
    for (i, o) in plan.objects.iter().enumerate() {
        let c = &o.cylinder;
        let mut m = marker(stamp, NS_OBJECTS, i, Marker::CYLINDER);
        // RViz's cylinder stands along z, centred on the pose: the volume centre.
        m.pose.position = Point::from(c.centre);
        m.scale = Vector3 { x: 2.0 * c.radius, y: 2.0 * c.radius, z: c.height };
        m.color = object_colour(plan, o);
        m.text = o.label.clone();
        markers.push(m);
    }
    let via_points = plan.tags.iter().filter_map(|t| t.via_point.map(|v| (t, v)));
    for (i, (tag, via)) in via_points.enumerate() {
        let mut m = marker(stamp, NS_VIA_POINTS, i, Marker::SPHERE);
        m.pose.position = Point::from(via);
        m.scale = Vector3 { x: VIA_POINT_DIAMETER, y: VIA_POINT_DIAMETER, z: VIA_POINT_DIAMETER };
        m.color = if tag.passed { COLOUR_VIA_POINT_PASSED } else { COLOUR_VIA_POINT };
        m.text = tag.label.clone();
        markers.push(m);
    }
    let mut path = marker(stamp, NS_PATH, 0, Marker::LINE_STRIP);
    path.scale = Vector3 { x: PATH_WIDTH, y: 0.0, z: 0.0 };
    path.color = COLOUR_PATH;
    path.points = plan.predicted_path.iter().map(|p| Point::from(*p)).collect();
    markers.push(path);
    MarkerArray { markers }
}

#[cfg(test)]
mod tests {
    use nalgebra::Point3;

    use super::*;
    use crate::nodes::forward_planner::core::{PlannerCore, PlannerInputs, PlannerSettings, SeenObject, Tag};
    use crate::plan::GraspChoice;
    use crate::plan::{ArmModel, ObjectCylinder, PassSide, TaggingParams};
    use crate::robot::grasp::Grasp;

    fn cylinder(x: f64, y: f64, z: f64, radius: f64, height: f64) -> ObjectCylinder {
        ObjectCylinder { centre: Point3::new(x, y, z), radius, height }
    }

    fn tag(label: &str, kind: CollisionKind, via: Option<Point3<f64>>) -> Tag {
        Tag {
            label: label.into(),
            kind,
            side: via.map(|_| PassSide::Anterior),
            position: Point3::origin(),
            via_point: via,
            clearance: 0.0,
            passed: false,
        }
    }

    fn hand_made_plan() -> Plan {
        Plan {
            tags: vec![
                tag("obstacle", CollisionKind::Certain, Some(Point3::new(-0.32, 0.0, 0.06))),
                tag("far", CollisionKind::None, None),
            ],
            predicted_path: vec![
                Point3::new(-0.25, 0.12, 0.05),
                Point3::new(-0.26, 0.0, 0.05),
                Point3::new(-0.25, -0.1, 0.06),
            ],
            grasp_pose: Point3::new(-0.22, -0.06, 0.02),
            grasp: GraspChoice { azimuth: 0.0, grasp: Grasp::default(), fit: None },
            objects: vec![
                PlannedObject {
                    label: "target".into(),
                    target: true,
                    cylinder: cylinder(-0.25, -0.1, 0.06, 0.02, 0.12),
                },
                PlannedObject {
                    label: "obstacle".into(),
                    target: false,
                    cylinder: cylinder(-0.25, 0.0, 0.06, 0.045, 0.17),
                },
                PlannedObject { label: "far".into(), target: false, cylinder: cylinder(-0.4, 0.0, 0.06, 0.045, 0.17) },
            ],
        }
    }

    #[test]
    fn one_deleteall_then_objects_via_points_and_the_path() {
        let plan = hand_made_plan();
        let stamp = Time { sec: 3, nanosec: 5 };
        let a = markers(&plan, stamp);
        assert_eq!(a.markers.len(), 1 + 3 + 1 + 1);
        assert_eq!(a.markers[0].action, Marker::DELETEALL);
        assert!(a.markers.iter().all(|m| m.header.frame_id == "root_link" && m.header.stamp == stamp));
        assert!(a.markers[1..].iter().all(|m| m.action == Marker::ADD && m.pose.orientation.w == 1.0));

        let cylinders: Vec<&Marker> = a.markers.iter().filter(|m| m.r#type == Marker::CYLINDER).collect();
        assert_eq!(cylinders.len(), 3);
        for (m, o) in cylinders.iter().zip(&plan.objects) {
            let c = &o.cylinder;
            assert_eq!(m.ns, NS_OBJECTS);
            assert_eq!((m.scale.x, m.scale.y, m.scale.z), (2.0 * c.radius, 2.0 * c.radius, c.height));
            assert_eq!(m.pose.position, Point::from(c.centre), "the pose is the cylinder's middle");
        }
        assert_eq!(
            cylinders.iter().map(|m| m.color).collect::<Vec<_>>(),
            [COLOUR_TARGET, COLOUR_TAGGED, COLOUR_UNTAGGED]
        );
        let ids: Vec<i32> = cylinders.iter().map(|m| m.id).collect();
        assert_eq!(ids, [0, 1, 2]);

        let spheres: Vec<&Marker> = a.markers.iter().filter(|m| m.r#type == Marker::SPHERE).collect();
        assert_eq!(spheres.len(), 1);
        assert_eq!(spheres[0].pose.position, Point::new(-0.32, 0.0, 0.06));
        assert_eq!(spheres[0].ns, NS_VIA_POINTS);

        let path = a.markers.last().expect("path marker");
        assert_eq!(path.r#type, Marker::LINE_STRIP);
        let want: Vec<Point> = plan.predicted_path.iter().map(|p| Point::from(*p)).collect();
        assert_eq!(path.points, want);
        assert!(path.scale.x > 0.0);
    }

    struct AlwaysReachable;
    impl ArmModel for AlwaysReachable {
        fn check(&self, _: &Point3<f64>) -> Result<(), f64> {
            Ok(())
        }
    }

    #[test]
    fn from_a_real_plan_the_cylinders_are_the_grown_ones_the_tagging_checks() {
        let margin = 0.025;
        let settings =
            PlannerSettings { tagging: TaggingParams { margin, ..Default::default() }, ..Default::default() };
        let mut p = PlannerCore::new(
            settings,
            crate::nodes::forward_planner::prediction::tests::starter_predictor(),
            AlwaysReachable,
        );
        let object = |label: &str, x: f64, y: f64| SeenObject {
            label: label.into(),
            centre: Point3::new(x, y, 0.0),
            radius: 0.0125,
            height: 0.1,
        };
        let objects = [object("target", -0.25, -0.10), object("obstacle", -0.25, 0.0), object("far", -0.45, 0.0)];
        let inputs =
            PlannerInputs { objects: &objects, palm: Some(Point3::new(-0.25, 0.125, 0.0)), ..Default::default() };
        let plan = p.step(&inputs).expect("plan").plan.expect("a plan");
        let a = markers(&plan, Time::default());
        let via_points = plan.tags.iter().filter(|t| t.via_point.is_some()).count();
        assert_eq!(via_points, 1, "{:?}", plan.tags);
        assert_eq!(a.markers.len(), 1 + objects.len() + via_points + 1);

        let cylinder = |label: &str| {
            a.markers.iter().find(|m| m.r#type == Marker::CYLINDER && m.text == label).expect("cylinder of label")
        };
        let obstacle = cylinder("obstacle");
        assert!((obstacle.scale.x - 2.0 * (0.0125 + margin)).abs() < 1e-12);
        assert!((obstacle.scale.y - obstacle.scale.x).abs() < 1e-12);
        assert!((obstacle.scale.z - (0.1 + 2.0 * margin)).abs() < 1e-12);
        assert_eq!(obstacle.pose.position.z, 0.0);
        assert_eq!(obstacle.color, COLOUR_TAGGED);
        assert_eq!(cylinder("far").color, COLOUR_UNTAGGED);
        let target = cylinder("target");
        assert_eq!(target.color, COLOUR_TARGET);
        assert!((target.scale.x - 0.025).abs() < 1e-12 && (target.scale.z - 0.1).abs() < 1e-12);

        let via = plan.tags.iter().find_map(|t| t.via_point).expect("via point");
        let sphere = a.markers.iter().find(|m| m.r#type == Marker::SPHERE).expect("sphere");
        assert_eq!(sphere.pose.position, Point::from(via));
        let path = a.markers.last().expect("path");
        assert_eq!(path.points.len(), plan.predicted_path.len());
        assert!(path.points.iter().zip(&plan.predicted_path).all(|(a, b)| *a == Point::from(*b)));
    }
}
