//! A control node that has commanded nothing for a while after its start says once which of
//! its inputs it still waits for: a reach that never begins then names the missing input in
//! the node's log and on `/rosout`, instead of a silent hold (the node holds either way).

use std::time::Duration;

/// How long a control node may command nothing after its start before it says why.
pub const FIRST_COMMAND_PATIENCE: Duration = Duration::from_secs(5);

/// One node's wait for its first command.
#[derive(Debug, Clone)]
pub struct FirstCommand {
    /// When the wait began (the node's wall clock, nanoseconds).
    since_ns: i64,
    patience: Duration,
    state: Wait,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Wait {
    Waiting,
    /// The missing inputs were reported.
    Reported,
    Commanded,
}

/// One input the node needs before its first command, and whether it has it.
#[derive(Debug, Clone, Copy)]
pub struct Need {
    /// What the input is (a topic name, "/clock", …).
    pub what: &'static str,
    pub has: bool,
}

impl FirstCommand {
    /// The wait begins at `now_ns`; the missing inputs are reported after `patience`.
    pub fn new(now_ns: i64, patience: Duration) -> Self {
        FirstCommand { since_ns: now_ns, patience, state: Wait::Waiting }
    }

    /// The node published a command: nothing is reported any more.
    pub fn commanded(&mut self) {
        self.state = Wait::Commanded;
    }

    /// No command has come yet and the wait has not been reported.
    pub fn waiting(&self) -> bool {
        self.state == Wait::Waiting
    }

    /// At `now_ns`: once the node has commanded nothing for `patience`, the message to log
    /// naming the inputs of `needs` that are missing (None before that, and after it once).
    pub fn overdue(&mut self, now_ns: i64, needs: &[Need]) -> Option<String> {
        let waited = Duration::from_nanos(now_ns.saturating_sub(self.since_ns).max(0) as u64);
        if self.state != Wait::Waiting || waited < self.patience {
            return None;
        }
        self.state = Wait::Reported;
        let missing: Vec<&str> = needs.iter().filter(|n| !n.has).map(|n| n.what).collect();
        let after = format!("no command {:.0} s after the start", self.patience.as_secs_f64());
        Some(if missing.is_empty() {
            format!("{after}, with every input heard (stopped or held)")
        } else {
            format!("{after}: nothing heard yet on {}; holding", missing.join(", "))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SECOND: i64 = 1_000_000_000;

    #[test]
    fn names_the_missing_inputs_once_after_its_patience() {
        let mut w = FirstCommand::new(0, Duration::from_secs(3));
        let needs = [Need { what: "/planner/segment", has: false }, Need { what: "/clock", has: true }];
        assert_eq!(w.overdue(2 * SECOND, &needs), None, "still within its patience");
        let said = w.overdue(3 * SECOND, &needs).expect("overdue");
        assert!(said.contains("/planner/segment") && !said.contains("/clock"), "{said}");
        assert_eq!(w.overdue(9 * SECOND, &needs), None, "reported once");
    }

    #[test]
    fn a_node_that_commanded_reports_nothing() {
        let mut w = FirstCommand::new(0, Duration::from_secs(3));
        w.commanded();
        assert_eq!(w.overdue(10 * SECOND, &[Need { what: "/clock", has: false }]), None);
    }
}
