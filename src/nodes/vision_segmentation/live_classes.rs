//! The colour classes as live parameters: read again every [`CLASS_PARAM_PERIOD`]; a new set
//! replaces the pipeline's, one the pipeline refuses is said once and not offered again.

use std::time::Duration;

use tracing::Level;

use super::core::VisionCore;
use crate::vision::ColourClassConfig;

/// How often the live class parameters are read again.
pub const CLASS_PARAM_PERIOD: Duration = Duration::from_millis(200);

/// When the class parameters are read again, and the last set the pipeline refused.
#[derive(Debug, Default)]
pub struct LiveClasses {
    last_read_ns: i64,
    refused: Option<Vec<ColourClassConfig>>,
}

impl LiveClasses {
    /// Whether the parameters are to be read again at `wall_ns` (nanoseconds since the start).
    pub fn due(&mut self, wall_ns: i64) -> bool {
        let due = wall_ns - self.last_read_ns >= CLASS_PARAM_PERIOD.as_nanos() as i64;
        if due {
            self.last_read_ns = wall_ns;
        }
        due
    }

    /// The classes read from the parameters (or why they could not be): given to `core` if
    /// they changed; what to log.
    pub fn offer(
        &mut self,
        core: &mut VisionCore,
        read: Result<Vec<ColourClassConfig>, impl std::fmt::Display>,
    ) -> Option<(Level, String)> {
        match read {
            Ok(classes) if classes != core.classes() && self.refused.as_ref() != Some(&classes) => {
                match core.set_classes(classes.clone()) {
                    Ok(()) => Some((Level::INFO, "colour classes updated from the parameters".into())),
                    Err(e) => {
                        self.refused = Some(classes);
                        Some((Level::WARN, format!("colour classes not changed: {e}")))
                    }
                }
            }
            Ok(_) => None,
            Err(e) => Some((Level::WARN, format!("colour classes not changed: {e}"))),
        }
    }
}
