//! What the simulator publishes after a physics step, each stream at its own rate in
//! sim time.

/// True once every `period_ns` of sim time, on the multiples of the period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Every {
    period_ns: i64,
    next_ns: i64,
}

impl Every {
    /// At `hz` (a rate ≤ 0 or non-finite fires every call).
    pub fn hz(hz: f64) -> Self {
        let period = if hz.is_finite() && hz > 0.0 { (1e9 / hz).round().max(1.0) } else { 1.0 };
        Every { period_ns: period as i64, next_ns: 0 }
    }

    /// Whether the stream is due at sim time `now_ns`; if so the next is one period on.
    /// Time that went back by more than a period (a reset simulation, a replayed clock)
    /// starts the schedule again from `now_ns`, so the stream does not fall silent until
    /// time has caught up.
    pub fn due(&mut self, now_ns: i64) -> bool {
        if now_ns >= self.next_ns || now_ns < self.next_ns - 2 * self.period_ns {
            self.next_ns = now_ns - now_ns.rem_euclid(self.period_ns) + self.period_ns;
            true
        } else {
            false
        }
    }
}

/// Rates of the published streams (Hz, sim time).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rates {
    pub clock: f64,
    pub joint_states: f64,
    pub cameras: f64,
    pub ground_truth: f64,
}

/// What is due after one step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Due {
    pub clock: bool,
    pub joint_states: bool,
    pub cameras: bool,
    pub ground_truth: bool,
}

/// The streams' schedules; cameras only when rendering is on.
#[derive(Debug, Clone)]
pub struct PublishSchedule {
    clock: Every,
    joint_states: Every,
    cameras: Option<Every>,
    ground_truth: Every,
}

impl PublishSchedule {
    pub fn new(rates: Rates, cameras: bool) -> Self {
        PublishSchedule {
            clock: Every::hz(rates.clock),
            joint_states: Every::hz(rates.joint_states),
            cameras: cameras.then(|| Every::hz(rates.cameras)),
            ground_truth: Every::hz(rates.ground_truth),
        }
    }

    /// What to publish at sim time `now_ns`.
    pub fn due(&mut self, now_ns: i64) -> Due {
        Due {
            clock: self.clock.due(now_ns),
            joint_states: self.joint_states.due(now_ns),
            cameras: self.cameras.as_mut().is_some_and(|c| c.due(now_ns)),
            ground_truth: self.ground_truth.due(now_ns),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_stream_fires_at_its_rate_over_one_second_of_1_ms_steps() {
        let rates = Rates { clock: 200.0, joint_states: 100.0, cameras: 30.0, ground_truth: 30.0 };
        let mut s = PublishSchedule::new(rates, true);
        let mut n = [0u32; 4];
        for step in 0..1000 {
            let d = s.due(step * 1_000_000);
            for (k, b) in [d.clock, d.joint_states, d.cameras, d.ground_truth].into_iter().enumerate() {
                n[k] += b as u32;
            }
        }
        assert_eq!(n[0], 200);
        assert_eq!(n[1], 100);
        assert_eq!(n[2], 30, "{n:?}");
        assert_eq!(n[3], 30);
        let mut off = PublishSchedule::new(rates, false);
        assert!(!(1..=100).any(|t| off.due(t * 1_000_000).cameras));
    }

    #[test]
    fn a_step_longer_than_the_period_fires_once_not_in_a_burst() {
        let mut e = Every::hz(100.0);
        assert!(e.due(0));
        assert!(e.due(55_000_000));
        assert!(!e.due(56_000_000));
        assert!(e.due(60_000_000));
    }

    #[test]
    fn time_that_goes_back_starts_the_schedule_again() {
        let mut e = Every::hz(100.0);
        assert!(e.due(5_000_000_000));
        assert!(e.due(1_000_000), "5 s back: fires at once, not in 5 s");
        assert!(!e.due(2_000_000));
        assert!(e.due(10_000_000));
        assert!(!e.due(9_500_000), "back by less than a period: waits for the next one");
    }
}
