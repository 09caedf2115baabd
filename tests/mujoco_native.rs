//! The native MuJoCo 3.17 that setup installs is found at build and run time, and real
//! physics runs: a free body falls under gravity as z = z0 - g t²/2.

use mujoco_rs::prelude::*;

#[test]
fn mujoco_steps_a_falling_body() {
    let xml = r#"<mujoco>
      <option timestep="0.001" gravity="0 0 -9.81"/>
      <worldbody><body name="ball" pos="0 0 1"><freejoint/><geom type="sphere" size="0.05" mass="0.1"/></body></worldbody>
    </mujoco>"#;
    let model = MjModel::from_xml_string(xml).expect("model compiles");
    let mut data = model.make_data();
    for _ in 0..300 {
        data.step();
    }
    let t = data.ffi().time;
    let z = data.xpos()[1][2];
    assert!((t - 0.3).abs() < 1e-9, "time {t}");
    let expected = 1.0 - 0.5 * 9.81 * t * t;
    assert!((z - expected).abs() < 5e-3, "z {z} vs {expected}");
}
