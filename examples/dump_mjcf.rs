fn main() {
    let repo = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let scene = cds_reach::sim::Scene::load(&repo.join("config/scenes/default.yaml")).unwrap();
    let x = cds_reach::sim::model_builder::scene_mjcf(&repo.join("urdf/icub.urdf"), &scene, 50.0, 0.001).unwrap();
    std::fs::write("/tmp/scene.xml", x).unwrap();
}
