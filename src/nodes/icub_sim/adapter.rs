//! The simulator's readings as messages, and command messages as commands. The only file
//! of this node that knows `msgs`.

use nalgebra::Vector3;

use super::commands::JointCommand;
use crate::msgs::builtin_interfaces::Time;
use crate::msgs::cds_reach_msgs::{Perturbation, SimGroundTruth};
use crate::msgs::geometry_msgs::{Pose, Transform, TransformStamped};
use crate::msgs::rosgraph_msgs::Clock;
use crate::msgs::sensor_msgs::{CameraInfo, Image, JointState};
use crate::msgs::std_msgs::{Float64MultiArray, Header, StringMsg};
use crate::msgs::tf2_msgs::TFMessage;
use crate::msgs::trajectory_msgs::JointTrajectory;
use crate::robot::link_frames::LinkTransform;
use crate::robot::{names, Part};
use crate::sim::{GroundTruth, JointReadings};
use crate::types::{PinholeCamera, Side};

fn header(t_ns: i64, frame: &str) -> Header {
    Header::new(Time::from_nanos(t_ns), frame)
}

pub fn clock(t_ns: i64) -> Clock {
    Clock { clock: Time::from_nanos(t_ns) }
}

pub fn joint_state(r: JointReadings, t_ns: i64) -> JointState {
    JointState {
        header: header(t_ns, ""),
        name: r.names.into_iter().map(str::to_string).collect(),
        position: r.position,
        velocity: r.velocity,
        effort: r.effort,
    }
}

/// An rgb8 image of an eye's frame.
pub fn image(camera: &PinholeCamera, eye: Side, rgb: &[u8], t_ns: i64) -> Image {
    Image {
        header: header(t_ns, names::camera_link(eye)),
        height: camera.height,
        width: camera.width,
        encoding: "rgb8".into(),
        is_bigendian: 0,
        step: camera.width * 3,
        data: rgb.to_vec(),
    }
}

/// `CameraInfo` of an eye camera (no distortion).
pub fn camera_info(camera: &PinholeCamera, eye: Side, t_ns: i64) -> CameraInfo {
    let (fx, fy, cx, cy) = (camera.fx, camera.fy, camera.cx, camera.cy);
    CameraInfo {
        header: header(t_ns, names::camera_link(eye)),
        height: camera.height,
        width: camera.width,
        distortion_model: "plumb_bob".into(),
        d: vec![0.0; 5],
        k: camera.k(),
        r: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        p: [fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0],
        binning_x: 0,
        binning_y: 0,
        roi: Default::default(),
    }
}

pub fn ground_truth(g: GroundTruth, t_ns: i64) -> SimGroundTruth {
    SimGroundTruth {
        header: header(t_ns, names::ROOT),
        object_names: g.object_names,
        object_poses: g.object_poses.into_iter().map(Pose::from).collect(),
        palm_pose: Pose::from(g.palm_pose),
        contacts: g.contacts.into_iter().map(|c| format!("{}|{}", c.a, c.b)).collect(),
        target_grasped: g.target_grasped,
        target_upright: g.target_upright,
        target_held: g.target_held,
        obstacle_touched: g.obstacle_touched,
        obstacle_contact_steps: g.obstacle_contact_steps,
        arm_obstacle_distance: g.arm_obstacle_distance.unwrap_or(f64::NAN),
        perturbations: g.perturbations,
        diverged: g.divergence.is_some(),
        divergence: g.divergence.unwrap_or_default(),
    }
}

/// The world frame of `/tf_static`: the simulator's world, in which `root_link` is fixed.
pub const WORLD_FRAME: &str = "world";

fn transform_stamped(parent: &str, child: &str, transform: nalgebra::Isometry3<f64>, t_ns: i64) -> TransformStamped {
    TransformStamped {
        header: header(t_ns, parent),
        child_frame_id: child.into(),
        transform: Transform::from(transform),
    }
}

/// `/tf_static`: the fixed links (the cameras' optical frames among them) and `world →
/// root_link` (MuJoCo's world is the root frame), all in one message as tf2's static
/// broadcaster latches them.
pub fn static_transforms(fixed: &[LinkTransform], t_ns: i64) -> TFMessage {
    let world = transform_stamped(WORLD_FRAME, names::ROOT, nalgebra::Isometry3::identity(), t_ns);
    let links = fixed.iter().map(|l| transform_stamped(&l.parent, &l.child, l.transform, t_ns));
    TFMessage { transforms: std::iter::once(world).chain(links).collect() }
}

/// `/tf`: the moving links at the joint states of `t_ns`, and each scene object's frame
/// (its name) in `root_link` from the simulator's poses (for views and tests; the suite's
/// nodes never read them).
pub fn transforms<'a>(
    moving: &[LinkTransform],
    objects: impl Iterator<Item = (&'a str, nalgebra::Isometry3<f64>)>,
    t_ns: i64,
) -> TFMessage {
    let links = moving.iter().map(|l| transform_stamped(&l.parent, &l.child, l.transform, t_ns));
    let objects = objects.map(|(name, pose)| transform_stamped(names::ROOT, name, pose, t_ns));
    TFMessage { transforms: links.chain(objects).collect() }
}

/// `/robot_description`: the URDF text, as robot_state_publisher latches it.
pub fn robot_description(urdf: String) -> StringMsg {
    StringMsg { data: urdf }
}

/// A command message; names without a position are dropped.
pub fn command(js: JointState) -> JointCommand {
    let n = js.name.len().min(js.position.len());
    let unpaired = js.name.len().max(js.position.len()) - n;
    let mut names = js.name;
    names.truncate(n);
    let mut positions = js.position;
    positions.truncate(n);
    JointCommand { names, positions, unpaired }
}

/// A trajectory's joint names, its points as (time_from_start [s], positions) and its stamp.
pub fn trajectory(t: JointTrajectory) -> (Vec<String>, Vec<(f64, Vec<f64>)>, i64) {
    let points = t
        .points
        .into_iter()
        .map(|p| (p.time_from_start.sec as f64 + p.time_from_start.nanosec as f64 * 1e-9, p.positions))
        .collect();
    (t.joint_names, points, t.header.stamp.to_nanos())
}

/// A forward controller's positions as a command of every joint of `part`, in
/// [`Part::joints`] order; refused unless there is one value per joint.
pub fn forward_positions(part: Part, m: Float64MultiArray) -> Result<JointCommand, String> {
    let joints = part.joints();
    if m.data.len() != joints.len() {
        return Err(format!(
            "{} values for the {} joints of {part} ({})",
            m.data.len(),
            joints.len(),
            joints.join(", ")
        ));
    }
    Ok(JointCommand { names: joints.iter().map(|j| j.to_string()).collect(), positions: m.data, unpaired: 0 })
}

/// The object and displacement of a perturbation request.
pub fn perturbation(p: &Perturbation) -> (&str, Vector3<f64>) {
    (&p.object, Vector3::new(p.displacement.x, p.displacement.y, p.displacement.z))
}
