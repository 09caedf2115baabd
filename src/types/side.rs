//! Left and right: of the eyes, the cameras, the arms; and a pair of anything, one per side.

use std::fmt;
use std::ops::{Index, IndexMut};

use serde::{Deserialize, Serialize};

/// The robot's left or right (eye, camera, hand).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Side {
    Left,
    Right,
}

impl Side {
    /// Both sides, left first.
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    /// 0 for left, 1 for right.
    pub fn index(self) -> usize {
        self as usize
    }

    /// `"left"` or `"right"`, as in topic and frame names.
    pub fn as_str(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }
}

impl fmt::Display for Side {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One value per side, named (never a `(left, right)` or `(right, left)` tuple).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stereo<T> {
    pub left: T,
    pub right: T,
}

impl<T> Stereo<T> {
    pub fn new(left: T, right: T) -> Self {
        Stereo { left, right }
    }

    /// The same value on both sides.
    pub fn same(value: T) -> Self
    where
        T: Clone,
    {
        Stereo { left: value.clone(), right: value }
    }

    /// Each side mapped by `f`.
    pub fn map<U>(self, mut f: impl FnMut(T) -> U) -> Stereo<U> {
        Stereo { left: f(self.left), right: f(self.right) }
    }

    /// References to both sides.
    pub fn as_ref(&self) -> Stereo<&T> {
        Stereo { left: &self.left, right: &self.right }
    }
}

impl<T> Index<Side> for Stereo<T> {
    type Output = T;
    fn index(&self, side: Side) -> &T {
        match side {
            Side::Left => &self.left,
            Side::Right => &self.right,
        }
    }
}

impl<T> IndexMut<Side> for Stereo<T> {
    fn index_mut(&mut self, side: Side) -> &mut T {
        match side {
            Side::Left => &mut self.left,
            Side::Right => &mut self.right,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_by_side_matches_the_named_fields() {
        let mut s = Stereo::new(1, 2);
        assert_eq!((s[Side::Left], s[Side::Right]), (1, 2));
        s[Side::Right] = 5;
        assert_eq!(s.right, 5);
        assert_eq!(Side::BOTH.map(|x| x.index()), [0, 1]);
        assert_eq!(Side::Right.to_string(), "right");
    }
}
