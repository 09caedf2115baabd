//! The iCub model with its named chains (the chains the CDS nodes and the CLI use).

use std::path::{Path, PathBuf};

use super::chain::Chain;
use super::error::KinError;
use super::fixed_chain::FixedChain;
use super::joint_names as names;
use super::urdf_model::RobotModel;

/// Named chains: `(name, base link, tip link)`.
pub const NAMED_CHAINS: [(&str, &str, &str); 5] = [
    ("right_arm", names::ROOT, names::RIGHT_PALM),
    ("left_arm", names::ROOT, names::LEFT_PALM),
    ("head", names::ROOT, names::HEAD),
    ("right_eye", names::ROOT, names::RIGHT_CAMERA),
    ("left_eye", names::ROOT, names::LEFT_CAMERA),
];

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

    /// A named chain (see [`NAMED_CHAINS`]).
    pub fn chain(&self, name: &str) -> Result<Chain, KinError> {
        let (_, base, tip) =
            NAMED_CHAINS.iter().find(|(n, _, _)| *n == name).ok_or_else(|| KinError::UnknownChain {
                name: name.to_string(),
                known: NAMED_CHAINS.iter().map(|c| c.0).collect::<Vec<_>>().join(", "),
            })?;
        Chain::new(&self.model, base, tip)
    }

    /// Torso + right arm to the palm frame `r_hand`, fixed-size for the IK.
    pub fn right_reach_chain(&self) -> Result<FixedChain<REACH_DOF>, KinError> {
        FixedChain::from_chain(&self.chain("right_arm")?)
    }
}
