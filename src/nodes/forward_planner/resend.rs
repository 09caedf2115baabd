//! The current task segment sent again while nothing changes. `/planner/segment` is latched
//! (transient local, keep last 1), but RustDDS did not always hand the last sample to a reader
//! that matched after it was written: in the suite DS nodes that started within 0.2 s of the
//! planner's last segment of a steady plan heard none, so the arm held still and the plan,
//! waiting for it, never changed (seen twice in the closed-loop test beside the obstacle,
//! seed 11, 2026-12-22). A receiver takes a repeated segment as the same goal.

/// The last segment sent, and when to send it again (times in ns, the node's clock).
#[derive(Debug, Clone)]
pub struct ResendRule<T> {
    period_ns: i64,
    last: Option<(i64, T)>,
}

impl<T> ResendRule<T> {
    /// Sends again `period` seconds after the last sending.
    pub fn every(period: f64) -> Self {
        ResendRule { period_ns: (period * 1e9) as i64, last: None }
    }

    /// `item` was sent at `now_ns`.
    pub fn sent(&mut self, now_ns: i64, item: T) {
        self.last = Some((now_ns, item));
    }

    /// The last item if it is due again at `now_ns` (never before one was sent; at once when
    /// the clock went back, as a restarted simulator's does), counted as sent now.
    pub fn due(&mut self, now_ns: i64) -> Option<&T> {
        let period = self.period_ns;
        match &mut self.last {
            Some((t, item)) if now_ns - *t >= period || now_ns < *t => {
                *t = now_ns;
                Some(item)
            }
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn due_a_period_after_the_last_sending_and_not_before_the_first() {
        let mut r = ResendRule::every(0.5);
        assert_eq!(r.due(10_000_000_000), None, "nothing sent yet");
        r.sent(1_000_000_000, 'a');
        assert_eq!(r.due(1_400_000_000), None);
        assert_eq!(r.due(1_500_000_000), Some(&'a'));
        assert_eq!(r.due(1_700_000_000), None, "the period counts from the last sending");
        r.sent(1_800_000_000, 'b');
        assert_eq!(r.due(2_100_000_000), None, "a new item restarts the period");
        assert_eq!(r.due(200_000_000), Some(&'b'), "the clock went back");
    }
}
