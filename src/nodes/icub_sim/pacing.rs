//! Real-time pacing: sim time advances `real_time_factor` times as fast as wall time.
//!
//! With the pair `(w₀, t₀)` of the last restart, the step that reaches sim time `t` is due
//! at wall time `w₀ + (t − t₀) / rtf`; the node sleeps until then. A factor ≤ 0 runs as
//! fast as possible. A restart (factor changed, or after waiting for a controller) moves the
//! reference, so that earlier waiting is not counted as lag.

use std::time::Duration;

/// Pacing state, on an explicit wall clock (time since the node started).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pacer {
    real_time_factor: f64,
    wall_start: Duration,
    sim_start_ns: i64,
    /// The latest sim time asked about.
    last_sim_ns: i64,
}

impl Pacer {
    pub fn new(real_time_factor: f64, wall_now: Duration, sim_ns: i64) -> Self {
        Pacer { real_time_factor, wall_start: wall_now, sim_start_ns: sim_ns, last_sim_ns: sim_ns }
    }

    pub fn real_time_factor(&self) -> f64 {
        self.real_time_factor
    }

    /// Takes `(wall_now, sim_ns)` as the new reference.
    pub fn restart(&mut self, wall_now: Duration, sim_ns: i64) {
        self.wall_start = wall_now;
        self.sim_start_ns = sim_ns;
    }

    /// A new factor; restarts only when it changed.
    pub fn set_real_time_factor(&mut self, rtf: f64, wall_now: Duration, sim_ns: i64) {
        if rtf != self.real_time_factor {
            self.real_time_factor = rtf;
            self.restart(wall_now, sim_ns);
        }
    }

    /// How long to sleep before simulating past `sim_ns`; None when running free or late.
    /// Sim time earlier than the last asked about (a reset simulation) restarts the pacing from
    /// now, so it neither runs free until the old time is reached again nor stalls.
    pub fn wait(&mut self, wall_now: Duration, sim_ns: i64) -> Option<Duration> {
        if !(self.real_time_factor > 0.0) {
            return None;
        }
        if sim_ns < self.last_sim_ns {
            self.restart(wall_now, sim_ns);
        }
        self.last_sim_ns = sim_ns;
        let due_s = (sim_ns - self.sim_start_ns) as f64 * 1e-9 / self.real_time_factor;
        let due = Duration::try_from_secs_f64(due_s).ok()?;
        (self.wall_start + due).checked_sub(wall_now).filter(|w| !w.is_zero())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MS: Duration = Duration::from_millis(1);

    #[test]
    fn sleeps_until_the_step_is_due_and_not_when_late_or_free() {
        let mut p = Pacer::new(1.0, Duration::ZERO, 0);
        assert_eq!(p.wait(2 * MS, 5_000_000), Some(3 * MS));
        assert_eq!(p.wait(9 * MS, 5_000_000), None, "late: no sleep, no catch-up burst either");
        let mut half = Pacer::new(0.5, Duration::ZERO, 0);
        assert_eq!(half.wait(Duration::ZERO, 5_000_000), Some(10 * MS));
        assert_eq!(Pacer::new(0.0, Duration::ZERO, 0).wait(Duration::ZERO, 5_000_000), None);
    }

    #[test]
    fn a_new_factor_restarts_from_now() {
        let mut p = Pacer::new(1.0, Duration::ZERO, 0);
        p.set_real_time_factor(2.0, 100 * MS, 50_000_000);
        assert_eq!(p.wait(100 * MS, 60_000_000), Some(5 * MS));
        p.set_real_time_factor(2.0, 500 * MS, 90_000_000);
        assert_eq!(p.wait(100 * MS, 60_000_000), Some(5 * MS), "same factor: no restart");
    }

    #[test]
    fn sim_time_that_jumps_back_restarts_the_pacing_from_now() {
        let mut p = Pacer::new(1.0, Duration::ZERO, 0);
        assert_eq!(p.wait(4000 * MS, 4_000_000_000), None, "on time");
        // Reset to 1 ms: without a restart it would run free for 4 s of wall time.
        assert_eq!(p.wait(4000 * MS, 1_000_000), None, "the restart step itself");
        assert_eq!(p.wait(4000 * MS, 6_000_000), Some(5 * MS), "paced from the new reference");
    }
}
