//! Where the gaze points, from the measured joints: the right camera's optical axis (its
//! frame's z) through `urdf/icub.urdf`, at every joint state of a run.

use nalgebra::{Point3, Unit, Vector3};

use crate::msgs::sensor_msgs::JointState;
use crate::nodes::vision_segmentation::adapter::head_reading;
use crate::robot::solve::gaze::GazeKinematics;

/// The gaze at one instant (root frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GazeSample {
    /// Sim time since the run's start [s].
    pub t: f64,
    /// The right camera's centre.
    pub origin: Point3<f64>,
    /// Its optical axis.
    pub direction: Unit<Vector3<f64>>,
}

impl GazeSample {
    /// The angle between the gaze and the line of sight to `point` [rad].
    pub fn angle_to(&self, point: &Point3<f64>) -> f64 {
        angle(&self.direction, &(point - self.origin))
    }
}

/// The angle between two directions [rad] (π/2 when either is zero).
pub fn angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let (na, nb) = (a.norm(), b.norm());
    if na == 0.0 || nb == 0.0 {
        return std::f64::consts::FRAC_PI_2;
    }
    (a.dot(b) / (na * nb)).clamp(-1.0, 1.0).acos()
}

/// The gaze at each joint state that carries the torso, neck and eye joints (others are
/// skipped); `t0_ns` is the run's start on the same clock as the stamps.
pub fn gaze_track<'a>(
    states: impl IntoIterator<Item = &'a JointState>,
    kinematics: &GazeKinematics,
    t0_ns: i64,
) -> Vec<GazeSample> {
    states
        .into_iter()
        .filter_map(|js| {
            let r = head_reading(js).ok()?;
            let camera = kinematics.cameras(&r.torso, &r.head).right;
            Some(GazeSample {
                t: (r.stamp_ns - t0_ns) as f64 * 1e-9,
                origin: Point3::from(camera.translation.vector),
                direction: Unit::new_normalize(camera.rotation * Vector3::z()),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::icub::Icub;
    use crate::robot::solve::gaze::HeadJoints;

    #[test]
    fn the_gaze_of_a_fixating_head_points_at_what_it_fixates() {
        let kin = GazeKinematics::new(&Icub::load_default().unwrap()).unwrap();
        let target = Point3::new(-0.3, 0.05, -0.05);
        let torso = [0.0; 3];
        let sol = kin.fixate(&torso, &target, &HeadJoints::REST, 1e-4);
        assert!(sol.fixated);
        let camera = kin.cameras(&torso, &sol.head).right;
        let g = GazeSample {
            t: 0.0,
            origin: Point3::from(camera.translation.vector),
            direction: Unit::new_normalize(camera.rotation * Vector3::z()),
        };
        assert!(g.angle_to(&target) < 1e-3, "{}", g.angle_to(&target));
        assert!(g.angle_to(&Point3::new(-0.3, 0.15, -0.05)) > 0.1, "10 cm aside is off the gaze");
    }
}
