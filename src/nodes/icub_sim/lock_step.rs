//! Lock-step with a controller: after each joint state the simulator waits for a command
//! (or a timeout) before it simulates on, so that a slow controller sees every state.

use std::time::Duration;

/// Lock-step state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LockStep {
    enabled: bool,
    timeout: Duration,
    awaiting: bool,
}

impl LockStep {
    pub fn new(enabled: bool, timeout: Duration) -> Self {
        LockStep { enabled, timeout, awaiting: false }
    }

    /// A joint state went out: wait for the controller's answer (if enabled).
    pub fn joint_state_published(&mut self) {
        self.awaiting = self.enabled;
    }

    /// Whether to keep waiting, having received `commands` so far after `waited`.
    pub fn keep_waiting(&self, commands: usize, waited: Duration) -> bool {
        self.awaiting && commands == 0 && waited < self.timeout
    }

    /// The wait is over; true if there was one (the pacer restarts: waiting is not lag).
    pub fn end_wait(&mut self) -> bool {
        std::mem::replace(&mut self.awaiting, false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn waits_after_a_joint_state_until_a_command_or_the_timeout() {
        let mut l = LockStep::new(true, Duration::from_millis(500));
        assert!(!l.keep_waiting(0, Duration::ZERO), "nothing published yet");
        l.joint_state_published();
        assert!(l.keep_waiting(0, Duration::from_millis(10)));
        assert!(!l.keep_waiting(1, Duration::from_millis(10)), "answered");
        assert!(!l.keep_waiting(0, Duration::from_millis(500)), "timed out");
        assert!(l.end_wait());
        assert!(!l.end_wait());
        let mut off = LockStep::new(false, Duration::from_millis(500));
        off.joint_state_published();
        assert!(!off.keep_waiting(0, Duration::ZERO));
    }
}
