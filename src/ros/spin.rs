//! The loop every node runs, written once: take what arrived, step the core, publish,
//! until shutdown is requested.

use std::time::{Duration, Instant};

use super::shell::NodeShell;

/// Calls `cycle` about every `period` (wall time) until SIGINT/SIGTERM or until `cycle`
/// returns `Ok(false)` or an error. `cycle` drains its inboxes, steps its core and
/// publishes; the sleep after a cycle is what is left of the period.
pub fn spin_every(
    shell: &mut NodeShell,
    period: Duration,
    mut cycle: impl FnMut(&mut NodeShell) -> anyhow::Result<bool>,
) -> anyhow::Result<()> {
    while !shell.shutdown.requested() {
        let started = Instant::now();
        if !cycle(shell)? {
            break;
        }
        if let Some(rest) = period.checked_sub(started.elapsed()) {
            std::thread::sleep(rest);
        }
    }
    Ok(())
}
