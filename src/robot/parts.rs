//! The iCub's control boards that take commands: each part, its joints and its topic.

use std::fmt;

use crate::robot::names;

/// A commandable part of the robot (one `/icub/<part>/command` topic each).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Part {
    /// Neck pitch, roll, yaw and the eyes' tilt, version, vergence.
    Head,
    Torso,
    RightArm,
    RightHand,
}

impl Part {
    /// Every commandable part.
    pub const ALL: [Part; 4] = [Part::Head, Part::Torso, Part::RightArm, Part::RightHand];

    /// The part's name as in the iCub's ports and our topics.
    pub fn as_str(self) -> &'static str {
        match self {
            Part::Head => "head",
            Part::Torso => "torso",
            Part::RightArm => "right_arm",
            Part::RightHand => "right_hand",
        }
    }

    /// `/icub/<part>/command`.
    pub fn command_topic(self) -> String {
        format!("icub/{}/command", self.as_str())
    }

    /// The part's joint trajectories (trajectory_msgs/JointTrajectory), as
    /// joint_trajectory_controller's `~/joint_trajectory`.
    pub fn trajectory_topic(self) -> String {
        format!("icub/{}/joint_trajectory", self.as_str())
    }

    /// The part's position commands in [`Part::joints`] order (std_msgs/Float64MultiArray), as
    /// a forward_command_controller's `~/commands`.
    pub fn forward_command_topic(self) -> String {
        format!("icub/{}/commands", self.as_str())
    }

    /// The joints a command of this part may move.
    pub fn joints(self) -> &'static [&'static str] {
        match self {
            Part::Head => &HEAD_JOINTS,
            Part::Torso => &names::TORSO,
            Part::RightArm => &names::RIGHT_ARM,
            Part::RightHand => &names::RIGHT_HAND,
        }
    }

    /// Whether `joint` belongs to this part.
    pub fn has_joint(self, joint: &str) -> bool {
        self.joints().contains(&joint)
    }
}

impl fmt::Display for Part {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The head port: neck then the eyes' virtual joints.
const HEAD_JOINTS: [&str; 6] =
    [names::NECK[0], names::NECK[1], names::NECK[2], names::EYES[0], names::EYES[1], names::EYES[2]];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_joint_belongs_to_exactly_one_part() {
        let all: Vec<&str> = Part::ALL.iter().flat_map(|p| p.joints().iter().copied()).collect();
        let mut unique = all.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(all.len(), unique.len());
        assert!(Part::Head.has_joint("eyes_vergence") && !Part::Torso.has_joint("eyes_vergence"));
        assert_eq!(Part::RightHand.command_topic(), "icub/right_hand/command");
    }
}
