//! When the planner gives the reach up (issue 9, bad input): the target has not been seen
//! for `target_timeout` (never since the start, or lost on the way), or it has stood out
//! of the arm's reach for `unreachable_timeout`. The planner then publishes a stop segment
//! with the reason: the gaze holds, the arm stops, the hand keeps its posture, and
//! `cds_reach demo` ends the run with that reason. A plan made again later (the target back
//! in view or in reach) ends the stop.
//!
//! A failure is timed from its first cycle on; a cycle of another failure starts the clock
//! again (a target lost after it was out of reach has been lost only since then).

use super::core::PlanError;

/// Which failure is being timed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Failure {
    NoTarget,
    Unreachable,
}

/// Times the planner's failures and says when to give up (times in ns, the node's clock).
#[derive(Debug, Clone)]
pub struct GiveUpRule {
    target_timeout_ns: i64,
    unreachable_timeout_ns: i64,
    failing: Option<(Failure, i64)>,
    given_up: bool,
}

impl GiveUpRule {
    /// `target_timeout` and `unreachable_timeout` in seconds.
    pub fn new(target_timeout: f64, unreachable_timeout: f64) -> Self {
        let ns = |s: f64| (s * 1e9) as i64;
        GiveUpRule {
            target_timeout_ns: ns(target_timeout),
            unreachable_timeout_ns: ns(unreachable_timeout),
            failing: None,
            given_up: false,
        }
    }

    /// One planner cycle at `now_ns` with its error (None: it planned, or needed no plan).
    /// Returns the reason once, on the cycle the reach is given up.
    pub fn observe(&mut self, now_ns: i64, error: Option<&PlanError>) -> Option<String> {
        let failure = match error {
            None => {
                (self.failing, self.given_up) = (None, false);
                return None;
            }
            Some(PlanError::NoTarget(_)) => Failure::NoTarget,
            Some(PlanError::Unreachable { .. }) => Failure::Unreachable,
            // a tagging error is a bad estimate of one cycle, not a reason to stop
            Some(PlanError::Tagging(_)) => return None,
        };
        let since = match self.failing {
            // the clock went back (a simulator restarted): time again from now
            Some((f, t)) if f == failure && t <= now_ns => t,
            _ => {
                self.failing = Some((failure, now_ns));
                now_ns
            }
        };
        let timeout = match failure {
            Failure::NoTarget => self.target_timeout_ns,
            Failure::Unreachable => self.unreachable_timeout_ns,
        };
        if self.given_up || now_ns - since < timeout {
            return None;
        }
        self.given_up = true;
        let waited = (now_ns - since) as f64 * 1e-9;
        error.map(|e| format!("{e} (for {waited:.1} s)"))
    }

    /// Whether the reach is given up now.
    pub fn given_up(&self) -> bool {
        self.given_up
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: i64 = 1_000_000_000;

    #[test]
    fn an_unseen_target_gives_the_reach_up_once_after_the_timeout() {
        let mut rule = GiveUpRule::new(3.0, 0.5);
        let unseen = PlanError::NoTarget("target".into());
        assert_eq!(rule.observe(S, Some(&unseen)), None);
        assert_eq!(rule.observe(3 * S, Some(&unseen)), None, "2 s of 3");
        let reason = rule.observe(4 * S, Some(&unseen)).expect("given up after 3 s");
        assert!(reason.contains("the target `target` is not seen") && reason.contains("3.0 s"), "{reason}");
        assert!(rule.given_up());
        assert_eq!(rule.observe(5 * S, Some(&unseen)), None, "said once");
    }

    #[test]
    fn a_plan_ends_the_stop_and_restarts_the_clock() {
        let mut rule = GiveUpRule::new(3.0, 0.5);
        let far = PlanError::Unreachable { distance: 0.2 };
        assert_eq!(rule.observe(0, Some(&far)), None);
        let reason = rule.observe(S, Some(&far)).expect("out of reach for 0.5 s");
        assert!(reason.contains("out of reach by 0.200 m"), "{reason}");
        assert_eq!(rule.observe(2 * S, None), None);
        assert!(!rule.given_up(), "in reach again");
        assert_eq!(rule.observe(3 * S, Some(&far)), None, "timed again from 3 s");
        assert!(rule.observe(3 * S + S / 2, Some(&far)).is_some());
    }

    #[test]
    fn another_failure_is_timed_from_its_own_start() {
        let mut rule = GiveUpRule::new(3.0, 0.5);
        assert_eq!(rule.observe(0, Some(&PlanError::Unreachable { distance: 0.1 })), None);
        let unseen = PlanError::NoTarget("target".into());
        assert_eq!(rule.observe(S, Some(&unseen)), None);
        assert_eq!(rule.observe(3 * S, Some(&unseen)), None, "lost for 2 s only");
        assert!(rule.observe(4 * S, Some(&unseen)).is_some());
    }

    #[test]
    fn a_clock_that_went_back_times_again() {
        let mut rule = GiveUpRule::new(3.0, 0.5);
        let unseen = PlanError::NoTarget("target".into());
        assert_eq!(rule.observe(10 * S, Some(&unseen)), None);
        assert_eq!(rule.observe(S, Some(&unseen)), None);
        assert_eq!(rule.observe(3 * S, Some(&unseen)), None, "2 s since the jump back");
        assert!(rule.observe(4 * S, Some(&unseen)).is_some());
    }
}
