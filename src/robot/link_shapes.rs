//! The URDF's collision shapes of the links a chain moves, posed at a configuration of that
//! chain: the same boxes, cylinders and spheres the simulator collides with, for a planner
//! that asks how near the arm comes to an object in a posture (parry3d distances).
//!
//! A link belongs to the chain's shapes when every moving joint between the chain's base and
//! the link is one of the chain's own active joints and at least one of them is at or after
//! `first_joint` (so the torso's links stay out of "the arm"); its pose is the forward
//! kinematics of the chain from the base to the link, `T(q_sub) · origin`, with `q_sub` the
//! chain configuration's entries of those joints. URDF cylinders lie along the link's z; parry's
//! along y: each cylinder is turned by +90° about x once, when the shapes are built.

use nalgebra::{Isometry3, SVector, UnitQuaternion, Vector3};
use parry3d_f64::query;
use parry3d_f64::shape::{Ball, Cuboid, Cylinder, Shape, SharedShape};

use crate::robot::chain::Chain;
use crate::robot::error::KinError;
use crate::robot::urdf_model::{CollisionShape, RobotModel};

/// One collision shape on a link the chain moves.
#[derive(Clone)]
struct LinkShape {
    link: String,
    /// From the chain's base to the link.
    chain: Chain,
    /// For each active joint of `chain`, its index in the configuration of the parent chain.
    joint_index: Vec<usize>,
    /// The shape's pose in the link frame (parry's convention: cylinders along y).
    origin: Isometry3<f64>,
    shape: SharedShape,
}

/// The collision shapes a chain of `N` active joints moves.
#[derive(Clone)]
pub struct ChainShapes<const N: usize> {
    shapes: Vec<LinkShape>,
}

/// A parry shape and the pose that turns the URDF's convention into parry's.
fn parry_shape(shape: &CollisionShape) -> (SharedShape, Isometry3<f64>) {
    match *shape {
        CollisionShape::Box { size } => (SharedShape::new(Cuboid::new(size / 2.0)), Isometry3::identity()),
        CollisionShape::Sphere { radius } => (SharedShape::new(Ball::new(radius)), Isometry3::identity()),
        CollisionShape::Cylinder { radius, length } => (
            SharedShape::new(Cylinder::new(length / 2.0, radius)),
            Isometry3::from_parts(
                Default::default(),
                UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
            ),
        ),
    }
}

impl<const N: usize> ChainShapes<N> {
    /// The shapes of the links moved by `names` (the chain's active joints in configuration
    /// order, from `base`), counting only links moved by `names[first_joint..]`.
    pub fn new(model: &RobotModel, base: &str, names: &[String; N], first_joint: usize) -> Result<Self, KinError> {
        let mut shapes = Vec::new();
        for c in &model.collisions {
            let Ok(chain) = Chain::new(model, base, &c.link) else { continue };
            let joint_index: Option<Vec<usize>> =
                chain.active.iter().map(|a| names.iter().position(|n| *n == a.name)).collect();
            let Some(joint_index) = joint_index else { continue };
            if !joint_index.iter().any(|&i| i >= first_joint) {
                continue;
            }
            let (shape, turn) = parry_shape(&c.shape);
            shapes.push(LinkShape { link: c.link.clone(), chain, joint_index, origin: c.origin * turn, shape });
        }
        if shapes.is_empty() {
            return Err(KinError::BadInput {
                what: format!("collision shapes of {} from {base}", model.file.display()),
                message: format!("no link with a <collision> moves with the joints from #{first_joint} of {names:?}"),
            });
        }
        Ok(ChainShapes { shapes })
    }

    /// The links with a shape, one entry per shape.
    pub fn links(&self) -> impl Iterator<Item = &str> {
        self.shapes.iter().map(|s| s.link.as_str())
    }

    /// Each shape and its pose in the base frame at `q`.
    pub fn posed(&self, q: &SVector<f64, N>) -> impl Iterator<Item = (Isometry3<f64>, &dyn Shape)> + '_ {
        let q = *q;
        self.shapes.iter().map(move |s| {
            let sub: Vec<f64> = s.joint_index.iter().map(|&i| q[i]).collect();
            (s.chain.fk_unchecked(&sub) * s.origin, s.shape.as_ref())
        })
    }

    /// The least distance (m) from any of the shapes at `q` to `other` at `pose` (base frame);
    /// negative when they overlap (parry's penetration depth is not computed: −0.0 then).
    pub fn distance_to(&self, q: &SVector<f64, N>, other: &dyn Shape, pose: &Isometry3<f64>) -> f64 {
        self.posed(q)
            .map(|(p, s)| query::distance(&p, s, pose, other).unwrap_or(f64::INFINITY))
            .fold(f64::INFINITY, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::icub::REACH_DOF;
    use crate::robot::names;
    use crate::robot::Icub;
    use nalgebra::Point3;

    fn arm() -> (Icub, ChainShapes<REACH_DOF>, [String; REACH_DOF]) {
        let icub = Icub::load_default().expect("urdf");
        let reach = icub.right_reach_chain().expect("chain");
        let shapes = ChainShapes::new(&icub.model, names::ROOT, &reach.names, 4).expect("shapes");
        (icub, shapes, reach.names)
    }

    #[test]
    fn the_arm_has_the_forearm_and_the_hand_but_not_the_torso() {
        let (_, shapes, _) = arm();
        let links: Vec<&str> = shapes.links().collect();
        assert!(links.contains(&"r_forearm") && links.contains(&"r_hand"), "{links:?}");
        assert!(
            !links.iter().any(|l| l.starts_with("torso") || l.starts_with("chest") || l.starts_with('l')),
            "{links:?}"
        );
    }

    #[test]
    fn a_ball_at_the_palm_touches_the_hand_and_one_far_away_does_not() {
        let (icub, shapes, _) = arm();
        let reach = icub.right_reach_chain().expect("chain");
        let q = crate::robot::rest_posture::default_rest();
        let palm = reach.fk(&q);
        let ball = Ball::new(0.01);
        let at_palm = shapes.distance_to(&q, &ball, &Isometry3::from_parts(palm.translation, Default::default()));
        assert!(at_palm <= 0.0, "{at_palm}");
        let far = Isometry3::translation(palm.translation.x - 0.5, palm.translation.y, palm.translation.z);
        let d = shapes.distance_to(&q, &ball, &far);
        assert!(d > 0.3, "{d}");
        // the hand box's centre lies 2.75 cm from the palm frame along its x: a ball of 1 cm
        // there is inside the box, one 10 cm from the palm along the palm's z is clear of it
        let beside = palm * Point3::new(0.0, 0.0, 0.10);
        let d = shapes.distance_to(&q, &ball, &Isometry3::translation(beside.x, beside.y, beside.z));
        assert!(d > 0.0, "{d}");
    }
}
