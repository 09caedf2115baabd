//! Links the project's binaries and tests against the MuJoCo library that
//! `launch_scripts/setup.sh` puts in `.mujoco/` (a link into the venv's `mujoco`
//! wheel): the rpath lets a plain `cargo test` or `cargo run` find it at run time.

fn main() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(".mujoco");
    println!("cargo::rustc-link-arg=-Wl,-rpath,{}", dir.display());
    println!("cargo::rerun-if-changed=build.rs");
    if !dir.join("libmujoco.so").exists() {
        println!("cargo::warning=.mujoco/libmujoco.so is missing: run launch_scripts/setup.sh first");
    }
}
