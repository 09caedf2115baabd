//! The current task segment sent again while nothing changes. `/planner/segment` is latched
//! (transient local, keep last 1), but RustDDS did not always hand the last sample to a reader
//! that matched after it was written: in the suite DS nodes that started within 0.2 s of the
//! planner's last segment of a steady plan heard none, so the arm held still and the plan,
//! waiting for it, never changed (seen twice in the closed-loop test beside the obstacle,
//! seed 11, 2026-12-22). A receiver takes a repeated segment as the same goal.

/// When to send the last segment again (times in ns, the node's clock).
#[derive(Debug, Clone)]
pub struct ResendRule {
    period_ns: i64,
    last_sent_ns: Option<i64>,
}

impl ResendRule {
    /// Sends again `period` seconds after the last sending.
    pub fn every(period: f64) -> Self {
        ResendRule { period_ns: (period * 1e9) as i64, last_sent_ns: None }
    }

    /// A segment was sent at `now_ns`.
    pub fn sent(&mut self, now_ns: i64) {
        self.last_sent_ns = Some(now_ns);
    }

    /// Whether the last segment is due again at `now_ns` (never before one was sent; at once
    /// when the clock went back, as a restarted simulator's does).
    pub fn due(&self, now_ns: i64) -> bool {
        self.last_sent_ns.is_some_and(|t| now_ns - t >= self.period_ns || now_ns < t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn due_a_period_after_the_last_sending_and_not_before_the_first() {
        let mut r = ResendRule::every(0.5);
        assert!(!r.due(10_000_000_000), "nothing sent yet");
        r.sent(1_000_000_000);
        assert!(!r.due(1_400_000_000));
        assert!(r.due(1_500_000_000));
        r.sent(1_500_000_000);
        assert!(!r.due(1_700_000_000), "the period counts from the last sending");
        assert!(r.due(200_000_000), "the clock went back");
    }
}
