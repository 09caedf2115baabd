//! One trial's scene: the position's scene file with what varies between the study's
//! subjects and trials drawn from the trial's seed — the target's place (within
//! [`TARGET_JITTER`] in x and y) and the start posture (each arm and torso joint within
//! [`POSTURE_JITTER`]) — and the noise on vision's blob centroids ([`centroid_noise_px`]).
//! The same seed gives the same trial.

use std::path::Path;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::sim::scene::Scene;
use crate::sim::SimError;

/// Largest change of the target's x and y [m] (the issue's ±1 cm).
pub const TARGET_JITTER: f64 = 0.01;
/// Largest change of a start joint [rad] (~1.7°: where a hand at rest on the table is).
pub const POSTURE_JITTER: f64 = 0.03;
/// The start joints that vary.
const VARIED: [&str; 7] =
    ["torso_pitch", "torso_yaw", "r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw", "r_elbow", "r_wrist_pitch"];

/// The SD of the noise on vision's blob centroids in trial `seed`: between 1 and 2 px (the
/// issue's "1–2 px"), drawn from the seed (a generator of its own, apart from the scene's).
pub fn centroid_noise_px(seed: u64) -> f64 {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed_0f_c3a7);
    rng.random_range(1.0..=2.0)
}

/// The text of `file`'s scene varied by `seed` (checked as a scene), named `<name>_t<seed>`.
pub fn trial_scene(text: &str, file: &Path, seed: u64) -> Result<String, SimError> {
    let bad = |reason: String| SimError::Scene { file: file.to_path_buf(), reason };
    let mut doc: serde_yaml::Value = serde_yaml::from_str(text).map_err(|e| bad(e.to_string()))?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let name = doc.get("name").and_then(|v| v.as_str()).unwrap_or("scene").to_string();
    doc["name"] = format!("{name}_t{seed}").into();
    let objects = doc.get_mut("objects").and_then(|v| v.as_sequence_mut()).ok_or_else(|| bad("no objects".into()))?;
    let target = objects
        .iter_mut()
        .find(|o| o.get("role").and_then(|r| r.as_str()) == Some("target"))
        .ok_or_else(|| bad("no object with role target".into()))?;
    let xy =
        target.get_mut("xy").and_then(|v| v.as_sequence_mut()).ok_or_else(|| bad("the target has no xy".into()))?;
    for v in xy.iter_mut() {
        let x = v.as_f64().ok_or_else(|| bad("the target's xy is not two numbers".into()))?;
        *v = (x + rng.random_range(-TARGET_JITTER..=TARGET_JITTER)).into();
    }
    if let Some(posture) = doc.get_mut("posture").and_then(|v| v.as_mapping_mut()) {
        for joint in VARIED {
            if let Some(v) = posture.get_mut(joint) {
                let q = v.as_f64().ok_or_else(|| bad(format!("posture {joint} is not a number")))?;
                *v = (q + rng.random_range(-POSTURE_JITTER..=POSTURE_JITTER)).into();
            }
        }
    }
    let out = serde_yaml::to_string(&doc).map_err(|e| bad(e.to_string()))?;
    Scene::parse(&out, file)?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scene::Role;

    #[test]
    fn a_trial_moves_the_target_by_at_most_a_centimetre_and_the_same_seed_gives_the_same_scene() {
        let file = crate::paths::config_dir().join("scenes/human_obs4.yaml");
        let text = std::fs::read_to_string(&file).unwrap();
        let base = Scene::parse(&text, &file).unwrap();
        let target = |s: &Scene| s.objects.iter().find(|o| o.role == Role::Target).unwrap().xy;
        let (a, b) = (trial_scene(&text, &file, 1).unwrap(), trial_scene(&text, &file, 2).unwrap());
        assert_eq!(a, trial_scene(&text, &file, 1).unwrap());
        assert_ne!(a, b);
        let a = Scene::parse(&a, &file).unwrap();
        assert_eq!(a.name, "human_obs4_t1");
        for k in 0..2 {
            assert!((target(&a)[k] - target(&base)[k]).abs() <= TARGET_JITTER);
        }
        let elbow = |s: &Scene| s.posture["r_elbow"];
        assert!((elbow(&a) - elbow(&base)).abs() <= POSTURE_JITTER && elbow(&a) != elbow(&base));
        assert_eq!(a.objects[1].xy, base.objects[1].xy, "the obstacle stays");
        let noise: Vec<f64> = (1..=8).map(centroid_noise_px).collect();
        assert!(noise.iter().all(|n| (1.0..=2.0).contains(n)) && noise[0] != noise[1], "{noise:?}");
        assert_eq!(centroid_noise_px(3), noise[2]);
    }
}
