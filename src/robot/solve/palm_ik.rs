//! Palm-position inverse kinematics with a rest posture, over a fixed-size revolute chain
//! (torso 3 + arm 7 for the iCub reach).
//!
//! Problem (Pattacini, Nori, Natale, Metta, Sandini, "An experimental evaluation of a novel
//! minimum-jerk Cartesian controller for humanoid robots", IROS 2010, §III):
//!
//! ```text
//!   q* = argmin_q  (q − q_rest)ᵀ W (q − q_rest)
//!        s.t.      ‖x_d − p(q)‖ ≤ ε,   q_L ≤ q ≤ q_U
//! ```
//!
//! Pattacini solves it with IPOPT; here it is solved by the classic two-task iteration
//! (Nakamura 1987; Chiaverini 1997; Buss 2004), with the damped least-squares inverse
//! (damping λ) for the primary task and the rest posture projected into its null space:
//!
//! ```text
//!   e      = x_d − p(q)                       (step length capped at `max_task_step`)
//!   J      = ∂p/∂q · S                        (S: joints not blocked at a limit)
//!   J#     = Jᵀ (J Jᵀ + λ² I₃)⁻¹
//!   Δq     = J# e + (S − J# J) (−k_r W (q − q_rest))
//!   q     ← clamp(q + Δq, q_L, q_U)
//! ```
//!
//! With a hand orientation R_d (optional), the null-space step carries a secondary task
//! ahead of the rest posture (task-priority inverse kinematics, Siciliano & Slotine 1991):
//!
//! ```text
//!   e_ω    = log(R_d Rᵀ)                      (axis × angle, root frame)
//!   Ĵ      = J_ω (I − J# J)                   (J_ω: the angular rows of the Jacobian)
//!   Ĵ#     = Ĵᵀ (Ĵ Ĵᵀ + μ² I₃)⁻¹
//!   z      = Ĵ# (k_ω e_ω − J_ω J# e) + (I − Ĵ# Ĵ)(−k_r W (q − q_rest))
//! ```
//!
//! and z replaces the rest step above: the palm position stays exact, the hand turns toward
//! R_d as far as the position leaves it free, the rest posture takes what is left.
//!
//! A joint sitting on a limit whose step points outward is removed from S and the step is
//! recomputed (active-set clamping, Baerlocher & Boulic 2004; the step is
//! [`crate::robot::solve::dls`]). If the position error stops
//! decreasing above ε, the target is reported unreachable with the nearest point reached
//! (a local minimum of ‖x_d − p(q)‖ within the limits).

use nalgebra::{Matrix3, Point3, SMatrix, SVector, UnitQuaternion, Vector3};

use crate::robot::fixed_chain::FixedChain;
use crate::robot::solve::dls::{dls_step, DlsSettings};

/// Tuning of [`IkSolver`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSettings {
    /// Position tolerance ε (m).
    pub tolerance: f64,
    /// DLS damping λ (m).
    pub damping: f64,
    /// Gain k_r of the rest-posture task per iteration.
    pub rest_gain: f64,
    /// Largest Cartesian correction per iteration (m).
    pub max_task_step: f64,
    /// Largest joint change per iteration (rad).
    pub max_joint_step: f64,
    /// Iteration budget.
    pub max_iterations: usize,
    /// Iterations spent on the rest posture after the tolerance is met.
    pub rest_iterations: usize,
}

impl Default for IkSettings {
    fn default() -> Self {
        Self {
            tolerance: 2e-4,
            damping: 0.01,
            rest_gain: 0.1,
            max_task_step: 0.05,
            max_joint_step: 0.3,
            max_iterations: 300,
            rest_iterations: 10,
        }
    }
}

/// The secondary task: turn the palm frame toward `target` (root frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrientationTask {
    pub target: UnitQuaternion<f64>,
    /// Gain k_ω per iteration.
    pub gain: f64,
    /// Damping μ of the orientation inverse (rad).
    pub damping: f64,
}

impl OrientationTask {
    pub fn new(target: UnitQuaternion<f64>) -> Self {
        Self { target, gain: 0.3, damping: 0.05 }
    }
}

/// Result of an IK request: a typed outcome, not an error string.
#[derive(Debug, Clone, PartialEq)]
pub enum IkOutcome<const N: usize> {
    /// `‖x_d − p(q)‖ ≤ tolerance`.
    Reached { q: SVector<f64, N>, position: Point3<f64>, error: f64, iterations: usize },
    /// The target is out of reach: `nearest` is the closest point found, at `distance`.
    Unreachable { q: SVector<f64, N>, nearest: Point3<f64>, distance: f64, iterations: usize },
}

impl<const N: usize> IkOutcome<N> {
    /// The joint configuration of either outcome.
    pub fn q(&self) -> &SVector<f64, N> {
        match self {
            Self::Reached { q, .. } | Self::Unreachable { q, .. } => q,
        }
    }
    /// Whether the target was reached.
    pub fn reached(&self) -> bool {
        matches!(self, Self::Reached { .. })
    }
    /// Remaining distance to the target (m).
    pub fn distance(&self) -> f64 {
        match self {
            Self::Reached { error, .. } => *error,
            Self::Unreachable { distance, .. } => *distance,
        }
    }
    /// Iterations spent.
    pub fn iterations(&self) -> usize {
        match self {
            Self::Reached { iterations, .. } | Self::Unreachable { iterations, .. } => *iterations,
        }
    }
    fn with_iterations(mut self, n: usize) -> Self {
        match &mut self {
            Self::Reached { iterations, .. } | Self::Unreachable { iterations, .. } => *iterations = n,
        }
        self
    }
}

/// Position IK with a rest posture for a chain of `N` revolute joints.
#[derive(Debug, Clone)]
pub struct IkSolver<const N: usize> {
    pub chain: FixedChain<N>,
    pub settings: IkSettings,
    /// Diagonal of W (rest-posture weights, ≥ 0).
    pub rest_weights: SVector<f64, N>,
    /// The hand orientation to keep as far as the position allows, if any.
    pub orientation: Option<OrientationTask>,
}

impl<const N: usize> IkSolver<N> {
    pub fn new(chain: FixedChain<N>, settings: IkSettings) -> Self {
        Self { chain, settings, rest_weights: SVector::repeat(1.0), orientation: None }
    }

    /// Solves for the palm position `target`, starting from `q_start` (e.g. the current
    /// posture), pulled toward `q_rest`. Inputs must be finite (checked by callers that
    /// take user data, see `cli::kin`); `q_start` is clamped into the limits.
    ///
    /// If the first descent ends above the tolerance (a local minimum at the joint limits
    /// or a truly unreachable target), it is restarted from the rest posture and from the
    /// middle of the joint ranges; the best result is returned.
    pub fn solve(&self, target: &Point3<f64>, q_start: &SVector<f64, N>, q_rest: &SVector<f64, N>) -> IkOutcome<N> {
        let mut best = self.descend(target, q_start, q_rest);
        if best.reached() {
            return best;
        }
        let middle = (self.chain.lower + self.chain.upper) * 0.5;
        let halfway = (middle + q_rest) * 0.5;
        let mut total = best.iterations();
        for start in [q_rest, &halfway, &middle] {
            let attempt = self.descend(target, start, q_rest);
            total += attempt.iterations();
            if attempt.distance() < best.distance() {
                best = attempt;
            }
            if best.reached() {
                break;
            }
        }
        best.with_iterations(total)
    }

    /// One damped least-squares descent from `q_start`.
    pub fn descend(&self, target: &Point3<f64>, q_start: &SVector<f64, N>, q_rest: &SVector<f64, N>) -> IkOutcome<N> {
        let s = &self.settings;
        let mut q = self.chain.clamp(q_start);
        let mut best_error = f64::INFINITY;
        let mut stalled = 0usize;
        let mut settled = 0usize;
        let mut iterations = 0usize;
        loop {
            let (tip, full) = self.chain.jacobian(&q);
            let (p, jac) = (Point3::from(tip.translation.vector), full.fixed_rows::<3>(0).into_owned());
            let e = target - p;
            let err = e.norm();
            if err <= s.tolerance {
                settled += 1;
                if settled > s.rest_iterations {
                    return IkOutcome::Reached { q, position: p, error: err, iterations };
                }
            }
            if iterations >= s.max_iterations {
                break;
            }
            if err < best_error - 1e-7 {
                best_error = err;
                stalled = 0;
            } else if err > s.tolerance {
                stalled += 1;
                if stalled > 25 {
                    break;
                }
            }
            iterations += 1;
            let e_step = if err > s.max_task_step { e * (s.max_task_step / err) } else { e };
            let rest_step = -(q - q_rest).component_mul(&self.rest_weights) * s.rest_gain;
            // damping fades near the goal, so the null-space projection becomes exact there
            let lambda = s.damping * (err / (10.0 * s.tolerance)).min(1.0);
            let rest_step = match &self.orientation {
                Some(o) => {
                    let angular = full.fixed_rows::<3>(3).into_owned();
                    Self::orientation_step(o, &tip.rotation, &jac, &angular, &e_step, lambda, &rest_step)
                }
                None => rest_step,
            };
            let dq = self.step(&q, &jac, &e_step, &rest_step, lambda);
            q = self.chain.clamp(&(q + dq));
        }
        let (p, _) = self.chain.position_jacobian(&q);
        let distance = (target - p).norm();
        if distance <= s.tolerance {
            IkOutcome::Reached { q, position: p, error: distance, iterations }
        } else {
            IkOutcome::Unreachable { q, nearest: p, distance, iterations }
        }
    }

    /// `z = Ĵ# (k_ω e_ω − J_ω J# e) + (I − Ĵ# Ĵ) rest` with `Ĵ = J_ω (I − J# J)` (module doc).
    #[allow(clippy::too_many_arguments)]
    fn orientation_step(
        o: &OrientationTask,
        rotation: &UnitQuaternion<f64>,
        jac: &SMatrix<f64, 3, N>,
        angular: &SMatrix<f64, 3, N>,
        e: &Vector3<f64>,
        lambda: f64,
        rest: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        let damped_pinv = |j: &SMatrix<f64, 3, N>, damping: f64| -> Option<SMatrix<f64, N, 3>> {
            let a = j * j.transpose() + Matrix3::identity() * (damping * damping);
            a.try_inverse().map(|a_inv| j.transpose() * a_inv)
        };
        let Some(j_pinv) = damped_pinv(jac, lambda) else { return *rest };
        let null = SMatrix::<f64, N, N>::identity() - j_pinv * jac;
        let j_hat = angular * null;
        let Some(j_hat_pinv) = damped_pinv(&j_hat, o.damping) else { return *rest };
        let e_omega = (o.target * rotation.inverse()).scaled_axis();
        let first = j_pinv * e;
        j_hat_pinv * (e_omega * o.gain - angular * first) + (rest - j_hat_pinv * (j_hat * rest))
    }

    /// One DLS + null-space step ([`dls_step`]); a joint on a limit whose step points
    /// outward is blocked.
    #[inline]
    fn step(
        &self,
        q: &SVector<f64, N>,
        jac: &SMatrix<f64, 3, N>,
        e: &Vector3<f64>,
        rest_step: &SVector<f64, N>,
        lambda: f64,
    ) -> SVector<f64, N> {
        let settings = DlsSettings { damping_squared: lambda * lambda, max_joint_step: self.settings.max_joint_step };
        dls_step(jac, e, rest_step, settings, |dq| {
            std::array::from_fn(|i| {
                (q[i] <= self.chain.lower[i] + 1e-9 && dq[i] < 0.0)
                    || (q[i] >= self.chain.upper[i] - 1e-9 && dq[i] > 0.0)
            })
        })
    }
}
