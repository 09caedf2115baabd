//! The control period of a CDS node on the node's clock (sim time under `use_sim_time`):
//! a step is due every `period`, with `Δt` the time since the last step (at most
//! `max_steps_dt` periods, so that a pause is not integrated as one huge step).

/// Ticks every period of the node's clock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlClock {
    period_ns: i64,
    /// The grid point of the last tick.
    last_ns: Option<i64>,
    /// When the last step ran.
    last_step_ns: i64,
}

/// Longest Δt of one step, in periods.
const MAX_PERIODS: i64 = 3;

impl ControlClock {
    /// At `hz` (clamped to 1 Hz … 10 kHz).
    pub fn hz(hz: f64) -> Self {
        let hz = if hz.is_finite() { hz.clamp(1.0, 10_000.0) } else { 100.0 };
        ControlClock { period_ns: (1e9 / hz) as i64, last_ns: None, last_step_ns: 0 }
    }

    /// `Some(Δt)` in seconds when a step is due at `now_ns`. A clock that jumps back (a new
    /// simulator run) restarts the count.
    pub fn tick(&mut self, now_ns: i64) -> Option<f64> {
        match self.last_ns {
            None => {
                (self.last_ns, self.last_step_ns) = (Some(now_ns), now_ns);
                None
            }
            Some(last) if now_ns < last => {
                (self.last_ns, self.last_step_ns) = (Some(now_ns), now_ns);
                None
            }
            Some(last) if now_ns - last >= self.period_ns => {
                // keep the phase: a clock that ticks in coarse steps still gives `hz` on average
                let periods = (now_ns - last) / self.period_ns;
                let next = if periods > MAX_PERIODS { now_ns } else { last + periods * self.period_ns };
                let dt = (now_ns - self.last_step_ns).min(MAX_PERIODS * self.period_ns);
                (self.last_ns, self.last_step_ns) = (Some(next), now_ns);
                Some(dt as f64 / 1e9)
            }
            Some(_) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_once_per_period_with_a_bounded_step() {
        let mut c = ControlClock::hz(100.0);
        assert_eq!(c.tick(0), None);
        assert_eq!(c.tick(5_000_000), None);
        assert_eq!(c.tick(10_000_000), Some(0.01));
        assert_eq!(c.tick(15_000_000), None);
        assert_eq!(c.tick(21_000_000), Some(0.011), "on the 10 ms grid, not 10 ms after the last tick");
        assert_eq!(c.tick(30_000_000), Some(0.009));
        assert_eq!(c.tick(1_000_000_000), Some(0.03), "a pause is not one huge step");
        assert_eq!(c.tick(500_000_000), None, "clock went back: restart");
        assert_eq!(c.tick(512_000_000), Some(0.012));
    }
}
