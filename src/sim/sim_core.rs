//! The simulator core: physics, position servos, joint states, cameras, ground truth
//! and perturbations. Pure (no ROS): `src/bin/icub_sim.rs` wraps it.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use mujoco_rs::prelude::*;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};

use super::camera_view::CameraView;
use super::divergence::{Divergence, StateGuard};
use super::error::SimError;
use super::grasp::{self, HandPart};
use super::model_builder::{self, SCENE_GROUP};
use super::raycast_camera::RaycastCamera;
use super::scene::{Role, Scene};
use super::workspace::Workspace;
use crate::robot::names;
use crate::types::PinholeCamera;
use crate::types::{Side, Stereo};

/// How camera images are made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RendererKind {
    /// MuJoCo ray casting on the CPU (default; ~4 ms a frame here).
    RayCast,
    /// MuJoCo's OpenGL renderer (cargo feature `opengl`, needs an EGL device).
    OpenGl,
}

impl std::str::FromStr for RendererKind {
    type Err = crate::types::UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "raycast" => Ok(RendererKind::RayCast),
            "opengl" => Ok(RendererKind::OpenGl),
            other => Err(crate::types::UnknownName::new("renderer", other, "raycast, opengl")),
        }
    }
}

/// Simulator settings (ROS parameters of `icub_sim`).
#[derive(Debug, Clone)]
pub struct SimConfig {
    pub timestep: f64,
    pub image_width: u32,
    pub image_height: u32,
    pub fovy_deg: f64,
    pub renderer: RendererKind,
    /// Perturbations may move an object only within the table's [`Workspace`]. Off only
    /// for experiments off the table and for tests of the divergence handling.
    pub bound_perturbations: bool,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            timestep: 0.002,
            image_width: 320,
            image_height: 240,
            fovy_deg: 50.0,
            renderer: RendererKind::RayCast,
            bound_perturbations: true,
        }
    }
}

enum CameraBackend {
    RayCast(RaycastCamera),
    #[cfg(feature = "opengl")]
    OpenGl(super::opengl_camera::OpenGlCamera),
}

/// Positions, velocities and efforts of the actuated joints, by name, plus the head
/// port's virtual `eyes_version` / `eyes_vergence` joints.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct JointReadings {
    pub names: Vec<&'static str>,
    pub position: Vec<f64>,
    pub velocity: Vec<f64>,
    pub effort: Vec<f64>,
}

/// A contact between two bodies, by name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BodyContact {
    pub a: String,
    pub b: String,
}

/// Everything the simulator knows (for tests and reports), in the root frame.
#[derive(Debug, Clone, PartialEq)]
pub struct GroundTruth {
    pub object_names: Vec<String>,
    pub object_poses: Vec<Isometry3<f64>>,
    pub palm_pose: Isometry3<f64>,
    pub contacts: Vec<BodyContact>,
    pub target_grasped: bool,
    /// Grasped and off the table: held in the hand, not touching the table, its base at
    /// least [`HELD_CLEARANCE`] above the table top (the hold after the lift).
    pub target_held: bool,
    pub target_upright: bool,
    pub obstacle_touched: bool,
    pub obstacle_contact_steps: u32,
    /// Least distance between the right arm's collision geoms and the obstacles' [m]
    /// (negative: interpenetration; at most [`ARM_DISTANCE_MAX`]); `None` without obstacles.
    pub arm_obstacle_distance: Option<f64>,
    pub perturbations: u32,
    /// What stopped the physics, if it diverged.
    pub divergence: Option<String>,
}

/// A grasped target whose base is this far above the table top is held off it [m].
pub const HELD_CLEARANCE: f64 = 0.005;

/// The first body of the right arm: it and its descendants count for the arm–obstacle distance.
const ARM_ROOT_BODY: &str = "r_shoulder_1";

/// Distances beyond this are reported as this [m] (MuJoCo's `distmax`).
pub const ARM_DISTANCE_MAX: f64 = 0.5;

#[derive(Debug, Clone)]
struct ActuatedJoint {
    name: &'static str,
    qpos: usize,
    dof: usize,
    actuator: usize,
    range: [f64; 2],
}

#[derive(Debug, Clone)]
struct ObjectIds {
    name: String,
    role: Role,
    body: usize,
    qpos: usize,
}

#[derive(Debug, Clone, Copy)]
struct ScenePerturbation {
    object: usize,
    trigger_distance: f64,
    displacement: Vector3<f64>,
    fired: bool,
}

/// The simulated iCub and its scene.
pub struct IcubSim {
    data: MjData<Arc<MjModel>>,
    joints: Vec<ActuatedJoint>,
    joint_index: HashMap<&'static str, usize>,
    /// Commanded eye version / vergence (the head port's virtual joints) [rad].
    eyes_version: f64,
    eyes_vergence: f64,
    objects: Vec<ObjectIds>,
    body_names: Vec<String>,
    robot_body: Vec<bool>,
    obstacle_body: Vec<bool>,
    /// Collision geoms of the right arm (shoulder to fingertips) and of the obstacles.
    arm_geoms: Vec<usize>,
    obstacle_geoms: Vec<usize>,
    palm_body: usize,
    /// The table's top surface (z, root frame) and body.
    table_top: f64,
    table_body: Option<usize>,
    cameras: [usize; 2],
    cams: [CameraBackend; 2],
    intrinsics: PinholeCamera,
    perturbation: Option<ScenePerturbation>,
    perturbations: u32,
    obstacle_contact_steps: u32,
    /// Where perturbations may move objects; `None`: anywhere.
    workspace: Option<Workspace>,
    /// The state before the current step, to undo a diverged one.
    guard: StateGuard,
    /// Set by the step that diverged; the physics stays where it was before it.
    divergence: Option<Divergence>,
}

impl IcubSim {
    /// Builds the model from the URDF and the scene and puts the robot in the scene's posture.
    pub fn new(urdf: &Path, scene: &Scene, config: &SimConfig) -> Result<Self, SimError> {
        let model = Arc::new(model_builder::build_model(urdf, scene, config.fovy_deg, config.timestep)?);
        let id = |ty: MjtObjBase, name: &str| model.name_to_id(ty, name);
        let mut joints = Vec::new();
        for name in model_builder::actuated_joints() {
            let j = id(MjtObjBase::mjOBJ_JOINT, name).ok_or_else(|| SimError::Model(format!("no joint {name}")))?;
            let a =
                id(MjtObjBase::mjOBJ_ACTUATOR, name).ok_or_else(|| SimError::Model(format!("no actuator {name}")))?;
            joints.push(ActuatedJoint {
                name,
                qpos: model.jnt_qposadr()[j] as usize,
                dof: model.jnt_dofadr()[j] as usize,
                actuator: a,
                range: model.jnt_range()[j],
            });
        }
        let joint_index = joints.iter().enumerate().map(|(i, j)| (j.name, i)).collect();
        let nbody = model.ffi().nbody as usize;
        let body_names: Vec<String> =
            (0..nbody).map(|b| model.id_to_name(MjtObjBase::mjOBJ_BODY, b).unwrap_or("").to_string()).collect();
        let mut objects = Vec::new();
        for o in &scene.objects {
            let body =
                id(MjtObjBase::mjOBJ_BODY, &o.name).ok_or_else(|| SimError::Model(format!("no body {}", o.name)))?;
            let jnt = id(MjtObjBase::mjOBJ_JOINT, &format!("{}_free", o.name))
                .ok_or_else(|| SimError::Model(format!("no free joint for {}", o.name)))?;
            objects.push(ObjectIds {
                name: o.name.clone(),
                role: o.role,
                body,
                qpos: model.jnt_qposadr()[jnt] as usize,
            });
        }
        let scene_body: Vec<bool> =
            body_names.iter().map(|n| n == "world" || n == "table" || scene.object(n).is_some()).collect();
        let robot_body = scene_body.iter().map(|s| !s).collect();
        let obstacle_body: Vec<bool> =
            (0..nbody).map(|b| objects.iter().any(|o| o.body == b && o.role == Role::Obstacle)).collect();
        let colliding = |g: usize| model.geom_contype()[g] != 0 || model.geom_conaffinity()[g] != 0;
        let geom_body = |g: usize| model.geom_bodyid()[g] as usize;
        let ngeom = model.geom_bodyid().len();
        // the right arm: the bodies from the shoulder out (the eyes are `r_*` too)
        let shoulder = body_names.iter().position(|n| n == ARM_ROOT_BODY);
        let parent = |b: usize| model.body_parentid()[b] as usize;
        let in_arm = |mut b: usize| loop {
            if Some(b) == shoulder {
                break true;
            }
            if b == 0 {
                break false;
            }
            b = parent(b);
        };
        let arm_geoms: Vec<usize> = (0..ngeom).filter(|&g| colliding(g) && in_arm(geom_body(g))).collect();
        let obstacle_geoms: Vec<usize> = (0..ngeom).filter(|&g| colliding(g) && obstacle_body[geom_body(g)]).collect();
        let table_body = body_names.iter().position(|n| n == "table");
        let palm_body =
            id(MjtObjBase::mjOBJ_BODY, names::RIGHT_PALM).ok_or_else(|| SimError::Model("no palm body".into()))?;
        let cameras = [
            id(MjtObjBase::mjOBJ_CAMERA, model_builder::LEFT_CAMERA)
                .ok_or_else(|| SimError::Model("no left camera".into()))?,
            id(MjtObjBase::mjOBJ_CAMERA, model_builder::RIGHT_CAMERA)
                .ok_or_else(|| SimError::Model("no right camera".into()))?,
        ];
        let intrinsics =
            PinholeCamera::from_fovy(config.image_width, config.image_height, config.fovy_deg.to_radians());
        let mut mask = [0u8; 6];
        mask[0] = 1;
        mask[SCENE_GROUP as usize] = 1;
        let perturbation = match &scene.perturbation {
            Some(p) => {
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(p.seed);
                let [lo, hi] = p.trigger_distance;
                let d = if hi > lo { rng.random_range(lo..hi) } else { lo };
                let object = objects.iter().position(|o| o.name == p.object).unwrap_or(0);
                Some(ScenePerturbation {
                    object,
                    trigger_distance: d,
                    displacement: Vector3::from(p.displacement),
                    fired: false,
                })
            }
            None => None,
        };
        let cams = match config.renderer {
            RendererKind::RayCast => [
                CameraBackend::RayCast(RaycastCamera::new(intrinsics, mask)),
                CameraBackend::RayCast(RaycastCamera::new(intrinsics, mask)),
            ],
            #[cfg(feature = "opengl")]
            RendererKind::OpenGl => {
                use super::opengl_camera::OpenGlCamera;
                [
                    CameraBackend::OpenGl(OpenGlCamera::new(&model, intrinsics)?),
                    CameraBackend::OpenGl(OpenGlCamera::new(&model, intrinsics)?),
                ]
            }
            #[cfg(not(feature = "opengl"))]
            RendererKind::OpenGl => {
                return Err(SimError::Model("renderer opengl needs cds_reach built with `--features opengl`".into()))
            }
        };
        let data = MjData::new(model.clone());
        let guard = StateGuard::new(&data);
        let mut sim = IcubSim {
            data,
            joints,
            joint_index,
            eyes_version: 0.0,
            eyes_vergence: 0.0,
            objects,
            body_names,
            robot_body,
            arm_geoms,
            obstacle_geoms,
            obstacle_body,
            palm_body,
            table_top: scene.table.top_z(),
            table_body,
            cameras,
            cams,
            intrinsics,
            perturbation,
            perturbations: 0,
            obstacle_contact_steps: 0,
            workspace: config.bound_perturbations.then(|| scene.table.workspace()),
            guard,
            divergence: None,
        };
        for (name, q) in &scene.posture {
            sim.command(name, *q)
                .map_err(|e| SimError::Scene { file: scene.file.clone(), reason: format!("posture: {e}") })?;
        }
        // Start in the commanded posture, at rest.
        for j in &sim.joints {
            let target = sim.data.ctrl()[j.actuator];
            sim.data.qpos_mut()[j.qpos] = target;
        }
        sim.data.forward();
        Ok(sim)
    }

    /// The joint names a command may use: the actuated joints and the head port's
    /// `eyes_version` / `eyes_vergence`.
    pub fn commandable_joints(&self) -> Vec<&'static str> {
        let mut v: Vec<&'static str> = self.joints.iter().map(|j| j.name).collect();
        v.extend(["eyes_version", "eyes_vergence"]);
        v
    }

    /// Sets the position target of one joint, clamped to its limits; returns the value used.
    pub fn command(&mut self, name: &str, position: f64) -> Result<f64, SimError> {
        if !position.is_finite() {
            return Err(SimError::NotFinite { joint: name.to_string(), value: position });
        }
        match name {
            "eyes_version" | "eyes_vergence" => {
                if name == names::EYES_VERSION {
                    self.eyes_version = position;
                } else {
                    self.eyes_vergence = position;
                }
                let pan = names::eye_pans(self.eyes_version, self.eyes_vergence);
                self.command(names::RIGHT_EYE_PAN, pan.right)?;
                self.command(names::LEFT_EYE_PAN, pan.left)?;
                Ok(position)
            }
            _ => {
                let i = *self.joint_index.get(name).ok_or_else(|| SimError::UnknownJoint(name.to_string()))?;
                let j = &self.joints[i];
                let q = position.clamp(j.range[0], j.range[1]);
                self.data.ctrl_mut()[j.actuator] = q;
                Ok(q)
            }
        }
    }

    /// One physics step, then the scene's perturbation check and contact accounting.
    ///
    /// A step that diverges (see [`super::divergence`]) is undone and refused with
    /// [`SimError::Diverged`]; from then on the physics holds the last good state and every
    /// further step is refused the same way.
    pub fn step(&mut self) -> Result<(), SimError> {
        if let Some(d) = &self.divergence {
            return Err(SimError::Diverged(d.clone()));
        }
        self.guard.before(&self.data);
        self.data.step();
        if let Some(d) = self.guard.after(&mut self.data) {
            self.divergence = Some(d.clone());
            return Err(SimError::Diverged(d));
        }
        if self.obstacle_contact() {
            self.obstacle_contact_steps += 1;
        }
        if let Some(p) = self.perturbation {
            if !p.fired {
                // horizontal: from the palm to the object's axis, whatever the palm's height
                let offset = self.body_position(self.palm_body) - self.body_position(self.objects[p.object].body);
                if offset.x.hypot(offset.y) < p.trigger_distance {
                    let name = self.objects[p.object].name.clone();
                    if let Err(e) = self.perturb(&name, p.displacement) {
                        tracing::warn!("the scene's perturbation was not made: {e}");
                    }
                    if let Some(pp) = self.perturbation.as_mut() {
                        pp.fired = true;
                    }
                }
            }
        }
        Ok(())
    }

    /// Arms a perturbation like the scene's (seed 002 §4.2), replacing the scene's own or an
    /// earlier one: `object` jumps by `displacement` once the palm comes within
    /// `trigger_distance` (horizontally) of its axis. The displacement is bounded to the
    /// workspace when it fires.
    pub fn arm_perturbation(
        &mut self,
        object: &str,
        trigger_distance: f64,
        displacement: Vector3<f64>,
    ) -> Result<(), SimError> {
        let Some(index) = self.objects.iter().position(|o| o.name == object) else {
            return Err(SimError::UnknownObject {
                object: object.to_string(),
                known: self.objects.iter().map(|o| o.name.clone()).collect(),
            });
        };
        if !(trigger_distance.is_finite() && trigger_distance >= 0.0) || !displacement.iter().all(|x| x.is_finite()) {
            return Err(SimError::NotFinite { joint: format!("{object} perturbation"), value: trigger_distance });
        }
        self.perturbation = Some(ScenePerturbation { object: index, trigger_distance, displacement, fired: false });
        Ok(())
    }

    /// The divergence that stopped the physics, if one did.
    pub fn divergence(&self) -> Option<&Divergence> {
        self.divergence.as_ref()
    }

    /// Where perturbations may move objects (`None`: unbounded).
    pub fn workspace(&self) -> Option<Workspace> {
        self.workspace
    }

    /// Simulated time [ns].
    pub fn time_ns(&self) -> i64 {
        (self.data.ffi().time * 1e9).round() as i64
    }

    pub fn timestep(&self) -> f64 {
        self.data.model().ffi().opt.timestep
    }

    /// Moves a scene object by `displacement` at once (seed 002 §4.2); refused when the
    /// object would leave the [`Workspace`] (its origin is checked).
    pub fn perturb(&mut self, object: &str, displacement: Vector3<f64>) -> Result<(), SimError> {
        let Some(o) = self.objects.iter().find(|o| o.name == object).cloned() else {
            return Err(SimError::UnknownObject {
                object: object.to_string(),
                known: self.objects.iter().map(|o| o.name.clone()).collect(),
            });
        };
        if !displacement.iter().all(|x| x.is_finite()) {
            return Err(SimError::NotFinite { joint: format!("{object} displacement"), value: f64::NAN });
        }
        let to = self.body_position(o.body) + displacement;
        if let Some(w) = self.workspace.filter(|w| !w.contains(&to)) {
            return Err(SimError::OutsideWorkspace { object: object.to_string(), to: to.into(), workspace: w });
        }
        let q = self.data.qpos_mut();
        for k in 0..3 {
            q[o.qpos + k] += displacement[k];
        }
        self.data.forward();
        self.perturbations += 1;
        Ok(())
    }

    fn body_position(&self, body: usize) -> Vector3<f64> {
        Vector3::from(self.data.xpos()[body])
    }

    fn body_pose(&self, body: usize) -> Isometry3<f64> {
        let p = self.data.xpos()[body];
        let q = self.data.xquat()[body];
        Isometry3::from_parts(
            Translation3::new(p[0], p[1], p[2]),
            UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])),
        )
    }

    /// Pose of a named scene object in the root frame.
    pub fn object_pose(&self, name: &str) -> Option<Isometry3<f64>> {
        self.objects.iter().find(|o| o.name == name).map(|o| self.body_pose(o.body))
    }

    /// Every scene object's name and pose in the root frame.
    pub fn object_poses(&self) -> impl Iterator<Item = (&str, Isometry3<f64>)> + '_ {
        self.objects.iter().map(|o| (o.name.as_str(), self.body_pose(o.body)))
    }

    /// The right palm pose in the root frame.
    pub fn palm_pose(&self) -> Isometry3<f64> {
        self.body_pose(self.palm_body)
    }

    /// Body pairs of the current contacts, without allocating.
    fn contact_bodies(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        let geom_body = self.data.model().geom_bodyid();
        let n = self.data.ffi().ncon.max(0) as usize;
        let contacts: &[_] = if n == 0 || self.data.ffi().contact.is_null() {
            &[]
        } else {
            // SAFETY: MuJoCo keeps `ncon` valid contacts at `contact` after a step.
            unsafe { std::slice::from_raw_parts(self.data.ffi().contact, n) }
        };
        contacts.iter().filter_map(move |c| {
            let (g1, g2) = (c.geom[0], c.geom[1]);
            (g1 >= 0 && g2 >= 0).then(|| (geom_body[g1 as usize] as usize, geom_body[g2 as usize] as usize))
        })
    }

    /// Body pairs of the current contacts.
    pub fn contacts(&self) -> Vec<(usize, usize)> {
        self.contact_bodies().collect()
    }

    fn obstacle_contact(&self) -> bool {
        let is_obstacle = |x: usize| self.obstacle_body.get(x).copied().unwrap_or(false);
        self.contact_bodies()
            .any(|(a, b)| (is_obstacle(a) && self.robot_body[b]) || (is_obstacle(b) && self.robot_body[a]))
    }

    /// Joint states of the actuated joints plus the head port's version and vergence.
    pub fn joint_readings(&self) -> JointReadings {
        let q = self.data.qpos();
        let v = self.data.qvel();
        let f = self.data.actuator_force();
        let mut js = JointReadings::default();
        for j in &self.joints {
            js.names.push(j.name);
            js.position.push(q[j.qpos]);
            js.velocity.push(v[j.dof]);
            js.effort.push(f[j.actuator]);
        }
        let get = |n: &str| self.joint_index.get(n).map(|&i| &self.joints[i]);
        if let (Some(r), Some(l)) = (get(names::RIGHT_EYE_PAN), get(names::LEFT_EYE_PAN)) {
            let (ver, verg) = names::version_vergence(Stereo { left: q[l.qpos], right: q[r.qpos] });
            let (dver, dverg) = names::version_vergence(Stereo { left: v[l.dof], right: v[r.dof] });
            js.names.extend([names::EYES_VERSION, names::EYES_VERGENCE]);
            js.position.extend([ver, verg]);
            js.velocity.extend([dver, dverg]);
            js.effort.extend([0.0, 0.0]);
        }
        js
    }

    /// Renders one eye's camera; the frame is rgb8, row major, `width × height` of
    /// [`IcubSim::intrinsics`]. On a renderer failure the frame is black and the error logged.
    pub fn render(&mut self, eye: Side) -> &[u8] {
        let k = eye.index();
        let cam_id = self.cameras[k];
        match &mut self.cams[k] {
            CameraBackend::RayCast(c) => c.render(&self.data, cam_id),
            #[cfg(feature = "opengl")]
            CameraBackend::OpenGl(c) => {
                let failure = c.render(&mut self.data, cam_id).err();
                match failure {
                    None => c.frame(),
                    Some(e) => {
                        tracing::warn!("{e}");
                        c.black_frame()
                    }
                }
            }
        }
    }

    /// With the ray-cast renderer: `eye`'s view of the present state, for a camera of
    /// [`IcubSim::detached_camera`] to cast on another thread (None for other renderers).
    pub fn camera_view(&self, eye: Side) -> Option<CameraView> {
        let k = eye.index();
        match &self.cams[k] {
            CameraBackend::RayCast(_) => Some(CameraView::capture(&self.data, self.cameras[k])),
            #[cfg(feature = "opengl")]
            CameraBackend::OpenGl(_) => None,
        }
    }

    /// With the ray-cast renderer: a camera like the eyes' (intrinsics, geom groups,
    /// bounds) with buffers of its own, to cast [`IcubSim::camera_view`]s elsewhere.
    pub fn detached_camera(&self) -> Option<RaycastCamera> {
        match &self.cams[0] {
            CameraBackend::RayCast(c) => Some(c.twin()),
            #[cfg(feature = "opengl")]
            CameraBackend::OpenGl(_) => None,
        }
    }

    /// Which pixels the ray-cast cameras cast each geom over (no effect on other renderers).
    pub fn set_camera_bounds(&mut self, bounds: super::raycast_camera::Bounds) {
        for cam in &mut self.cams {
            #[allow(irrefutable_let_patterns)]
            if let CameraBackend::RayCast(c) = cam {
                c.set_bounds(bounds);
            }
        }
    }

    /// After [`IcubSim::render`] of `eye` with the ray-cast renderer: the share of pixels
    /// whose geom agrees with MuJoCo's `mj_multiRay` (None for other renderers).
    pub fn raycast_agreement(&mut self, eye: Side) -> Option<f64> {
        let k = eye.index();
        let cam_id = self.cameras[k];
        match &self.cams[k] {
            CameraBackend::RayCast(c) => Some(c.agreement_with_mujoco(&mut self.data, cam_id)),
            #[cfg(feature = "opengl")]
            CameraBackend::OpenGl(_) => None,
        }
    }

    pub fn intrinsics(&self) -> PinholeCamera {
        self.intrinsics
    }

    /// Pose of an eye camera in the root frame (optical frame: z forward, x right, y down).
    pub fn camera_pose(&self, eye: Side) -> Isometry3<f64> {
        let body = names::camera_link(eye);
        let id = self.body_names.iter().position(|n| n == body).unwrap_or(0);
        self.body_pose(id)
    }

    /// Everything the simulator knows, for tests and reports.
    /// The least distance now between the right arm's collision geoms and the obstacles'
    /// (MuJoCo's `mj_geomDistance`, capped at [`ARM_DISTANCE_MAX`]); `None` without obstacles.
    pub fn arm_obstacle_distance(&mut self) -> Option<f64> {
        let mut least: Option<f64> = None;
        for &a in &self.arm_geoms {
            for &o in &self.obstacle_geoms {
                if let Ok(d) = self.data.try_geom_distance(a, o, ARM_DISTANCE_MAX, None) {
                    least = Some(least.map_or(d, |l| l.min(d)));
                }
            }
        }
        least
    }

    pub fn ground_truth(&mut self) -> GroundTruth {
        let arm_obstacle_distance = self.arm_obstacle_distance();
        let contacts = self.contacts();
        let target = self.objects.iter().find(|o| o.role == Role::Target);
        let on_target = self.parts_on_target();
        let upright = target
            .map(|t| {
                let r = self.body_pose(t.body).rotation;
                grasp::upright((r * Vector3::z()).z)
            })
            .unwrap_or(false);
        let grasped = grasp::grasped(&on_target, upright);
        let off_table = target.is_some_and(|t| {
            let on_table = contacts.iter().any(|&(a, b)| {
                let pair = |x: usize, y: usize| x == t.body && Some(y) == self.table_body;
                pair(a, b) || pair(b, a)
            });
            !on_table && self.body_position(t.body).z > self.table_top + HELD_CLEARANCE
        });
        GroundTruth {
            object_names: self.objects.iter().map(|o| o.name.clone()).collect(),
            object_poses: self.objects.iter().map(|o| self.body_pose(o.body)).collect(),
            palm_pose: self.palm_pose(),
            contacts: contacts
                .iter()
                .map(|&(a, b)| BodyContact { a: self.body_names[a].clone(), b: self.body_names[b].clone() })
                .collect(),
            target_grasped: grasped,
            target_held: grasped && off_table,
            target_upright: upright,
            obstacle_touched: self.obstacle_contact_steps > 0,
            obstacle_contact_steps: self.obstacle_contact_steps,
            arm_obstacle_distance,
            perturbations: self.perturbations,
            divergence: self.divergence.as_ref().map(|d| d.to_string()),
        }
    }

    /// The robot parts touching the target now.
    pub fn parts_on_target(&self) -> Vec<HandPart> {
        let Some(t) = self.objects.iter().find(|o| o.role == Role::Target) else {
            return vec![];
        };
        self.contacts()
            .iter()
            .filter_map(|&(a, b)| {
                if a == t.body && self.robot_body[b] {
                    Some(grasp::hand_part(&self.body_names[b]))
                } else if b == t.body && self.robot_body[a] {
                    Some(grasp::hand_part(&self.body_names[a]))
                } else {
                    None
                }
            })
            .collect()
    }
}
