//! A serial chain between any two links of the model (base must be an ancestor of tip).
//! Fixed joints are folded into the origin of the next moving joint; mimic joints follow
//! an active joint of the same chain.

use nalgebra::{Isometry3, Unit, Vector3};

use crate::robot::error::KinError;
use crate::robot::urdf_model::{JointKind, RobotModel};

/// Where a moving joint of the chain takes its value from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointSource {
    /// The `i`-th entry of the chain's configuration vector.
    Active(usize),
    /// `multiplier * q[leader] + offset` (URDF `<mimic>`).
    Mimic { leader: usize, multiplier: f64, offset: f64 },
}

/// Revolute or prismatic motion of a chain joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    Rotation,
    Translation,
}

/// One moving joint: `T_i = fixed_before * Motion(axis, q)`.
#[derive(Debug, Clone)]
pub struct ChainJoint {
    pub name: String,
    /// From the previous moving joint's frame (or the base link) to this joint's frame at q = 0.
    pub fixed_before: Isometry3<f64>,
    pub axis: Unit<Vector3<f64>>,
    pub motion: Motion,
    pub source: JointSource,
}

/// An entry of the configuration vector of a chain.
#[derive(Debug, Clone, PartialEq)]
pub struct ActiveJoint {
    pub name: String,
    pub lower: f64,
    pub upper: f64,
}

/// Serial chain from `base` to `tip`.
#[derive(Debug, Clone)]
pub struct Chain {
    pub base: String,
    pub tip: String,
    pub joints: Vec<ChainJoint>,
    /// From the last moving joint's frame to the tip link frame.
    pub tip_offset: Isometry3<f64>,
    pub active: Vec<ActiveJoint>,
}

impl Chain {
    /// Builds the chain from `base` to `tip`.
    pub fn new(model: &RobotModel, base: &str, tip: &str) -> Result<Self, KinError> {
        for link in [base, tip] {
            if !model.has_link(link) {
                return Err(KinError::UnknownLink { link: link.to_string() });
            }
        }
        // walk up from the tip
        let mut path = Vec::new();
        let mut link = tip.to_string();
        while link != base {
            let joint = model
                .parent_joint(&link)
                .ok_or_else(|| KinError::NoChain { base: base.to_string(), tip: tip.to_string() })?;
            path.push(joint);
            link = joint.parent.clone();
        }
        path.reverse();

        let mut joints = Vec::new();
        let mut active = Vec::new();
        let mut accumulated = Isometry3::identity();
        for spec in &path {
            accumulated *= spec.origin;
            if spec.kind == JointKind::Fixed {
                continue;
            }
            let motion = if spec.kind == JointKind::Prismatic { Motion::Translation } else { Motion::Rotation };
            let source = if spec.mimic.is_some() {
                // resolved below, once all active joints are known
                JointSource::Mimic { leader: usize::MAX, multiplier: 1.0, offset: 0.0 }
            } else {
                let (lower, upper) = spec.limits.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
                active.push(ActiveJoint { name: spec.name.clone(), lower, upper });
                JointSource::Active(active.len() - 1)
            };
            joints.push(ChainJoint {
                name: spec.name.clone(),
                fixed_before: accumulated,
                axis: spec.axis,
                motion,
                source,
            });
            accumulated = Isometry3::identity();
        }
        for (joint, spec) in joints.iter_mut().zip(path.iter().filter(|s| s.kind != JointKind::Fixed)) {
            if let Some(m) = &spec.mimic {
                let leader =
                    active.iter().position(|a| a.name == m.leader).ok_or_else(|| KinError::MimicOutsideChain {
                        base: base.to_string(),
                        tip: tip.to_string(),
                        joint: spec.name.clone(),
                        leader: m.leader.clone(),
                    })?;
                joint.source = JointSource::Mimic { leader, multiplier: m.multiplier, offset: m.offset };
            }
        }
        Ok(Self { base: base.to_string(), tip: tip.to_string(), joints, tip_offset: accumulated, active })
    }

    /// Number of entries of the configuration vector.
    pub fn dof(&self) -> usize {
        self.active.len()
    }

    /// Names of the configuration entries, in order.
    pub fn active_names(&self) -> Vec<&str> {
        self.active.iter().map(|a| a.name.as_str()).collect()
    }

    /// Index of the configuration entry called `name`.
    pub fn index_of(&self, name: &str) -> Result<usize, KinError> {
        self.active
            .iter()
            .position(|a| a.name == name)
            .ok_or_else(|| KinError::UnknownJoint { joint: name.to_string(), known: self.active_names().join(", ") })
    }

    /// Checks length and finiteness of a user configuration.
    pub fn check_configuration(&self, q: &[f64]) -> Result<(), KinError> {
        if q.len() != self.dof() {
            return Err(KinError::WrongLength {
                what: format!("configuration of chain {} -> {}", self.base, self.tip),
                expected: self.dof(),
                got: q.len(),
            });
        }
        for (value, joint) in q.iter().zip(&self.active) {
            crate::robot::error::ensure_finite(&format!("joint \"{}\"", joint.name), *value)?;
        }
        Ok(())
    }

    /// Clamps a configuration into the joint limits.
    pub fn clamp_to_limits(&self, q: &mut [f64]) {
        for (value, joint) in q.iter_mut().zip(&self.active) {
            *value = value.clamp(joint.lower, joint.upper);
        }
    }

    /// Value of chain joint `joint` for configuration `q`.
    #[inline]
    pub(crate) fn joint_value(joint: &ChainJoint, q: &[f64]) -> f64 {
        match joint.source {
            JointSource::Active(i) => q[i],
            JointSource::Mimic { leader, multiplier, offset } => multiplier * q[leader] + offset,
        }
    }
}
