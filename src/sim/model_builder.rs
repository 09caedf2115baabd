//! Builds the MuJoCo model: `urdf/icub.urdf` (MuJoCo compiles URDF) turned into MJCF,
//! plus what a URDF cannot say: position actuators with gains, joint damping, the two
//! eye cameras, the table and the scene objects with free joints, lights.

use std::path::Path;

use mujoco_rs::prelude::*;

use super::error::SimError;
use super::scene::{Role, Scene, SceneObject};
use crate::robot::names;

/// Position-servo gains of one joint: kp [N·m/rad], kv [N·m·s/rad].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoGains {
    pub kp: f64,
    pub kv: f64,
}

/// Gains by joint group, stiff enough to track, soft enough for the 2 ms step (the
/// stiffest free loop, the eyes' kp 4 on ~0.01 kg m² of armature, rings at ~20 rad/s:
/// ω·dt ≈ 0.04).
pub fn servo_gains(joint: &str) -> ServoGains {
    let g = |kp, kv| ServoGains { kp, kv };
    if joint.starts_with("torso") {
        g(400.0, 40.0)
    } else if joint.contains("shoulder") {
        g(150.0, 10.0)
    } else if joint.contains("elbow") {
        g(80.0, 5.0)
    } else if joint.contains("wrist") {
        g(20.0, 1.0)
    } else if joint.starts_with("neck") {
        g(40.0, 2.0)
    } else if joint.contains("eye") {
        g(4.0, 0.08)
    } else {
        // Fingers.
        g(2.0, 0.02)
    }
}

/// The 32 actuated joints of the URDF (eye pans, not version/vergence).
pub fn actuated_joints() -> Vec<&'static str> {
    let mut v: Vec<&str> = Vec::new();
    v.extend(names::TORSO);
    v.extend(names::NECK);
    v.extend([names::EYES_TILT, names::RIGHT_EYE_PAN, names::LEFT_EYE_PAN]);
    v.extend(names::RIGHT_ARM);
    v.extend(names::LEFT_ARM);
    v.extend(names::RIGHT_HAND);
    v
}

/// MuJoCo camera names in the eye bodies.
pub const RIGHT_CAMERA: &str = "right_eye";
pub const LEFT_CAMERA: &str = "left_eye";
/// Geom group of scene objects (robot collision geoms are group 0, visuals group 1).
pub const SCENE_GROUP: i32 = 2;

fn rgba(c: &[f64; 4]) -> String {
    format!("{} {} {} {}", c[0], c[1], c[2], c[3])
}

/// The geoms of one object, in its body frame (origin on the table, z up).
fn object_geoms(o: &SceneObject) -> String {
    let (c, g) = (rgba(&o.rgba), SCENE_GROUP);
    o.shape
        .parts()
        .iter()
        .map(|p| {
            format!(
                r#"<geom name="{}_{}" type="cylinder" size="{} {}" pos="0 0 {}" rgba="{c}" group="{g}" mass="{}" friction="1.2 0.01 0.001" condim="4"/>"#,
                o.name,
                p.name,
                p.radius,
                p.half_height,
                p.z,
                p.mass_share * o.mass
            )
        })
        .collect()
}

fn scene_bodies(scene: &Scene) -> String {
    let t = &scene.table;
    let mut out = String::new();
    out.push_str(
        r#"<light name="key" pos="-0.6 0.3 1.2" dir="0.5 -0.2 -1" directional="true" diffuse="0.8 0.8 0.8"/>"#,
    );
    out.push_str(&format!(
        r#"<geom name="floor" type="plane" size="2 2 0.01" pos="0 0 -0.8" rgba="0.35 0.35 0.38 1" group="{SCENE_GROUP}"/>"#
    ));
    out.push_str(&format!(
        r#"<body name="table" pos="{} {} {}"><geom name="table_top" type="box" size="{} {} {}" rgba="{}" group="{SCENE_GROUP}" friction="1 0.01 0.001"/></body>"#,
        t.center[0], t.center[1], t.center[2], t.half_size[0], t.half_size[1], t.half_size[2], rgba(&t.rgba)
    ));
    for o in &scene.objects {
        out.push_str(&format!(
            r#"<body name="{}" pos="{} {} {}"><freejoint name="{}_free"/>{}</body>"#,
            o.name,
            o.xy[0],
            o.xy[1],
            t.top_z() + 0.0005,
            o.name,
            object_geoms(o)
        ));
    }
    out
}

fn actuators() -> String {
    let mut out = String::from("<actuator>");
    for j in actuated_joints() {
        let g = servo_gains(j);
        out.push_str(&format!(r#"<position name="{j}" joint="{j}" kp="{}" kv="{}" inheritrange="1"/>"#, g.kp, g.kv));
    }
    out.push_str("</actuator>");
    out
}

/// The robot's URDF as MJCF text (through MuJoCo's own URDF compiler).
pub fn urdf_as_mjcf(urdf: &Path) -> Result<String, SimError> {
    let err = |reason: String| SimError::Urdf { file: urdf.to_path_buf(), reason };
    if !urdf.is_file() {
        return Err(err("no such file".into()));
    }
    let mut spec = MjSpec::from_xml(urdf).map_err(|e| err(format!("{e}")))?;
    // MuJoCo writes only a compiled spec.
    spec.compile().map_err(|e| err(format!("{e}")))?;
    spec.save_xml_string(1 << 22).map_err(|e| err(format!("cannot convert to MJCF: {e}")))
}

/// Puts `<camera>` into the body named `body` (self-closing or not).
fn insert_camera(mjcf: &str, body: &str, camera: &str, fovy_deg: f64) -> Result<String, SimError> {
    let cam = format!(r#"<camera name="{camera}" xyaxes="1 0 0 0 -1 0" fovy="{fovy_deg}"/>"#);
    let key = format!(r#"<body name="{body}""#);
    let start =
        mjcf.find(&key).ok_or_else(|| SimError::Model(format!("the robot has no body `{body}` for a camera")))?;
    let end = start + mjcf[start..].find('>').ok_or_else(|| SimError::Model("unterminated body tag".into()))?;
    let tag = &mjcf[start..end];
    Ok(if let Some(open) = tag.strip_suffix('/') {
        format!("{}{}>{cam}</body>{}", &mjcf[..start], open, &mjcf[end + 1..])
    } else {
        format!("{}>{cam}{}", &mjcf[..end], &mjcf[end + 1..])
    })
}

/// The whole scene as MJCF text.
pub fn scene_mjcf(urdf: &Path, scene: &Scene, fovy_deg: f64, timestep: f64) -> Result<String, SimError> {
    // The iCub's position control compensates gravity; MuJoCo's gravcomp does the same
    // for every robot body, so the servos only track (scene objects keep their weight).
    let robot = urdf_as_mjcf(urdf)?;
    let robot = insert_camera(&robot, names::RIGHT_CAMERA, RIGHT_CAMERA, fovy_deg)?;
    let mut mjcf = insert_camera(&robot, names::LEFT_CAMERA, LEFT_CAMERA, fovy_deg)?
        .replace("<body name=", r#"<body gravcomp="1" name="#);
    let settings = format!(
        r#"<option timestep="{timestep}" integrator="implicitfast" cone="elliptic"/><default><joint damping="0.05" armature="0.01"/></default><visual><global offwidth="640" offheight="480"/><map znear="0.01"/></visual>"#
    );
    let close_world = mjcf.rfind("</worldbody>").ok_or_else(|| SimError::Model("MJCF without </worldbody>".into()))?;
    mjcf.insert_str(close_world, &scene_bodies(scene));
    let close = mjcf.rfind("</mujoco>").ok_or_else(|| SimError::Model("MJCF without </mujoco>".into()))?;
    mjcf.insert_str(close, &actuators());
    let head = mjcf.find('>').ok_or_else(|| SimError::Model("MJCF without a root tag".into()))? + 1;
    mjcf.insert_str(head, &settings);
    Ok(mjcf)
}

/// Compiles the scene into a MuJoCo model.
pub fn build_model(urdf: &Path, scene: &Scene, fovy_deg: f64, timestep: f64) -> Result<MjModel, SimError> {
    let mjcf = scene_mjcf(urdf, scene, fovy_deg, timestep)?;
    MjModel::from_xml_string(&mjcf).map_err(|e| SimError::Model(format!("{e}")))
}

/// Roles of the scene objects, by name.
pub fn roles(scene: &Scene) -> Vec<(String, Role)> {
    scene.objects.iter().map(|o| (o.name.clone(), o.role)).collect()
}
