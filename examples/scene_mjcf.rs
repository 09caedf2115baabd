//! Prints the MuJoCo model icub_sim builds for a scene, to open it in MuJoCo's own viewer
//! (`python -m mujoco.viewer --mjcf=FILE`) or to experiment with it:
//! `cargo run --example scene_mjcf -- config/scenes/no_obstacle.yaml > /tmp/scene.xml`.

use std::path::PathBuf;

use cds_reach::sim::model_builder::scene_mjcf;
use cds_reach::sim::Scene;

fn main() -> anyhow::Result<()> {
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let scene = std::env::args().nth(1).map(PathBuf::from).unwrap_or_else(|| repo.join("config/scenes/default.yaml"));
    let scene = Scene::load(&scene)?;
    print!("{}", scene_mjcf(&repo.join("urdf/icub.urdf"), &scene, 50.0, 0.001)?);
    Ok(())
}
