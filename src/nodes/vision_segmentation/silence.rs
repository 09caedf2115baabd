//! What vision says while no stereo pair completes (no images, one camera dead, stamps that
//! never pair): fed by completed pairs, not by images, so that images that keep flowing do not
//! hide a dead camera. Past `image_timeout` every class is reported as not seen, again every
//! [`SILENCE_REPORT_PERIOD`], never a stale position; also before the first pair, once the
//! deadline has passed since the start.

use std::time::Duration;

use tracing::Level;

use crate::nodes::watchdog::{Watchdog, WatchdogEvent};

/// How often "every class not seen" is published while the pairs stay silent.
pub const SILENCE_REPORT_PERIOD: Duration = Duration::from_millis(200);

/// The stereo pairs' silence, on the node's wall clock (nanoseconds since its start).
#[derive(Debug, Clone)]
pub struct PairSilence {
    watchdog: Watchdog,
    timeout: Duration,
    pairs: u64,
    last_report_ns: i64,
}

impl PairSilence {
    pub fn new(image_timeout: Duration) -> Self {
        PairSilence {
            watchdog: Watchdog::new("stereo pairs", image_timeout),
            timeout: image_timeout,
            pairs: 0,
            last_report_ns: 0,
        }
    }

    /// The stereo pairs completed so far.
    pub fn pairs(&self) -> u64 {
        self.pairs
    }

    /// `n` stereo pairs completed at `wall_ns`: what to log.
    pub fn completed(&mut self, n: usize, wall_ns: i64) -> Vec<(Level, String)> {
        let mut said = Vec::new();
        if n == 0 {
            return said;
        }
        if self.watchdog.feed(wall_ns) == Some(WatchdogEvent::Recovered) {
            said.push((Level::INFO, "stereo pairs are back".to_string()));
        }
        if self.pairs == 0 {
            said.push((Level::INFO, "first stereo pair processed".to_string()));
        }
        self.pairs += n as u64;
        said
    }

    /// At `wall_ns`, with `unmatched` images so far: what to log, and whether to publish every
    /// class as not seen now.
    pub fn check(&mut self, wall_ns: i64, unmatched: u64) -> (Option<(Level, String)>, bool) {
        let said = match self.watchdog.check(wall_ns) {
            (_, Some(WatchdogEvent::Expired { silent_for })) => Some((
                Level::WARN,
                format!(
                    "no stereo pair for {:.1} s ({unmatched} unmatched images): reporting every class as not seen",
                    silent_for.as_secs_f64()
                ),
            )),
            _ => None,
        };
        let waited = self.pairs > 0 || wall_ns > self.timeout.as_nanos() as i64;
        let due = wall_ns - self.last_report_ns > SILENCE_REPORT_PERIOD.as_nanos() as i64;
        let report = self.watchdog.must_hold(wall_ns) && waited && due;
        if report {
            self.last_report_ns = wall_ns;
        }
        (said, report)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MS: i64 = 1_000_000;

    #[test]
    fn silent_pairs_report_every_class_not_seen_every_period_and_say_so_once() {
        let mut s = PairSilence::new(Duration::from_secs(1));
        assert_eq!(s.check(500 * MS, 0), (None, false), "before the deadline");
        assert_eq!(s.check(1001 * MS, 0), (None, true), "the deadline passed since the start, no pair yet");
        assert!(!s.check(1100 * MS, 0).1, "within the period");
        assert!(s.check(1300 * MS, 0).1);
        let said = s.completed(2, 1400 * MS);
        assert_eq!(said, [(Level::INFO, "first stereo pair processed".to_string())]);
        assert_eq!(s.pairs(), 2);
        assert_eq!(s.check(1500 * MS, 0), (None, false), "pairs flow");
        let (said, report) = s.check(2500 * MS, 7);
        assert!(report);
        let (level, text) = said.expect("the silence said");
        assert!(level == Level::WARN && text.contains("no stereo pair for 1.1 s (7 unmatched images)"), "{text}");
        assert_eq!(s.check(2800 * MS, 7).0, None, "said once");
        assert_eq!(s.completed(1, 2900 * MS), [(Level::INFO, "stereo pairs are back".to_string())]);
    }
}
