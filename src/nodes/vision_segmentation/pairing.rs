//! Stereo pairs by stamp: the left and right images of one instant are processed together.

use crate::types::{Side, Stereo};

/// Anything with a stamp (ns).
pub trait Stamped {
    fn stamp_ns(&self) -> i64;
}

/// Holds the latest image of each camera until its partner with the same stamp arrives.
#[derive(Debug)]
pub struct StereoPairing<F> {
    waiting: Stereo<Option<F>>,
    /// Images dropped because their partner never came (or a newer one replaced them).
    pub unmatched: u64,
}

impl<F: Stamped> Default for StereoPairing<F> {
    fn default() -> Self {
        Self::new()
    }
}

impl<F: Stamped> StereoPairing<F> {
    pub fn new() -> Self {
        StereoPairing { waiting: Stereo { left: None, right: None }, unmatched: 0 }
    }

    /// Takes one image; returns the pair when it completes one with the same stamp. An
    /// image whose partner has an older stamp replaces it; an older image than the waiting
    /// partner is dropped.
    pub fn push(&mut self, side: Side, frame: F) -> Option<Stereo<F>> {
        if self.waiting[side].replace(frame).is_some() {
            self.unmatched += 1;
        }
        let (l, r) = (self.waiting.left.as_ref()?.stamp_ns(), self.waiting.right.as_ref()?.stamp_ns());
        if l != r {
            // Keep the newer one waiting for its partner.
            let older = if l < r { Side::Left } else { Side::Right };
            self.waiting[older] = None;
            self.unmatched += 1;
            return None;
        }
        Some(Stereo { left: self.waiting.left.take()?, right: self.waiting.right.take()? })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq)]
    struct F(i64);
    impl Stamped for F {
        fn stamp_ns(&self) -> i64 {
            self.0
        }
    }

    #[test]
    fn pairs_equal_stamps_and_drops_the_older_partner() {
        let mut p = StereoPairing::new();
        assert!(p.push(Side::Left, F(10)).is_none());
        assert_eq!(p.push(Side::Right, F(10)), Some(Stereo { left: F(10), right: F(10) }));
        assert_eq!(p.unmatched, 0);
        // right 20 arrives, its left 20 was lost; left 30 comes: right 20 dropped, left 30 waits
        assert!(p.push(Side::Right, F(20)).is_none());
        assert!(p.push(Side::Left, F(30)).is_none());
        assert_eq!(p.unmatched, 1);
        assert_eq!(p.push(Side::Right, F(30)), Some(Stereo { left: F(30), right: F(30) }));
        // two lefts in a row: the first is replaced
        assert!(p.push(Side::Left, F(40)).is_none());
        assert!(p.push(Side::Left, F(41)).is_none());
        assert_eq!(p.unmatched, 2);
    }
}
