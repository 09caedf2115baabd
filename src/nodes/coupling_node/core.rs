//! A coupling node's pure core: the desired slave state of a master state.

use crate::ds::coupling::Coupling;
use crate::ds::error::{CdsError, Result};

/// The coupling between two DS levels.
pub struct CouplingCore {
    coupling: Coupling,
    desired: Vec<f64>,
}

impl CouplingCore {
    pub fn new(coupling: Coupling) -> Self {
        let n = coupling.slave_dim();
        CouplingCore { coupling, desired: vec![0.0; n] }
    }

    pub fn master_dim(&self) -> usize {
        self.coupling.master_dim()
    }

    pub fn slave_dim(&self) -> usize {
        self.coupling.slave_dim()
    }

    /// `E[ξ_slave | Ψ(master)]`; refuses a master state of the wrong size or with NaN.
    pub fn step(&mut self, master: &[f64]) -> Result<&[f64]> {
        if master.len() != self.coupling.master_dim() {
            return Err(CdsError::Dimension {
                what: "master state".into(),
                expected: self.coupling.master_dim(),
                got: master.len(),
            });
        }
        if master.iter().any(|v| !v.is_finite()) {
            return Err(CdsError::NonFinite { what: "master state".into(), location: format!("{master:?}") });
        }
        self.coupling.desired_into(master, &mut self.desired);
        Ok(&self.desired)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::model_file::LoadedModel;
    use crate::data::starter_models::{starter_set, HAND_OPEN_DISTANCE};
    use crate::robot::grasp::{HAND_GRASP, HAND_OPEN};

    #[test]
    fn the_starter_arm_hand_coupling_opens_the_hand_with_distance_and_refuses_bad_input() {
        let (_, file) = starter_set().unwrap().into_iter().find(|(n, _)| *n == "arm_hand_coupling.yaml").unwrap();
        let LoadedModel::Coupling(c) = file.to_model().unwrap() else { panic!() };
        let mut core = CouplingCore::new(c);
        let at_goal = core.step(&[0.0, 0.0, 0.0]).unwrap().to_vec();
        assert!(at_goal.iter().all(|v| v.abs() < 1e-9));
        let far = core.step(&[HAND_OPEN_DISTANCE, 0.0, 0.0]).unwrap().to_vec();
        for j in 0..9 {
            assert!((far[j] - (HAND_OPEN[j] - HAND_GRASP[j])).abs() < 1e-6, "open at the preshape distance");
        }
        assert!(core.step(&[f64::NAN, 0.0, 0.0]).is_err());
        assert!(core.step(&[0.0, 0.0]).is_err());
    }
}
