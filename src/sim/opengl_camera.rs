//! Camera images from MuJoCo's OpenGL renderer (feature `opengl`, needs an EGL device:
//! a GPU or a Mesa EGL driver). The full renderer draws the robot's visual meshes and
//! lights; the ray-cast camera stays the default on CPU-only machines.

use mujoco_rs::prelude::*;
use mujoco_rs::renderer::MjRenderer;
use mujoco_rs::wrappers::mj_model::traits::ModelType;
use mujoco_rs::wrappers::mj_visualization::MjvCamera;

use super::error::SimError;
use crate::types::PinholeCamera;

/// One offscreen OpenGL renderer for a fixed model camera.
pub struct OpenGlCamera {
    pub intrinsics: PinholeCamera,
    renderer: MjRenderer,
    rgb: Vec<u8>,
}

impl OpenGlCamera {
    pub fn new(model: &MjModel, intrinsics: PinholeCamera) -> Result<Self, SimError> {
        let renderer = MjRenderer::builder()
            .width(intrinsics.width)
            .height(intrinsics.height)
            .build(model)
            .map_err(|e| SimError::Model(format!("OpenGL renderer: {e}")))?;
        let n = (intrinsics.width * intrinsics.height * 3) as usize;
        Ok(OpenGlCamera { intrinsics, renderer, rgb: vec![0; n] })
    }

    /// The last frame (rgb8; black after a failure).
    pub fn frame(&self) -> &[u8] {
        &self.rgb
    }

    /// A black frame (after a renderer failure).
    pub fn black_frame(&mut self) -> &[u8] {
        self.rgb.fill(0);
        &self.rgb
    }

    /// Renders model camera `cam_id`; on a GL failure the frame is black and the error returned.
    pub fn render<M: ModelType>(&mut self, data: &mut MjData<M>, cam_id: usize) -> Result<&[u8], SimError> {
        self.renderer.set_camera(MjvCamera::new_fixed(cam_id));
        let gl = |e: mujoco_rs::renderer::RendererError| SimError::Model(format!("OpenGL render: {e}"));
        self.renderer.sync_data(data).map_err(gl)?;
        self.renderer.render().map_err(gl)?;
        match self.renderer.rgb_flat() {
            Some(px) if px.len() == self.rgb.len() => self.rgb.copy_from_slice(px),
            _ => self.rgb.fill(0),
        }
        Ok(&self.rgb)
    }
}
