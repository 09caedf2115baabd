//! The damped least-squares step with a secondary task in the null space and active-set
//! joint limits, shared by palm IK and gaze (Nakamura 1987; Chiaverini 1997; Buss 2004;
//! Baerlocher & Boulic 2004 for the active set):
//!
//! ```text
//!   J      = J_full · S                        (S: joints not blocked at a limit)
//!   J#     = Jᵀ (J Jᵀ + λ² I)⁻¹
//!   Δq     = J# e + (S − J# J) r               (r: the secondary, rest-posture step)
//!   |Δq|∞ ≤ max_joint_step                     (scaled down, direction kept)
//! ```
//!
//! A joint that the step would push through its limit leaves S and the step is recomputed
//! (at most three passes), so that the free joints compensate.

use nalgebra::{SMatrix, SVector};

/// Settings of one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DlsSettings {
    /// λ² of the damped inverse.
    pub damping_squared: f64,
    /// Largest joint change of one step (rad).
    pub max_joint_step: f64,
}

/// Passes of the active-set loop.
const ACTIVE_SET_PASSES: usize = 3;

/// One step `Δq` for task error `e` (M task rows, N joints). `blocked(Δq)` names the joints
/// that `Δq` would push through a limit. Zero if `J Jᵀ + λ² I` is singular.
#[inline]
pub fn dls_step<const M: usize, const N: usize>(
    jacobian: &SMatrix<f64, M, N>,
    task_error: &SVector<f64, M>,
    rest_step: &SVector<f64, N>,
    settings: DlsSettings,
    mut blocked: impl FnMut(&SVector<f64, N>) -> [bool; N],
) -> SVector<f64, N> {
    let mut free = SVector::<f64, N>::repeat(1.0);
    let mut dq = SVector::<f64, N>::zeros();
    for _pass in 0..ACTIVE_SET_PASSES {
        let mut js = *jacobian;
        for i in 0..N {
            if free[i] == 0.0 {
                js.column_mut(i).fill(0.0);
            }
        }
        let a: SMatrix<f64, M, M> = js * js.transpose() + SMatrix::<f64, M, M>::identity() * settings.damping_squared;
        let Some(a_inv) = a.try_inverse() else {
            return SVector::zeros();
        };
        let j_pinv: SMatrix<f64, N, M> = js.transpose() * a_inv;
        let rest = rest_step.component_mul(&free);
        dq = j_pinv * task_error + (rest - j_pinv * (js * rest));
        let largest = dq.amax();
        if largest > settings.max_joint_step {
            dq *= settings.max_joint_step / largest;
        }
        let mut changed = false;
        for (i, b) in blocked(&dq).into_iter().enumerate() {
            if b && free[i] != 0.0 {
                free[i] = 0.0;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    dq.component_mul(&free)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2x3, Vector2, Vector3};

    const SETTINGS: DlsSettings = DlsSettings { damping_squared: 1e-12, max_joint_step: 10.0 };

    #[test]
    fn solves_the_task_and_keeps_the_rest_step_in_the_null_space() {
        let j = Matrix2x3::new(1.0, 0.0, 1.0, 0.0, 1.0, 0.0);
        let e = Vector2::new(0.2, -0.1);
        let rest = Vector3::new(0.05, 0.0, -0.05);
        let dq = dls_step(&j, &e, &rest, SETTINGS, |_| [false; 3]);
        assert!((j * dq - e).norm() < 1e-9, "task solved");
        // the rest step lies in the null space (x − z direction) and is kept whole
        let null = Vector3::new(1.0, 0.0, -1.0).normalize();
        assert!((dq.dot(&null) - rest.dot(&null)).abs() < 1e-9);
    }

    #[test]
    fn a_blocked_joint_does_not_move_and_the_others_compensate() {
        let j = Matrix2x3::new(1.0, 0.0, 1.0, 0.0, 1.0, 0.0);
        let e = Vector2::new(0.2, -0.1);
        let dq = dls_step(&j, &e, &Vector3::zeros(), SETTINGS, |dq| [dq[0] > 0.0, false, false]);
        assert_eq!(dq[0], 0.0);
        assert!((j * dq - e).norm() < 1e-9, "joint 2 takes over");
        let capped =
            dls_step(&j, &e, &Vector3::zeros(), DlsSettings { max_joint_step: 0.01, ..SETTINGS }, |_| [false; 3]);
        assert!((capped.amax() - 0.01).abs() < 1e-12);
    }
}
