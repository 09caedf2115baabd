//! The iCub model with its named chains (the chains the CDS nodes and the CLI use).

use std::path::{Path, PathBuf};

use nalgebra::SVector;

use crate::robot::chain::Chain;
use crate::robot::error::KinError;
use crate::robot::fixed_chain::FixedChain;
use crate::robot::names;
use crate::robot::urdf_model::RobotModel;
use crate::types::Side;

/// The chains the nodes and the CLI use, each from a base link to a tip link.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum NamedChain {
    /// Torso + right arm to the right palm (`r_hand`).
    RightArm,
    /// Torso + left arm to the left palm (`l_hand`).
    LeftArm,
    /// Torso + neck to the head.
    Head,
    /// Torso + neck + eye to the right camera.
    RightEye,
    /// Torso + neck + eye to the left camera.
    LeftEye,
}

impl NamedChain {
    pub const ALL: [NamedChain; 5] =
        [NamedChain::RightArm, NamedChain::LeftArm, NamedChain::Head, NamedChain::RightEye, NamedChain::LeftEye];

    /// `(base link, tip link)`.
    pub fn links(self) -> (&'static str, &'static str) {
        match self {
            NamedChain::RightArm => (names::ROOT, names::RIGHT_PALM),
            NamedChain::LeftArm => (names::ROOT, names::LEFT_PALM),
            NamedChain::Head => (names::ROOT, names::HEAD),
            NamedChain::RightEye => (names::ROOT, names::RIGHT_CAMERA),
            NamedChain::LeftEye => (names::ROOT, names::LEFT_CAMERA),
        }
    }

    /// The eye chain of a side.
    pub fn eye(side: Side) -> Self {
        match side {
            Side::Left => NamedChain::LeftEye,
            Side::Right => NamedChain::RightEye,
        }
    }

    pub fn as_str(self) -> &'static str {
        match self {
            NamedChain::RightArm => "right_arm",
            NamedChain::LeftArm => "left_arm",
            NamedChain::Head => "head",
            NamedChain::RightEye => "right_eye",
            NamedChain::LeftEye => "left_eye",
        }
    }
}

impl std::fmt::Display for NamedChain {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for NamedChain {
    type Err = KinError;
    fn from_str(name: &str) -> Result<Self, KinError> {
        NamedChain::ALL.into_iter().find(|c| c.as_str() == name).ok_or_else(|| KinError::UnknownChain {
            name: name.to_string(),
            known: NamedChain::ALL.map(|c| c.as_str()).join(", "),
        })
    }
}

/// Degrees of freedom of the reaching chain (torso 3 + right arm 7).
pub const REACH_DOF: usize = 10;

/// The loaded model.
#[derive(Debug, Clone)]
pub struct Icub {
    pub model: RobotModel,
}

impl Icub {
    /// The URDF shipped with the package (`urdf/icub.urdf`), or `$CDS_REACH_URDF` if set.
    pub fn default_urdf_path() -> PathBuf {
        match std::env::var_os("CDS_REACH_URDF") {
            Some(p) => PathBuf::from(p),
            None => Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf").join("icub.urdf"),
        }
    }

    /// Loads the default URDF.
    pub fn load_default() -> Result<Self, KinError> {
        Self::load(Self::default_urdf_path())
    }

    /// Loads a URDF file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, KinError> {
        Ok(Self { model: RobotModel::load(path)? })
    }

    /// Reads a URDF from text; `file` names it in errors.
    pub fn from_urdf_str(text: &str, file: PathBuf) -> Result<Self, KinError> {
        Ok(Self { model: RobotModel::from_urdf_str(text, file)? })
    }

    /// One of the named chains.
    pub fn chain(&self, which: NamedChain) -> Result<Chain, KinError> {
        let (base, tip) = which.links();
        Chain::new(&self.model, base, tip)
    }

    /// Torso + right arm to the palm frame `r_hand`, fixed-size for the IK.
    pub fn right_reach_chain(&self) -> Result<FixedChain<REACH_DOF>, KinError> {
        FixedChain::from_chain(&self.chain(NamedChain::RightArm)?)
    }

    /// The lower and upper limits of the joints `names`, in that order (rad); an error names
    /// a joint the URDF lacks or gives no limits.
    pub fn joint_limits<const N: usize>(
        &self,
        names: &[&str; N],
    ) -> Result<(SVector<f64, N>, SVector<f64, N>), KinError> {
        let (mut lower, mut upper) = (SVector::zeros(), SVector::zeros());
        for (k, name) in names.iter().enumerate() {
            let joint = self.model.joint(name).ok_or_else(|| KinError::UnknownJoint {
                joint: name.to_string(),
                known: format!("the joints of {}", self.model.file.display()),
            })?;
            let (lo, hi) = joint.limits.ok_or_else(|| KinError::BadInput {
                what: format!("joint \"{name}\""),
                message: "no limits in the URDF".into(),
            })?;
            (lower[k], upper[k]) = (lo, hi);
        }
        Ok((lower, upper))
    }
}
