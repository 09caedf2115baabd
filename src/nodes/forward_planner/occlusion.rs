//! Vision's estimates near the hand, as the planner keeps them.
//!
//! Near the hand, vision's estimates drift and jump by centimetres (the hand occludes part
//! of the object's silhouette and its centroid slides): within `hold_distance` of the palm
//! an object keeps the position it had when the palm came that near, so that the palm does
//! not chase, and push, the object it is about to grasp, unless one estimate differs from
//! the one before by more than `jump_distance` along the table (a perturbation: the object
//! jumps between two frames, an occlusion slides over several; the objects stand on the
//! table, so a jump in height is the hand hiding part of the silhouette — measured in the
//! closed-loop bags: the perturbations move 5 cm with |Δz| < 2 mm, the occlusions jump 3.5–7 cm
//! mostly in z with the palm 3–9 cm away, and one taken for a perturbation at 6.4 cm lifted
//! the grasp pose 4 cm up the flute). Within `grasp_distance` the hand hides
//! the object and its estimates jump as well (measured: 3–5 cm between frames once the
//! palm is beside the glass), so there the position is kept whatever vision says: the
//! buffered position of the last good view (line 220).

use nalgebra::Point3;

use crate::plan::SeenObject;

/// Where estimates are held (the planner's parameters).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OcclusionSettings {
    /// Objects this near the palm keep their position (m)…
    pub hold_distance: f64,
    /// …unless an estimate jumps this far along the table in one cycle (m).
    pub jump_distance: f64,
    /// This near, the hand hides the object: kept whatever vision says (m).
    pub grasp_distance: f64,
}

/// An object vision lost keeps its held position for this many cycles (10 s at the default
/// 50 Hz), for when it is seen again; then it is forgotten.
pub const UNSEEN_KEPT_CYCLES: u64 = 500;
/// At most this many unseen objects are kept (the longest unseen go first).
pub const MAX_UNSEEN: usize = 64;

/// The estimates as the planner keeps them between cycles.
#[derive(Debug, Clone, Default)]
pub struct Occlusion {
    tracked: Vec<SeenObject>,
    /// Objects seen before and unseen now, each with the cycle it was lost at.
    unseen: Vec<(SeenObject, u64)>,
    cycle: u64,
    last_raw: Vec<SeenObject>,
    /// The target was within `hold_distance` of the palm when it was last seen: if it is
    /// unseen now, the hand may be hiding it.
    target_near_palm: bool,
}

impl Occlusion {
    /// The estimates, with objects near the palm held where they were unless they jumped.
    pub fn track(
        &mut self,
        objects: &[SeenObject],
        palm: Option<Point3<f64>>,
        s: &OcclusionSettings,
    ) -> Vec<SeenObject> {
        let (hold, jump, grasp) = (s.hold_distance, s.jump_distance, s.grasp_distance);
        let mut out = Vec::with_capacity(objects.len());
        for o in objects {
            let jumped = self
                .last_raw
                .iter()
                .find(|r| r.label == o.label)
                .is_some_and(|r| (r.centre - o.centre).xy().norm() > jump);
            let kept = self.known().find(|t| t.label == o.label).filter(|t| {
                let near = palm.map(|p| (p - t.centre).norm());
                near.is_some_and(|d| d < grasp || (d < hold && !jumped))
            });
            out.push(kept.cloned().unwrap_or_else(|| o.clone()));
        }
        self.last_raw = objects.to_vec();
        // an object vision lost for a while (hidden by the hand) keeps its held position for
        // when it is seen again, for UNSEEN_KEPT_CYCLES
        self.cycle += 1;
        let now = self.cycle;
        let seen = |label: &str| objects.iter().any(|o| o.label == label);
        let lost = self.tracked.drain(..).filter(|t| !seen(&t.label)).map(|t| (t, now));
        let earlier = self.unseen.drain(..).filter(|(t, at)| !seen(&t.label) && now - at <= UNSEEN_KEPT_CYCLES);
        let mut unseen: Vec<(SeenObject, u64)> = earlier.collect();
        for (t, at) in lost {
            if !unseen.iter().any(|(u, _)| u.label == t.label) {
                unseen.push((t, at));
            }
        }
        if unseen.len() > MAX_UNSEEN {
            unseen.sort_by_key(|(_, at)| std::cmp::Reverse(*at));
            unseen.truncate(MAX_UNSEEN);
        }
        self.unseen = unseen;
        self.tracked = out.clone();
        out
    }

    /// How many objects are kept (seen now and unseen).
    pub fn len(&self) -> usize {
        self.tracked.len() + self.unseen.len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Objects held or tracked: those seen now and the unseen ones kept.
    fn known(&self) -> impl Iterator<Item = &SeenObject> {
        self.tracked.iter().chain(self.unseen.iter().map(|(t, _)| t))
    }

    /// The target `label` as seen now among `objects` (the tracked estimates), or, hidden by
    /// the hand near the palm (within `hold_distance`, now and when it was last seen), where it
    /// was held when last seen; None when it is lost. A target that vanished far from the hand
    /// is lost, even once the palm comes near where it stood.
    pub fn target_estimate(
        &mut self,
        objects: &[SeenObject],
        palm: Option<Point3<f64>>,
        label: &str,
        hold_distance: f64,
    ) -> Option<SeenObject> {
        let near_palm = |c: &Point3<f64>| palm.is_some_and(|p| (p - c).norm() < hold_distance);
        if let Some(seen) = objects.iter().find(|o| o.label == label) {
            self.target_near_palm = near_palm(&seen.centre);
            return Some(seen.clone());
        }
        self.known().find(|t| t.label == label && self.target_near_palm && near_palm(&t.centre)).cloned()
    }
}
