//! Deadlines on inputs: an input silent past its deadline puts the node in its
//! declared safe state until the input speaks again.

use std::time::Duration;

/// What a watchdog check found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WatchdogState {
    /// Never fed yet.
    Waiting,
    /// Fed within the deadline.
    Alive,
    /// Silent past the deadline.
    Expired,
}

/// A transition the node should log once.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WatchdogEvent {
    Expired { silent_for: Duration },
    Recovered,
}

/// Tracks the last time one input was heard, in the node's own clock (sim or wall
/// time, nanoseconds), so that tests drive it without sleeping.
#[derive(Debug, Clone)]
pub struct Watchdog {
    name: String,
    deadline: Duration,
    last_fed_ns: Option<i64>,
    expired: bool,
}

impl Watchdog {
    pub fn new(name: impl Into<String>, deadline: Duration) -> Self {
        Watchdog { name: name.into(), deadline, last_fed_ns: None, expired: false }
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    /// The input was heard at `now_ns`.
    pub fn feed(&mut self, now_ns: i64) -> Option<WatchdogEvent> {
        self.last_fed_ns = Some(now_ns);
        if std::mem::replace(&mut self.expired, false) {
            Some(WatchdogEvent::Recovered)
        } else {
            None
        }
    }

    /// The state at `now_ns`, and the transition if one happened since the last check.
    pub fn check(&mut self, now_ns: i64) -> (WatchdogState, Option<WatchdogEvent>) {
        let Some(last) = self.last_fed_ns else {
            return (WatchdogState::Waiting, None);
        };
        // A clock that jumped backwards (sim restart) counts as silence of zero.
        let silent = Duration::from_nanos(now_ns.saturating_sub(last).max(0) as u64);
        if silent > self.deadline {
            let event = (!self.expired).then_some(WatchdogEvent::Expired { silent_for: silent });
            self.expired = true;
            (WatchdogState::Expired, event)
        } else {
            (WatchdogState::Alive, None)
        }
    }

    /// True when the node must hold its safe state (never fed, or expired).
    pub fn must_hold(&mut self, now_ns: i64) -> bool {
        self.check(now_ns).0 != WatchdogState::Alive
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expires_once_and_recovers() {
        let ms = 1_000_000;
        let mut w = Watchdog::new("joint_states", Duration::from_millis(100));
        assert_eq!(w.check(0), (WatchdogState::Waiting, None));
        assert!(w.must_hold(0));
        w.feed(0);
        assert_eq!(w.check(50 * ms).0, WatchdogState::Alive);
        let (s, e) = w.check(150 * ms);
        assert_eq!(s, WatchdogState::Expired);
        assert!(matches!(e, Some(WatchdogEvent::Expired { .. })));
        assert_eq!(w.check(200 * ms), (WatchdogState::Expired, None));
        assert_eq!(w.feed(210 * ms), Some(WatchdogEvent::Recovered));
        assert!(!w.must_hold(220 * ms));
    }
}
