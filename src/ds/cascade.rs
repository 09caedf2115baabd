//! Coupled reproduction, Algorithm 1 of seed 002: a master DS leads; every slave
//! follows the state its coupling infers from its master.

use nalgebra::{DVector, SVector, Vector3};

use crate::ds::coupling::{Coupling, FixedCoupling};
use crate::ds::dynamics::{DynamicsModel, FixedDynamics, MAX_STATE_DIM};
use crate::ds::error::{CdsError, Result};
use crate::types::{Gains, HandOffset, PalmOffset, RetinalError, HAND_DOF};

/// Algorithm 1's update of one slave level, written once for the reproduction
/// ([`CdsChain`], [`EyeArmHandCds`]) and the DS nodes (`nodes::ds_node::level`):
///
/// ```text
///   Δξ = β (ξ − ξ̃)          ξ̃: the coupling's desired state
///   ξ̇  = α f̂(Δξ)            f̂ the learned DS (`velocity` writes f̂(Δξ) into its second slice)
///   ξ  ← ξ + ξ̇ Δt
/// ```
///
/// `delta` and `xi_dot` are scratch of ξ's length (allocation-free); `xi_dot` holds ξ̇ after
/// the call. A ξ̇ that is not finite (a model pushed far outside its data) is not applied:
/// ξ stays, and the call returns false.
#[inline]
pub fn slave_update(
    xi: &mut [f64],
    desired: &[f64],
    gains: Gains,
    dt: f64,
    delta: &mut [f64],
    xi_dot: &mut [f64],
    velocity: impl FnOnce(&[f64], &mut [f64]),
) -> bool {
    for ((d, x), t) in delta.iter_mut().zip(xi.iter()).zip(desired) {
        *d = (x - t) * gains.beta;
    }
    velocity(delta, xi_dot);
    for v in xi_dot.iter_mut() {
        *v *= gains.alpha;
    }
    if !xi_dot.iter().all(|v| v.is_finite()) {
        return false;
    }
    for (x, v) in xi.iter_mut().zip(xi_dot.iter()) {
        *x += v * dt;
    }
    true
}

/// Algorithm 1 for one slave, per cycle:
/// `ξ̃ = E[ξ | Ψ(ξ_master)]`, `Δξ = ξ − ξ̃`, `ξ̇ = f̂(β Δξ)`, `ξ ← ξ + α ξ̇ Δt`,
/// skipped once `‖ξ‖ <` `tolerance` ("if the arm is not at target").
/// The slave DS is evaluated on `βΔξ` directly: slave states are offsets from
/// their targets, so the slave model's attractor is the origin.
#[derive(Debug, Clone)]
pub struct SlaveLevel {
    pub coupling: Coupling,
    pub ds: DynamicsModel,
    pub gains: Gains,
    pub tolerance: f64,
}

/// Master + stacked slaves (eye → arm → hand is a master and two slaves).
#[derive(Debug, Clone)]
pub struct CdsChain {
    pub master: DynamicsModel,
    pub master_tolerance: f64,
    pub slaves: Vec<SlaveLevel>,
}

impl CdsChain {
    /// Checks that each coupling's master is the level above and its slave the DS below.
    pub fn new(master: DynamicsModel, master_tolerance: f64, slaves: Vec<SlaveLevel>) -> Result<Self> {
        if !(master_tolerance.is_finite() && master_tolerance > 0.0) {
            return Err(CdsError::InvalidArgument {
                name: "master tolerance".into(),
                reason: format!("must be positive, got {master_tolerance}"),
            });
        }
        let mut above = master.dim();
        for (i, s) in slaves.iter().enumerate() {
            if s.coupling.master_dim() != above {
                return Err(CdsError::Dimension {
                    what: format!("coupling of level {}: master dimension", i + 1),
                    expected: above,
                    got: s.coupling.master_dim(),
                });
            }
            if s.coupling.slave_dim() != s.ds.dim() {
                return Err(CdsError::Dimension {
                    what: format!("coupling of level {}: slave dimension", i + 1),
                    expected: s.ds.dim(),
                    got: s.coupling.slave_dim(),
                });
            }
            for (name, v) in [("alpha", s.gains.alpha), ("beta", s.gains.beta), ("tolerance", s.tolerance)] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(CdsError::InvalidArgument {
                        name: format!("level {} {name}", i + 1),
                        reason: format!("must be positive, got {v}"),
                    });
                }
            }
            if s.ds.attractor().norm() > 0.0 {
                return Err(CdsError::InvalidArgument {
                    name: format!("level {} dynamics attractor", i + 1),
                    reason: "a slave state is an offset from its target, so its DS attractor must be the origin".into(),
                });
            }
            above = s.ds.dim();
        }
        Ok(Self { master, master_tolerance, slaves })
    }

    /// Fresh state vectors (allocated once; [`CdsChain::step`] does not allocate).
    pub fn zero_state(&self) -> Vec<DVector<f64>> {
        std::iter::once(self.master.dim()).chain(self.slaves.iter().map(|s| s.ds.dim())).map(DVector::zeros).collect()
    }

    /// One cycle of Algorithm 1 over all levels, in place (`state` as made by
    /// [`CdsChain::zero_state`]). Returns true when every level is at its target.
    pub fn step(&self, state: &mut [DVector<f64>], dt: f64) -> bool {
        let mut all = true;
        let mut v = [0.0; MAX_STATE_DIM];
        let m = &mut state[0];
        let dm = m.len();
        if (m.as_slice().iter().zip(self.master.attractor().iter()).map(|(a, b)| (a - b).powi(2)).sum::<f64>()).sqrt()
            >= self.master_tolerance
        {
            all = false;
            self.master.velocity_into(m.as_slice(), &mut v[..dm]);
            for j in 0..dm {
                m[j] += v[j] * dt;
            }
        }
        let mut desired = [0.0; MAX_STATE_DIM];
        let mut delta = [0.0; MAX_STATE_DIM];
        for (i, s) in self.slaves.iter().enumerate() {
            let (upper, lower) = state.split_at_mut(i + 1);
            let master = &upper[i];
            let x = &mut lower[0];
            let d = x.len();
            if x.norm() < s.tolerance {
                continue;
            }
            all = false;
            s.coupling.desired_into(master.as_slice(), &mut desired[..d]);
            let f = |delta: &[f64], v: &mut [f64]| s.ds.gmr().predict_into(delta, v);
            slave_update(x.as_mut_slice(), &desired[..d], s.gains, dt, &mut delta[..d], &mut v[..d], f);
        }
        all
    }

    /// Fixed-size copy of an eye → arm → hand chain (Ψ output dimensions PA, PH).
    pub fn to_eye_arm_hand<const PA: usize, const PH: usize>(&self) -> Result<EyeArmHandCds<PA, PH>> {
        if self.slaves.len() != 2 {
            return Err(CdsError::Dimension {
                what: "CDS levels below the master".into(),
                expected: 2,
                got: self.slaves.len(),
            });
        }
        let (a, h) = (&self.slaves[0], &self.slaves[1]);
        Ok(EyeArmHandCds {
            eye: self.master.to_fixed()?,
            eye_tolerance: self.master_tolerance,
            eye_arm: a.coupling.to_fixed()?,
            arm: a.ds.to_fixed()?,
            arm_level: LevelSettings { gains: a.gains, tolerance: a.tolerance },
            arm_hand: h.coupling.to_fixed()?,
            hand: h.ds.to_fixed()?,
            hand_level: LevelSettings { gains: h.gains, tolerance: h.tolerance },
        })
    }
}

/// Gains and "at target" tolerance of one slave level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LevelSettings {
    pub gains: Gains,
    pub tolerance: f64,
}

/// The eye → arm → hand CDS of seed 002 with compile-time sizes (control loop): eye 2-D
/// (pixels), arm 3-D (metres), hand 9-D (radians); Ψ output dimensions PA, PH.
#[derive(Debug, Clone)]
pub struct EyeArmHandCds<const PA: usize, const PH: usize> {
    eye: FixedDynamics<2>,
    eye_tolerance: f64,
    eye_arm: FixedCoupling<2, PA, 3>,
    arm: FixedDynamics<3>,
    arm_level: LevelSettings,
    arm_hand: FixedCoupling<3, PH, HAND_DOF>,
    hand: FixedDynamics<HAND_DOF>,
    hand_level: LevelSettings,
}

/// State of the three-level CDS, each level in its unit.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CdsState {
    pub eye: RetinalError,
    pub arm: PalmOffset,
    pub hand: HandOffset,
}

impl<const PA: usize, const PH: usize> EyeArmHandCds<PA, PH> {
    /// One cycle of Algorithm 1 (see [`SlaveLevel`]); true when all three are at target.
    #[inline]
    pub fn step(&self, s: &mut CdsState, dt: f64) -> bool {
        let mut all = true;
        let eye = &mut s.eye.px;
        if (*eye - self.eye.attractor()).norm() >= self.eye_tolerance {
            all = false;
            *eye += self.eye.velocity(eye) * dt;
        }
        let LevelSettings { gains, tolerance } = self.arm_level;
        let arm = &mut s.arm.m;
        if arm.norm() >= tolerance {
            all = false;
            let desired = self.eye_arm.desired(&s.eye.px);
            let (mut delta, mut v) = (Vector3::zeros(), Vector3::zeros());
            let f = |d: &[f64], v: &mut [f64]| {
                v.copy_from_slice(self.arm.velocity(&Vector3::from_column_slice(d)).as_slice())
            };
            slave_update(arm.as_mut_slice(), desired.as_slice(), gains, dt, delta.as_mut_slice(), v.as_mut_slice(), f);
        }
        let LevelSettings { gains, tolerance } = self.hand_level;
        let hand = &mut s.hand.rad;
        if hand.norm() >= tolerance {
            all = false;
            let desired = self.arm_hand.desired(&s.arm.m);
            let (mut delta, mut v) = (SVector::<f64, HAND_DOF>::zeros(), SVector::<f64, HAND_DOF>::zeros());
            let f = |d: &[f64], v: &mut [f64]| {
                v.copy_from_slice(self.hand.velocity(&SVector::<f64, HAND_DOF>::from_column_slice(d)).as_slice())
            };
            slave_update(hand.as_mut_slice(), desired.as_slice(), gains, dt, delta.as_mut_slice(), v.as_mut_slice(), f);
        }
        all
    }
}

#[cfg(test)]
pub(crate) mod test_models {
    use super::*;
    use crate::ds::coupling::CouplingFn;
    use crate::ds::gmm::Gmm;
    use nalgebra::DMatrix;

    /// Two-component stable SEDS-form GMM in d dimensions (A = −rate·I + skew).
    pub(crate) fn stable_ds(d: usize, rate: f64) -> DynamicsModel {
        let mut means = Vec::new();
        let mut covs = Vec::new();
        for c in 0..2 {
            let a = DMatrix::from_fn(d, d, |r, q| {
                if r == q {
                    -rate * (1.0 + 0.5 * c as f64)
                } else if r < q {
                    0.3
                } else {
                    -0.3
                }
            });
            let sxx = DMatrix::from_fn(d, d, |r, q| if r == q { 4.0 + c as f64 } else { 0.5 });
            let mx = DVector::from_fn(d, |r, _| (r as f64 + 1.0) * if c == 0 { 1.0 } else { -1.0 });
            let mut cov = DMatrix::zeros(2 * d, 2 * d);
            cov.view_mut((0, 0), (d, d)).copy_from(&sxx);
            let svx = &a * &sxx;
            cov.view_mut((d, 0), (d, d)).copy_from(&svx);
            cov.view_mut((0, d), (d, d)).copy_from(&svx.transpose());
            cov.view_mut((d, d), (d, d)).copy_from(&(&svx * a.transpose() + DMatrix::identity(d, d) * 0.1));
            let cov = (&cov + cov.transpose()) * 0.5;
            let mv = &a * &mx;
            means.push(DVector::from_iterator(2 * d, mx.iter().chain(mv.iter()).copied()));
            covs.push(cov);
        }
        let gmm = Gmm::new(vec![0.4, 0.6], means, covs, "test ds").unwrap();
        DynamicsModel::new(gmm, DVector::zeros(d), "test ds").unwrap()
    }

    /// Norm coupling whose desired slave state is `Ψ · u` (u fixed direction).
    pub(crate) fn norm_coupling(master_dim: usize, slave_dim: usize) -> Coupling {
        let u = DVector::from_fn(slave_dim, |r, _| 1.0 / (r as f64 + 1.0)).normalize();
        let s2 = 25.0;
        let mut cov = DMatrix::zeros(slave_dim + 1, slave_dim + 1);
        cov[(0, 0)] = s2;
        for r in 0..slave_dim {
            cov[(r + 1, 0)] = s2 * u[r];
            cov[(0, r + 1)] = s2 * u[r];
            for q in 0..slave_dim {
                cov[(r + 1, q + 1)] = s2 * u[r] * u[q] + if r == q { 0.01 } else { 0.0 };
            }
        }
        let mean = DVector::from_iterator(slave_dim + 1, std::iter::once(5.0).chain(u.iter().map(|v| 5.0 * v)));
        let gmm = Gmm::new(vec![1.0], vec![mean], vec![cov], "test coupling").unwrap();
        Coupling::new(gmm, CouplingFn::Norm, master_dim, "test coupling").unwrap()
    }

    /// Eye 2-D → arm 3-D → hand 9-D.
    pub(crate) fn eye_arm_hand() -> CdsChain {
        let level = |m, s, rate| SlaveLevel {
            coupling: norm_coupling(m, s),
            ds: stable_ds(s, rate),
            gains: Gains::default(),
            tolerance: 1e-3,
        };
        CdsChain::new(stable_ds(2, 1.0), 1e-3, vec![level(2, 3, 2.0), level(3, 9, 3.0)]).unwrap()
    }
}

#[cfg(test)]
mod tests {
    use super::test_models::*;
    use super::*;
    use nalgebra::SVector;

    fn start(chain: &CdsChain) -> Vec<DVector<f64>> {
        let mut s = chain.zero_state();
        s[0] = DVector::from_vec(vec![30.0, -40.0]);
        s[1] = DVector::from_vec(vec![10.0, -5.0, 3.0]);
        s[2] = DVector::from_fn(9, |r, _| (r as f64 - 4.0) * 2.0);
        s
    }

    #[test]
    fn all_three_levels_reach_their_targets_and_the_slaves_follow_the_coupling() {
        let chain = eye_arm_hand();
        let mut s = start(&chain);
        let mut done = false;
        let mut max_lag_late = 0.0f64;
        let mut desired = DVector::zeros(3);
        for step in 0..20000 {
            done = chain.step(&mut s, 0.01);
            if done {
                break;
            }
            if step > 300 {
                chain.slaves[0].coupling.desired_into(s[0].as_slice(), desired.as_mut_slice());
                max_lag_late = max_lag_late.max((&s[1] - &desired).norm());
            }
        }
        assert!(done, "not converged: {:?}", s.iter().map(|v| v.norm()).collect::<Vec<_>>());
        assert!(s[0].norm() < 1e-3 && s[1].norm() < 1e-3 && s[2].norm() < 1e-3);
        // Once transients are over, the arm stays close to what the eye dictates.
        assert!(max_lag_late < 5.0, "arm lags its desired state by {max_lag_late}");
    }

    #[test]
    fn master_is_not_influenced_by_its_slaves() {
        let chain = eye_arm_hand();
        let mut a = start(&chain);
        let mut b = start(&chain);
        b[1] *= 3.0;
        b[2] *= -2.0;
        for _ in 0..100 {
            chain.step(&mut a, 0.01);
            chain.step(&mut b, 0.01);
        }
        assert_eq!(a[0], b[0]);
        assert_ne!(a[1], b[1]);
    }

    #[test]
    fn fixed_three_level_step_equals_dynamic_step() {
        let chain = eye_arm_hand();
        let fixed = chain.to_eye_arm_hand::<1, 1>().unwrap();
        let mut s = start(&chain);
        let mut f = CdsState {
            eye: RetinalError::new(SVector::from_column_slice(s[0].as_slice())),
            arm: PalmOffset::new(SVector::from_column_slice(s[1].as_slice())),
            hand: HandOffset::new(SVector::from_column_slice(s[2].as_slice())),
        };
        for _ in 0..500 {
            chain.step(&mut s, 0.01);
            fixed.step(&mut f, 0.01);
        }
        assert!((f.eye.px - SVector::<f64, 2>::from_column_slice(s[0].as_slice())).norm() < 1e-9);
        assert!((f.arm.m - SVector::<f64, 3>::from_column_slice(s[1].as_slice())).norm() < 1e-9);
        assert!((f.hand.rad - SVector::<f64, HAND_DOF>::from_column_slice(s[2].as_slice())).norm() < 1e-9);
        assert!(chain.to_eye_arm_hand::<2, 1>().is_err());
    }

    #[test]
    fn mismatched_levels_are_refused() {
        let bad = SlaveLevel {
            coupling: norm_coupling(2, 3),
            ds: stable_ds(4, 1.0),
            gains: Gains::default(),
            tolerance: 1e-3,
        };
        assert!(CdsChain::new(stable_ds(2, 1.0), 1e-3, vec![bad]).is_err());
        let bad_gain = SlaveLevel {
            coupling: norm_coupling(2, 3),
            ds: stable_ds(3, 1.0),
            gains: Gains { alpha: -1.0, beta: 1.0 },
            tolerance: 1e-3,
        };
        assert!(CdsChain::new(stable_ds(2, 1.0), 1e-3, vec![bad_gain]).is_err());
        let shifted =
            DynamicsModel::new(stable_ds(3, 1.0).gmm().clone(), DVector::from_element(3, 1.0), "shifted").unwrap();
        let bad_attractor =
            SlaveLevel { coupling: norm_coupling(2, 3), ds: shifted, gains: Gains::default(), tolerance: 1e-3 };
        let err = CdsChain::new(stable_ds(2, 1.0), 1e-3, vec![bad_attractor]).unwrap_err();
        assert!(err.to_string().contains("attractor"), "{err}");
    }
}
