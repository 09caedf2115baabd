//! What a ray-cast frame needs from the simulation, copied out of MuJoCo's data: the
//! camera's pose and each drawable geom's type, size, colour, group and pose. A frame cast
//! from a view is the frame cast from the data it was captured from, so that the cast can
//! run on another thread while the physics steps on (the simulator node does that).

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::mj_model::traits::ModelType;
use nalgebra::{Matrix3, Vector3};

use super::primitive_raycast::{BOX, CAPSULE, CYLINDER, ELLIPSOID, PLANE, SPHERE};

/// One camera's view of the scene at one instant.
#[derive(Debug, Clone, Default)]
pub struct CameraView {
    /// Camera position, world frame.
    pub(super) position: Vector3<f64>,
    /// Camera frame → world (MuJoCo's camera frame: x right, y up, looking along −z).
    pub(super) rotation: Matrix3<f64>,
    /// The geoms a camera can draw (primitives, not fully transparent).
    pub(super) geoms: Vec<ViewGeom>,
}

/// A drawable geom as a view holds it.
#[derive(Debug, Clone, Copy)]
pub(super) struct ViewGeom {
    /// MuJoCo's geom id.
    pub id: usize,
    /// MuJoCo geom type ([`super::primitive_raycast`]).
    pub ty: i32,
    pub size: [f64; 3],
    /// Radius of the bounding sphere about the geom's origin.
    pub rbound: f64,
    pub group: i32,
    pub rgba: [f32; 4],
    /// Geom position, world frame.
    pub position: Vector3<f64>,
    /// Geom frame → world.
    pub rotation: Matrix3<f64>,
}

impl CameraView {
    /// The view of camera `cam_id` in `data`'s present state.
    pub fn capture<M: ModelType>(data: &MjData<M>, cam_id: usize) -> Self {
        let mut view = Self::default();
        view.recapture(data, cam_id);
        view
    }

    /// Captures again into the same buffers (no allocation once they are large enough).
    pub fn recapture<M: ModelType>(&mut self, data: &MjData<M>, cam_id: usize) {
        let model = data.model();
        self.position = Vector3::from(data.cam_xpos()[cam_id]);
        self.rotation = row_major(&data.cam_xmat()[cam_id]);
        let (types, sizes, rbound, groups, rgba) =
            (model.geom_type(), model.geom_size(), model.geom_rbound(), model.geom_group(), model.geom_rgba());
        let (gpos, gmat) = (data.geom_xpos(), data.geom_xmat());
        self.geoms.clear();
        for g in 0..types.len() {
            let ty = types[g] as i32;
            if rgba[g][3] <= 0.0 || !matches!(ty, PLANE | SPHERE | CAPSULE | ELLIPSOID | CYLINDER | BOX) {
                continue;
            }
            self.geoms.push(ViewGeom {
                id: g,
                ty,
                size: sizes[g],
                rbound: rbound[g],
                group: groups[g],
                rgba: rgba[g],
                position: Vector3::from(gpos[g]),
                rotation: row_major(&gmat[g]),
            });
        }
    }
}

/// A MuJoCo row-major 3×3 matrix.
#[inline]
pub(super) fn row_major(m: &[f64; 9]) -> Matrix3<f64> {
    Matrix3::new(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8])
}
