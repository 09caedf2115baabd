//! What the planner remembers of each object over a reach: its tag, side and via point, and
//! whether the palm has passed it.
//!
//! - A tagged obstacle keeps its tag for the rest of the reach; when it moves, its via point
//!   moves with it (same side). An untagged object is checked again at every re-plan (one may
//!   jump onto the path).
//! - Once the grasp is under way no new tag is made (late estimates of objects behind the
//!   moving arm are unreliable, and they must not add a via point now).
//! - A passed obstacle keeps the position it had when the palm passed it: behind the arm,
//!   vision's estimates of it drift by centimetres (measured: the approach point moved 3 cm
//!   in x and the estimate once sank below the table while the forearm hid the flute).

use nalgebra::Point3;

use super::cycle::Tag;
use crate::plan::{
    approach_point, approach_point_between, via_point, CollisionKind, ObjectCylinder, ObstacleTag, PassSide,
    SeenObject, TaggingParams,
};

/// One object as the planner remembers it.
#[derive(Debug, Clone)]
pub struct Remembered {
    pub label: String,
    pub kind: CollisionKind,
    pub side: Option<PassSide>,
    /// The obstacle's cylinder where it was when tagged (or last moved).
    pub cylinder: ObjectCylinder,
    pub clearance: f64,
    /// Where along the predicted path it is met (the index of the path's closest point).
    pub order: usize,
    pub passed: bool,
    /// When it was passed (counts passes), to find the obstacle passed last.
    passed_as: u32,
    /// The re-plan it was last seen at (counts re-plans), to forget the longest unseen first.
    seen_at: u64,
    /// On the straight way from its via point down to the grasp pose the arm would come
    /// nearer than `way_clearance` to an object (judged at each re-plan).
    pub arm_blocked: bool,
}

impl Remembered {
    /// Tagged as in the way (certainly or likely).
    pub fn in_the_way(&self) -> bool {
        self.kind != CollisionKind::None
    }

    /// Its via point (tagged objects only).
    pub fn via_point(&self, tagging: &TaggingParams) -> Option<Point3<f64>> {
        self.side.map(|side| via_point(&self.cylinder, side, tagging))
    }

    /// The approach point on the way on from its via point to the grasp pose, if the
    /// straight way would cut back through its obstacle (seen or held estimate), or the arm
    /// on it would come too near an object.
    pub fn approach_after(&self, grasp: &Point3<f64>, tagging: &TaggingParams) -> Option<Point3<f64>> {
        let via = self.via_point(tagging)?;
        approach_point(&via, grasp, &self.cylinder, tagging.margin)
            .or_else(|| self.arm_blocked.then(|| approach_point_between(&via, grasp)))
    }
}

/// The most objects remembered: past it, the untagged object unseen longest is forgotten (a
/// flood of labels from the network must not grow the planner; measured before the bound:
/// 49 200 labels in 6 s took it from 17 to 43 MB).
pub const MAX_REMEMBERED: usize = 64;

/// Every object seen in this reach, in the order first seen (at most [`MAX_REMEMBERED`]).
#[derive(Debug, Clone, Default)]
pub struct TagMemory {
    objects: Vec<Remembered>,
    passes: u32,
    replans: u64,
}

impl TagMemory {
    /// Takes in one re-plan's tags (of `objects`): tagged obstacles keep their tag and follow
    /// their object unless passed; the others take the new tag, a tag in the way only when
    /// `may_tag`.
    pub fn update(&mut self, tags: &[ObstacleTag], objects: &[SeenObject], may_tag: bool) {
        self.replans += 1;
        let now = self.replans;
        for tag in tags {
            let Some(o) = objects.get(tag.object) else { continue };
            let Some(m) = self.objects.iter_mut().find(|m| m.label == o.label) else {
                self.objects.push(Remembered {
                    label: o.label.clone(),
                    kind: tag.kind,
                    side: tag.side,
                    cylinder: o.cylinder(),
                    clearance: tag.clearance,
                    order: tag.closest_path_index,
                    passed: false,
                    passed_as: 0,
                    seen_at: now,
                    arm_blocked: false,
                });
                continue;
            };
            m.seen_at = now;
            if m.passed {
                // where it stood when the palm went by
            } else if m.in_the_way() || !(may_tag || tag.kind == CollisionKind::None) {
                m.cylinder = o.cylinder();
            } else {
                m.kind = tag.kind;
                m.side = tag.side;
                m.cylinder = o.cylinder();
                m.clearance = tag.clearance;
                m.order = tag.closest_path_index;
            }
        }
        self.forget_beyond(MAX_REMEMBERED);
    }

    /// Forgets untagged objects, the longest unseen first, until at most `max` are left (a
    /// tagged obstacle is kept: the reach goes round it).
    fn forget_beyond(&mut self, max: usize) {
        while self.objects.len() > max {
            let oldest = self
                .objects
                .iter()
                .enumerate()
                .filter(|(_, m)| !m.in_the_way())
                .min_by_key(|(_, m)| m.seen_at)
                .map(|(i, _)| i);
            match oldest {
                Some(i) => {
                    self.objects.remove(i);
                }
                None => break,
            }
        }
    }

    pub fn len(&self) -> usize {
        self.objects.len()
    }

    pub fn is_empty(&self) -> bool {
        self.objects.is_empty()
    }

    pub fn iter(&self) -> impl Iterator<Item = &Remembered> {
        self.objects.iter()
    }

    pub fn iter_mut(&mut self) -> impl Iterator<Item = &mut Remembered> {
        self.objects.iter_mut()
    }

    pub fn get(&self, label: &str) -> Option<&Remembered> {
        self.objects.iter().find(|m| m.label == label)
    }

    /// Every remembered object's cylinder, where it was last seen (one hidden by the arm is
    /// still there).
    pub fn cylinders(&self) -> Vec<ObjectCylinder> {
        self.objects.iter().map(|m| m.cylinder).collect()
    }

    /// The first obstacle in the way not yet passed (along the predicted path).
    pub fn next_to_pass(&self) -> Option<&Remembered> {
        self.objects.iter().filter(|m| m.in_the_way() && !m.passed).min_by_key(|m| m.order)
    }

    /// The obstacle passed last.
    pub fn last_passed(&self) -> Option<&Remembered> {
        self.objects.iter().filter(|m| m.in_the_way() && m.passed).max_by_key(|m| m.passed_as)
    }

    /// The palm has passed `label`'s obstacle.
    pub fn pass(&mut self, label: &str) {
        self.passes += 1;
        let pass = self.passes;
        if let Some(m) = self.objects.iter_mut().find(|m| m.label == label) {
            m.passed = true;
            m.passed_as = pass;
        }
    }

    /// The tags as `/planner/obstacles` shows them.
    pub fn tags(&self, tagging: &TaggingParams) -> Vec<Tag> {
        self.objects
            .iter()
            .map(|m| Tag {
                label: m.label.clone(),
                kind: m.kind,
                side: m.side,
                position: m.cylinder.centre,
                via_point: m.via_point(tagging),
                clearance: m.clearance,
                passed: m.passed,
            })
            .collect()
    }
}
