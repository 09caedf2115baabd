//! What the planner says once: a failure once per run of failures of its kind (a distance out
//! of reach changes with every estimate), the grasp's side when it changes.

use super::core::PlanError;
use crate::plan::GraspChoice;

/// The kind of the last failure, until a plan succeeds.
#[derive(Debug, Default)]
pub struct FailureRun {
    last: Option<std::mem::Discriminant<PlanError>>,
}

impl FailureRun {
    /// Whether `err` is the first of its kind since the last success (or another kind).
    pub fn first_of_its_kind(&mut self, err: &PlanError) -> bool {
        let kind = std::mem::discriminant(err);
        self.last.replace(kind) != Some(kind)
    }

    pub fn succeeded(&mut self) {
        self.last = None;
    }
}

/// The azimuth the target was last grasped from.
#[derive(Debug, Default)]
pub struct GraspSide {
    azimuth: Option<f64>,
}

impl GraspSide {
    /// What to say of `grasp` when its side differs from the last one's.
    pub fn changed(&mut self, grasp: &GraspChoice) -> Option<String> {
        if self.azimuth == Some(grasp.azimuth) {
            return None;
        }
        self.azimuth = Some(grasp.azimuth);
        let fit = grasp.fit.map_or("no arm fit".to_string(), |f| {
            format!("arm {:.3} m from the others, hand within {:.1}°", f.clearance, f.orientation_error.to_degrees())
        });
        Some(format!("grasp from azimuth {:.0}° ({fit})", grasp.azimuth.to_degrees()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failure_is_said_once_per_run_of_its_kind() {
        let mut f = FailureRun::default();
        let far = |d| PlanError::Unreachable { distance: d };
        assert!(f.first_of_its_kind(&far(0.2)));
        assert!(!f.first_of_its_kind(&far(0.3)), "the same kind, another distance");
        assert!(f.first_of_its_kind(&PlanError::NoTarget("target".into())));
        f.succeeded();
        assert!(f.first_of_its_kind(&PlanError::NoTarget("target".into())));
    }
}
