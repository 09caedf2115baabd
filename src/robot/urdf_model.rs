//! The robot model read from a URDF file with `urdf-rs`, validated and converted to
//! nalgebra types. Errors name the file and the element (`joint "r_elbow"`, ...).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::robot::error::KinError;

/// How a joint moves its child link.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis, within limits.
    Revolute,
    /// Rotation about the axis, unlimited.
    Continuous,
    /// Translation along the axis.
    Prismatic,
    /// Rigid attachment (frames, sensors, the palm).
    Fixed,
}

/// A URDF `<mimic>`: `q = multiplier * q_leader + offset`.
#[derive(Debug, Clone, PartialEq)]
pub struct MimicSpec {
    pub leader: String,
    pub multiplier: f64,
    pub offset: f64,
}

/// One joint of the model. `origin` is the child frame at q = 0 in the parent link frame.
#[derive(Debug, Clone)]
pub struct JointSpec {
    pub name: String,
    pub kind: JointKind,
    pub parent: String,
    pub child: String,
    pub origin: Isometry3<f64>,
    pub axis: Unit<Vector3<f64>>,
    /// `(lower, upper)`; `None` for fixed and continuous joints.
    pub limits: Option<(f64, f64)>,
    pub mimic: Option<MimicSpec>,
}

/// A primitive collision shape attached to a link (URDF has no capsules).
#[derive(Debug, Clone, PartialEq)]
pub enum CollisionShape {
    Box { size: Vector3<f64> },
    Cylinder { radius: f64, length: f64 },
    Sphere { radius: f64 },
}

/// A collision shape and its pose in the link frame.
#[derive(Debug, Clone)]
pub struct LinkCollision {
    pub link: String,
    pub origin: Isometry3<f64>,
    pub shape: CollisionShape,
}

/// The validated kinematic tree of a URDF.
#[derive(Debug, Clone)]
pub struct RobotModel {
    pub file: PathBuf,
    pub name: String,
    pub links: Vec<String>,
    pub joints: Vec<JointSpec>,
    pub collisions: Vec<LinkCollision>,
    joint_by_name: HashMap<String, usize>,
    parent_joint_of_link: HashMap<String, usize>,
}

impl RobotModel {
    /// Reads and validates a URDF file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, KinError> {
        let file = path.as_ref().to_path_buf();
        let text = std::fs::read_to_string(&file)
            .map_err(|e| KinError::UrdfRead { file: file.clone(), reason: e.to_string() })?;
        Self::from_urdf_str(&text, file)
    }

    /// Parses URDF text; `file` is only used to name the source in errors.
    pub fn from_urdf_str(text: &str, file: PathBuf) -> Result<Self, KinError> {
        let robot = urdf_rs::read_from_string(text)
            .map_err(|e| KinError::UrdfParse { file: file.clone(), message: e.to_string() })?;
        let element_error =
            |element: String, message: String| KinError::UrdfElement { file: file.clone(), element, message };
        let links: Vec<String> = robot.links.iter().map(|l| l.name.clone()).collect();
        let mut seen_links = HashMap::new();
        for name in &links {
            if seen_links.insert(name.clone(), ()).is_some() {
                return Err(element_error(format!("link \"{name}\""), "defined twice".into()));
            }
        }
        let mut joints = Vec::with_capacity(robot.joints.len());
        let mut joint_by_name = HashMap::new();
        let mut parent_joint_of_link = HashMap::new();
        for j in &robot.joints {
            let element = format!("joint \"{}\"", j.name);
            let kind = match j.joint_type {
                urdf_rs::JointType::Revolute => JointKind::Revolute,
                urdf_rs::JointType::Continuous => JointKind::Continuous,
                urdf_rs::JointType::Prismatic => JointKind::Prismatic,
                urdf_rs::JointType::Fixed => JointKind::Fixed,
                ref other => return Err(element_error(element, format!("unsupported joint type {other:?}"))),
            };
            for (role, link) in [("parent", &j.parent.link), ("child", &j.child.link)] {
                if !seen_links.contains_key(link) {
                    return Err(element_error(element, format!("{role} link \"{link}\" is not defined")));
                }
            }
            let xyz = *j.origin.xyz;
            let rpy = *j.origin.rpy;
            if xyz.iter().chain(rpy.iter()).any(|v| !v.is_finite()) {
                return Err(element_error(element, "<origin> has a non-finite value".into()));
            }
            let origin = Isometry3::from_parts(
                Translation3::new(xyz[0], xyz[1], xyz[2]),
                UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
            );
            let axis_raw = Vector3::from(*j.axis.xyz);
            let axis = if kind == JointKind::Fixed {
                Vector3::x_axis()
            } else {
                Unit::try_new(axis_raw, 1e-9).ok_or_else(|| {
                    element_error(element.clone(), format!("<axis xyz> {axis_raw:?} has no direction"))
                })?
            };
            let limits = match kind {
                JointKind::Revolute | JointKind::Prismatic => {
                    let (lo, hi) = (j.limit.lower, j.limit.upper);
                    if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                        return Err(element_error(
                            element,
                            format!("<limit> lower {lo} upper {hi} is not a finite range"),
                        ));
                    }
                    Some((lo, hi))
                }
                _ => None,
            };
            let mimic = j.mimic.as_ref().map(|m| MimicSpec {
                leader: m.joint.clone(),
                multiplier: m.multiplier.unwrap_or(1.0),
                offset: m.offset.unwrap_or(0.0),
            });
            if parent_joint_of_link.insert(j.child.link.clone(), joints.len()).is_some() {
                return Err(element_error(element, format!("link \"{}\" already has a parent joint", j.child.link)));
            }
            if joint_by_name.insert(j.name.clone(), joints.len()).is_some() {
                return Err(element_error(element, "defined twice".into()));
            }
            joints.push(JointSpec {
                name: j.name.clone(),
                kind,
                parent: j.parent.link.clone(),
                child: j.child.link.clone(),
                origin,
                axis,
                limits,
                mimic,
            });
        }
        for j in &joints {
            if let Some(m) = &j.mimic {
                if !joint_by_name.contains_key(&m.leader) {
                    return Err(element_error(
                        format!("joint \"{}\" <mimic>", j.name),
                        format!("mimicked joint \"{}\" is not defined", m.leader),
                    ));
                }
            }
        }
        let collisions = collect_collisions(&robot, &element_error)?;
        Ok(Self { file, name: robot.name, links, joints, collisions, joint_by_name, parent_joint_of_link })
    }

    /// The joint called `name`.
    pub fn joint(&self, name: &str) -> Option<&JointSpec> {
        self.joint_by_name.get(name).map(|&i| &self.joints[i])
    }

    /// The joint whose child is `link` (`None` for the root).
    pub fn parent_joint(&self, link: &str) -> Option<&JointSpec> {
        self.parent_joint_of_link.get(link).map(|&i| &self.joints[i])
    }

    /// Whether the model has a link called `name`.
    pub fn has_link(&self, name: &str) -> bool {
        self.links.iter().any(|l| l == name)
    }

    /// Names of the actuated (moving, not mimic) joints, in file order.
    pub fn actuated_joint_names(&self) -> Vec<&str> {
        self.joints
            .iter()
            .filter(|j| j.kind != JointKind::Fixed && j.mimic.is_none())
            .map(|j| j.name.as_str())
            .collect()
    }
}

fn collect_collisions(
    robot: &urdf_rs::Robot,
    element_error: &dyn Fn(String, String) -> KinError,
) -> Result<Vec<LinkCollision>, KinError> {
    let mut out = Vec::new();
    for link in &robot.links {
        for (k, c) in link.collision.iter().enumerate() {
            let element = format!("link \"{}\" <collision> #{k}", link.name);
            let shape = match &c.geometry {
                urdf_rs::Geometry::Box { size } => CollisionShape::Box { size: Vector3::from(**size) },
                urdf_rs::Geometry::Cylinder { radius, length } => {
                    CollisionShape::Cylinder { radius: *radius, length: *length }
                }
                urdf_rs::Geometry::Sphere { radius } => CollisionShape::Sphere { radius: *radius },
                other => {
                    return Err(element_error(
                        element,
                        format!("unsupported geometry {other:?} (use box, cylinder or sphere)"),
                    ))
                }
            };
            let xyz = *c.origin.xyz;
            let rpy = *c.origin.rpy;
            out.push(LinkCollision {
                link: link.name.clone(),
                origin: Isometry3::from_parts(
                    Translation3::new(xyz[0], xyz[1], xyz[2]),
                    UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
                ),
                shape,
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load_str(text: &str) -> Result<RobotModel, KinError> {
        RobotModel::from_urdf_str(text, PathBuf::from("test.urdf"))
    }

    const GOOD: &str = r#"<robot name="r">
      <link name="a"/><link name="b"/>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
        <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    </robot>"#;

    #[test]
    fn loads_a_minimal_model() {
        let m = load_str(GOOD).unwrap();
        assert_eq!(m.actuated_joint_names(), vec!["j"]);
        assert_eq!(m.joint("j").unwrap().limits, Some((-1.0, 1.0)));
        assert_eq!(m.parent_joint("b").unwrap().name, "j");
    }

    #[test]
    fn errors_name_the_file_and_the_element() {
        let bad_link = GOOD.replace(r#"<child link="b"/>"#, r#"<child link="nowhere"/>"#);
        let e = load_str(&bad_link).unwrap_err().to_string();
        assert!(e.contains("test.urdf") && e.contains("joint \"j\"") && e.contains("nowhere"), "{e}");

        let zero_axis = GOOD.replace(r#"<axis xyz="0 0 1"/>"#, r#"<axis xyz="0 0 0"/>"#);
        let e = load_str(&zero_axis).unwrap_err().to_string();
        assert!(e.contains("test.urdf") && e.contains("joint \"j\"") && e.contains("axis"), "{e}");

        let bad_limits = GOOD.replace(r#"lower="-1" upper="1""#, r#"lower="1" upper="-1""#);
        let e = load_str(&bad_limits).unwrap_err().to_string();
        assert!(e.contains("joint \"j\"") && e.contains("limit"), "{e}");

        let bad_mimic = GOOD.replace("</joint>", r#"<mimic joint="ghost"/></joint>"#);
        let e = load_str(&bad_mimic).unwrap_err().to_string();
        assert!(e.contains("ghost") && e.contains("joint \"j\""), "{e}");

        let e = load_str("<robot name=\"r\"><link name=\"a\"></robot>").unwrap_err().to_string();
        assert!(e.contains("test.urdf"), "{e}");

        let e = RobotModel::load("/nonexistent/icub.urdf").unwrap_err().to_string();
        assert!(e.contains("/nonexistent/icub.urdf"), "{e}");
    }
}
