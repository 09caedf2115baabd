//! Grasp truth from contacts: the thumb and at least one opposing finger touch the
//! target, and the target still stands (its axis within 30° of vertical).

/// Which robot part a body belongs to, by its URDF link name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HandPart {
    Thumb,
    Finger,
    Palm,
    Arm,
    OtherRobot,
}

/// Classifies a robot link by name.
pub fn hand_part(link: &str) -> HandPart {
    if link.contains("thumb") {
        HandPart::Thumb
    } else if ["index", "middle", "ring", "little"].iter().any(|f| link.contains(f)) {
        HandPart::Finger
    } else if link == "r_hand" || link == "l_hand" {
        HandPart::Palm
    } else if link.contains("shoulder") || link.contains("arm") || link.contains("elbow") || link.contains("wrist") {
        HandPart::Arm
    } else {
        HandPart::OtherRobot
    }
}

/// The target is upright when its z axis is within 30° of the world's.
pub fn upright(z_axis_world_z: f64) -> bool {
    z_axis_world_z >= 30f64.to_radians().cos()
}

/// Grasped: thumb and an opposing finger on the target, target upright.
pub fn grasped(parts_on_target: &[HandPart], target_upright: bool) -> bool {
    target_upright && parts_on_target.contains(&HandPart::Thumb) && parts_on_target.contains(&HandPart::Finger)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grasp_needs_thumb_finger_and_upright() {
        assert_eq!(hand_part("r_thumb_distal"), HandPart::Thumb);
        assert_eq!(hand_part("r_index_proximal"), HandPart::Finger);
        assert_eq!(hand_part("r_forearm"), HandPart::Arm);
        assert!(grasped(&[HandPart::Thumb, HandPart::Finger], true));
        assert!(!grasped(&[HandPart::Thumb, HandPart::Finger], false));
        assert!(!grasped(&[HandPart::Finger, HandPart::Palm], true));
        assert!(upright(1.0) && !upright(0.5));
    }
}
