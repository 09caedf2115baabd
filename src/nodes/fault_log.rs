//! Bad input from the network, logged once per kind: a publisher may invent names without
//! end, and neither the log nor the node's memory may grow with them.

use std::collections::BTreeSet;

/// Most distinct faults [`FaultLog`] remembers: a publisher may invent joint or object
/// names without end, and the node's memory must not grow with them.
pub const MAX_REMEMBERED_FAULTS: usize = 256;

/// What the node has logged of bad input: each fault (a kind and a name) once, at most
/// [`MAX_REMEMBERED_FAULTS`] of them; past that one line says that new ones go unlogged.
#[derive(Debug, Default)]
pub struct FaultLog {
    seen: BTreeSet<String>,
    full: bool,
}

impl FaultLog {
    /// Whether `fault` is new and is to be logged now.
    pub fn first(&mut self, fault: &str) -> bool {
        if self.seen.contains(fault) {
            return false;
        }
        if self.seen.len() >= MAX_REMEMBERED_FAULTS {
            if !self.full {
                self.full = true;
                tracing::warn!("{MAX_REMEMBERED_FAULTS} kinds of bad input logged: further ones are not");
            }
            return false;
        }
        self.seen.insert(fault.to_string());
        true
    }

    /// How many faults are remembered.
    pub fn remembered(&self) -> usize {
        self.seen.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_fault_is_logged_once_and_invented_names_do_not_grow_the_memory() {
        let mut log = FaultLog::default();
        assert!(log.first("right_arm/r_nope"));
        assert!(!log.first("right_arm/r_nope"), "once");
        for k in 0..10_000 {
            log.first(&format!("right_arm/invented_{k}"));
        }
        assert_eq!(log.remembered(), MAX_REMEMBERED_FAULTS);
        assert!(!log.first("right_arm/yet_another"));
    }
}
