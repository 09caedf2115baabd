//! The human study of seed 002 (§2, Fig. 3, 4 and 7, footnote 4) run on the robot: eight
//! obstacle positions (`config/scenes/human_obs1…8.yaml`), trials that vary like the study's
//! subjects, each judged from its bag as the paper judges people, and the results set beside
//! the paper's numbers.
//!
//! - [`trial_scene`]: one trial's scene, drawn from its seed (target position, start posture).
//! - [`gaze_track`]: where the right eye looks, from the torso, neck and eye joints.
//! - [`fixation`]: fixations by the paper's definition (§2.5).
//! - [`measures`]: one trial's side, fixation, exits, least distance and speed profile.
//! - [`people`]: the study's own numbers.
//! - [`summary`]: per position and over the study, each set against the paper's.
//! - [`figures`]: Fig. 3, 4 and 7 as PNG.

pub mod figures;
pub mod fixation;
pub mod gaze_track;
pub mod measures;
pub mod people;
pub mod summary;
pub mod trial_scene;
