//! Every link's frame in its parent link's frame, from joint values: what
//! robot_state_publisher computes for `/tf` and `/tf_static`.
//!
//! For a joint with origin `F` (the child frame at q = 0 in the parent link frame) and value
//! q, the child link's frame in the parent's is `T(q) = F · M(q)`, where `M` rotates by q about
//! the joint axis (revolute, continuous) or translates by q along it (prismatic); a fixed
//! joint's `T = F` for ever. A mimic joint takes `q = m · q_leader + o` (URDF `<mimic>`).

use nalgebra::{Isometry3, Translation3, UnitQuaternion};

use crate::robot::urdf_model::{JointKind, JointSpec, RobotModel};

/// One link's frame in its parent's frame (a `geometry_msgs/TransformStamped` without the
/// stamp).
#[derive(Debug, Clone, PartialEq)]
pub struct LinkTransform {
    pub parent: String,
    pub child: String,
    pub transform: Isometry3<f64>,
}

/// A moving joint and where its value comes from.
#[derive(Debug, Clone)]
struct MovingJoint {
    spec: JointSpec,
    /// The joint whose value drives this one: itself, or the leader of a mimic.
    source: String,
    multiplier: f64,
    offset: f64,
}

/// The link frames of a robot model, split into the fixed ones (once, for `/tf_static`)
/// and the moving ones (each joint state, for `/tf`).
#[derive(Debug, Clone)]
pub struct LinkFrames {
    fixed: Vec<LinkTransform>,
    moving: Vec<MovingJoint>,
}

impl LinkFrames {
    pub fn new(model: &RobotModel) -> Self {
        let mut fixed = Vec::new();
        let mut moving = Vec::new();
        for j in &model.joints {
            if j.kind == JointKind::Fixed {
                fixed.push(LinkTransform { parent: j.parent.clone(), child: j.child.clone(), transform: j.origin });
            } else {
                let (source, multiplier, offset) = match &j.mimic {
                    Some(m) => (m.leader.clone(), m.multiplier, m.offset),
                    None => (j.name.clone(), 1.0, 0.0),
                };
                moving.push(MovingJoint { spec: j.clone(), source, multiplier, offset });
            }
        }
        LinkFrames { fixed, moving }
    }

    /// The frames of the fixed joints' child links.
    pub fn fixed(&self) -> &[LinkTransform] {
        &self.fixed
    }

    /// The number of moving joints (the most [`LinkFrames::moving`] writes).
    pub fn moving_count(&self) -> usize {
        self.moving.len()
    }

    /// The frames of the moving joints' child links at the joint values `value_of` gives
    /// (by joint name), written into `out` (cleared first). A joint without a finite value
    /// is left out, as robot_state_publisher leaves out joints the joint states do not name.
    pub fn moving(&self, value_of: impl Fn(&str) -> Option<f64>, out: &mut Vec<LinkTransform>) {
        out.clear();
        for m in &self.moving {
            let Some(leader) = value_of(&m.source).filter(|v| v.is_finite()) else {
                continue;
            };
            let q = m.multiplier * leader + m.offset;
            let motion = match m.spec.kind {
                JointKind::Prismatic => {
                    Isometry3::from_parts(Translation3::from(m.spec.axis.into_inner() * q), UnitQuaternion::identity())
                }
                _ => Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&m.spec.axis, q)),
            };
            out.push(LinkTransform {
                parent: m.spec.parent.clone(),
                child: m.spec.child.clone(),
                transform: m.spec.origin * motion,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    use super::*;
    use crate::robot::{names, Icub, NamedChain};

    /// `base`'s frame of `tip`, composed from the link transforms as a tf listener would.
    fn compose(transforms: &[LinkTransform], base: &str, tip: &str) -> Option<Isometry3<f64>> {
        let by_child: HashMap<&str, &LinkTransform> = transforms.iter().map(|t| (t.child.as_str(), t)).collect();
        let mut pose = Isometry3::identity();
        let mut link = tip;
        while link != base {
            let t = by_child.get(link)?;
            pose = t.transform * pose;
            link = &t.parent;
        }
        Some(pose)
    }

    #[test]
    fn the_palm_composed_from_the_link_frames_is_where_the_chain_puts_it() {
        let icub = Icub::load_default().expect("urdf");
        let frames = LinkFrames::new(&icub.model);
        let chain = icub.chain(NamedChain::RightArm).expect("chain");
        let q = [0.1, -0.05, 0.2, -0.6, 0.4, 0.3, 1.0, -0.5, 0.2, 0.1];
        let values: HashMap<&str, f64> = names::right_reach().into_iter().zip(q).collect();
        let mut moving = Vec::new();
        frames.moving(|name| values.get(name).copied(), &mut moving);
        let all: Vec<LinkTransform> = frames.fixed().iter().cloned().chain(moving).collect();
        let composed = compose(&all, names::ROOT, names::RIGHT_PALM).expect("a path from the palm to the root");
        let fk = chain.fk(&q).expect("fk");
        assert!((composed.translation.vector - fk.translation.vector).norm() < 1e-12);
        assert!(composed.rotation.angle_to(&fk.rotation) < 1e-12);
    }

    #[test]
    fn a_joint_without_a_value_is_left_out_and_a_mimic_follows_its_leader() {
        let icub = Icub::load_default().expect("urdf");
        let frames = LinkFrames::new(&icub.model);
        let mut out = Vec::new();
        frames.moving(|_| None, &mut out);
        assert!(out.is_empty());
        frames.moving(|name| (name == "r_elbow").then_some(f64::NAN), &mut out);
        assert!(out.is_empty(), "a NaN value is no value");
        let mimic = icub.model.joints.iter().find(|j| j.mimic.is_some()).expect("the hand has mimic joints");
        let leader = mimic.mimic.as_ref().map(|m| m.leader.clone()).unwrap_or_default();
        frames.moving(|name| (name == leader).then_some(0.4), &mut out);
        assert!(out.iter().any(|t| t.child == mimic.child), "the mimic's link moves with its leader");
        assert!(frames.fixed().iter().any(|t| t.child == names::RIGHT_CAMERA), "the camera frames are fixed links");
    }
}
