//! One DS of the CDS as a node runs it: Algorithm 1's update of one level
//! ([`slave_update`], seed 002 Algorithm 1), with ξ̃ the coupling's desired state (0 for the
//! master, the gaze).
//!
//! The state is an offset from the current goal. When the goal moves (a new segment, a
//! perturbed object), the state moves the other way so that the point in task space is
//! kept: `ξ ← ξ + (g_old − g_new)`; states are relative to the objects, so a jump changes
//! them at once (seed 002 lines 458, 468).
//!
//! With a largest acceleration `a` (the arm's; none by default, as Algorithm 1), the velocity
//! a step applies moves from the last one by at most `a Δt`:
//! `ξ̇ₜ = ξ̇ₜ₋₁ + (α f̂(Δξ) − ξ̇ₜ₋₁) · min(1, a Δt / ‖α f̂(Δξ) − ξ̇ₜ₋₁‖)`, `ξ ← ξ + ξ̇ₜ Δt`. A SEDS
//! model's velocity is largest where the reach starts (‖ξ̇‖ ≈ 1.9 s⁻¹ · ‖ξ‖ for the arm), so
//! without a bound the palm is asked for its top speed in the first cycle; a person's speed
//! rises from zero (seed 002 Fig. 4). A new segment (reset) starts from rest; a moved goal
//! keeps the velocity.

use nalgebra::SVector;

use crate::ds::cascade::slave_update;
use crate::ds::dynamics::FixedDynamics;
use crate::types::Gains;

/// A DS level with its state.
#[derive(Debug, Clone)]
pub struct DsLevel<const D: usize> {
    ds: FixedDynamics<D>,
    pub gains: Gains,
    /// `‖ξ‖` below which the level is at its attractor.
    pub tolerance: f64,
    state: Option<SVector<f64, D>>,
    velocity: SVector<f64, D>,
    desired: SVector<f64, D>,
    /// `‖ξ‖` when the current goal was set (for the phase).
    start_norm: f64,
    /// Largest change of ξ̇ per second (units of ξ / s²), if bounded.
    max_acceleration: Option<f64>,
}

impl<const D: usize> DsLevel<D> {
    pub fn new(ds: FixedDynamics<D>, gains: Gains, tolerance: f64) -> Self {
        DsLevel {
            ds,
            gains,
            tolerance,
            state: None,
            velocity: SVector::zeros(),
            desired: SVector::zeros(),
            start_norm: 0.0,
            max_acceleration: None,
        }
    }

    /// Bounds the change of ξ̇ to `a` per second (`a` ≤ 0 or not finite: unbounded).
    pub fn with_max_acceleration(mut self, a: f64) -> Self {
        self.max_acceleration = (a.is_finite() && a > 0.0).then_some(a);
        self
    }

    /// The state ξ, once set.
    pub fn state(&self) -> Option<&SVector<f64, D>> {
        self.state.as_ref()
    }

    pub fn velocity(&self) -> &SVector<f64, D> {
        &self.velocity
    }

    pub fn desired(&self) -> &SVector<f64, D> {
        &self.desired
    }

    /// Sets ξ (measured at the start, or re-measured after a change of target).
    pub fn reset(&mut self, state: SVector<f64, D>) {
        self.start_norm = state.norm();
        self.state = Some(state);
        self.velocity = SVector::zeros();
    }

    /// The goal moved by `goal_change`: the state moves the other way.
    pub fn shift_goal(&mut self, goal_change: &SVector<f64, D>) {
        if let Some(s) = self.state.as_mut() {
            *s -= goal_change;
            self.start_norm = s.norm();
        }
    }

    /// The coupling's desired state ξ̃ (stays until the next one).
    pub fn set_desired(&mut self, desired: SVector<f64, D>) {
        if desired.iter().all(|v| v.is_finite()) {
            self.desired = desired;
        }
    }

    /// One step of `dt` seconds ([`slave_update`]); nothing before the state is set. A
    /// velocity that is not finite leaves the state and the last velocity as they were.
    pub fn step(&mut self, dt: f64) -> Option<&SVector<f64, D>> {
        let s = self.state.as_mut()?;
        let before = *s;
        let (mut delta, mut v) = (SVector::<f64, D>::zeros(), SVector::<f64, D>::zeros());
        let ds = &self.ds;
        let f = |d: &[f64], v: &mut [f64]| v.copy_from_slice(ds.velocity(&SVector::from_column_slice(d)).as_slice());
        if slave_update(
            s.as_mut_slice(),
            self.desired.as_slice(),
            self.gains,
            dt,
            delta.as_mut_slice(),
            v.as_mut_slice(),
            f,
        ) {
            if let Some(a) = self.max_acceleration {
                let change = v - self.velocity;
                let most = a * dt;
                if change.norm() > most {
                    v = self.velocity + change * (most / change.norm());
                    *s = before + v * dt;
                }
            }
            self.velocity = v;
        }
        Some(s)
    }

    /// `‖ξ‖ < tolerance`.
    pub fn at_attractor(&self) -> bool {
        self.state.is_some_and(|s| s.norm() < self.tolerance)
    }

    /// 0 when the goal was set, 1 at the attractor.
    pub fn phase(&self) -> f64 {
        match self.state {
            Some(s) if self.start_norm > 0.0 => (1.0 - s.norm() / self.start_norm).clamp(0.0, 1.0),
            Some(_) => 1.0,
            None => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::model_file::LoadedModel;
    use crate::data::starter_models::linear_dynamics;

    fn level() -> DsLevel<3> {
        let LoadedModel::Dynamics(d) = linear_dynamics("t", 3, 2.0, 0.1, "m").unwrap().to_model().unwrap() else {
            panic!()
        };
        DsLevel::new(d.to_fixed().unwrap(), Gains::default(), 1e-3)
    }

    #[test]
    fn follows_the_desired_state_and_reaches_the_attractor_when_it_is_zero() {
        let mut l = level();
        assert!(l.step(0.01).is_none(), "no state yet");
        l.reset(SVector::from([0.2, 0.0, 0.0]));
        l.set_desired(SVector::from([0.1, 0.0, 0.0]));
        for _ in 0..500 {
            l.step(0.01);
        }
        assert!((l.state().unwrap()[0] - 0.1).abs() < 1e-3, "held at the desired state");
        l.set_desired(SVector::zeros());
        for _ in 0..1000 {
            l.step(0.01);
        }
        assert!(l.at_attractor() && l.phase() > 0.99);
    }

    #[test]
    fn a_bounded_acceleration_starts_the_level_from_rest_and_still_reaches_the_attractor() {
        let mut free = level();
        let mut bounded = level().with_max_acceleration(0.5);
        for l in [&mut free, &mut bounded] {
            l.reset(SVector::from([0.2, 0.0, 0.0]));
            l.step(0.01);
        }
        assert!(free.velocity().norm() > 0.3, "the model's own start: {}", free.velocity().norm());
        assert!((bounded.velocity().norm() - 0.005).abs() < 1e-12, "a Δt = 0.005: {}", bounded.velocity().norm());
        for _ in 0..3000 {
            bounded.step(0.01);
        }
        assert!(bounded.at_attractor(), "{:?}", bounded.state());
        assert!(level().with_max_acceleration(0.0).max_acceleration.is_none());
    }

    #[test]
    fn a_goal_change_keeps_the_point_in_task_space() {
        let mut l = level();
        let goal = SVector::from([1.0, 2.0, 3.0]);
        l.reset(SVector::from([0.2, 0.0, 0.0]));
        let point = goal + l.state().unwrap();
        let new_goal = SVector::from([1.0, 2.05, 3.0]);
        l.shift_goal(&(new_goal - goal));
        assert!((new_goal + l.state().unwrap() - point).norm() < 1e-12);
        l.set_desired(SVector::from([f64::NAN, 0.0, 0.0]));
        assert_eq!(l.desired(), &SVector::<f64, 3>::zeros(), "NaN desired state refused");
    }
}
