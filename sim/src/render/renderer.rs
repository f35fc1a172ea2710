//! Choosing a backend and drawing views of the world.

use serde::{Deserialize, Serialize};

use super::camera::Camera;
use super::cpu_renderer::CpuRenderer;
use super::extract::{FrameScene, MeshLibrary};
use crate::error::SimError;
use hearth_api::Frame;

/// Which backend draws.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RendererKind {
    /// A real GPU if one is present, else the CPU rasterizer (faster than software GPU drivers).
    #[default]
    Auto,
    /// wgpu on whatever adapter exists (a GPU, or lavapipe/llvmpipe).
    Gpu,
    /// The built-in multi-core CPU rasterizer.
    Cpu,
}

impl std::str::FromStr for RendererKind {
    type Err = SimError;
    fn from_str(s: &str) -> Result<Self, SimError> {
        match s {
            "auto" => Ok(RendererKind::Auto),
            "gpu" => Ok(RendererKind::Gpu),
            "cpu" => Ok(RendererKind::Cpu),
            other => Err(SimError::Config(format!(
                "unknown renderer {other:?} (auto, gpu or cpu)"
            ))),
        }
    }
}

/// Rendering settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RenderConfig {
    /// Render a frame after every step and report visibility. Default: true.
    pub enabled: bool,
    /// Frame width, pixels. Default: 300.
    pub width: u32,
    /// Frame height, pixels. Default: 300.
    pub height: u32,
    /// Vertical field of view, degrees. Default: 90.
    pub fov_deg: f32,
    /// Backend. Default: auto.
    pub renderer: RendererKind,
    /// CPU rasterizer threads, 0 for one per core. Default: 0.
    pub threads: usize,
    /// Pixels an object needs in the instance mask to count as visible. Default: 10.
    pub min_visible_pixels: u32,
    /// Draw a frame only when one is needed (before an interaction, or when asked for) instead
    /// of after every step. Outcomes are identical, since a frame is a pure function of the
    /// world; steps without a frame report visibility as unknown. For dataset generation without
    /// frames. Default: false.
    pub on_demand: bool,
    /// Draw colour. Off, the CPU rasterizer draws only depth and instance ids (about half the
    /// work) and frames' RGB stays black: for planners and datasets without frames. Default: true.
    pub colour: bool,
}

impl Default for RenderConfig {
    fn default() -> Self {
        RenderConfig {
            enabled: true,
            width: 300,
            height: 300,
            fov_deg: 90.0,
            renderer: RendererKind::Auto,
            threads: 0,
            min_visible_pixels: 10,
            on_demand: false,
            colour: true,
        }
    }
}

impl RenderConfig {
    /// Checks the values, so that rendering never meets a nonsensical config.
    pub fn validate(&self) -> Result<(), SimError> {
        if !(1..=4096).contains(&self.width) || !(1..=4096).contains(&self.height) {
            return Err(SimError::Config(format!(
                "render: frame size {}x{} outside 1..4096",
                self.width, self.height
            )));
        }
        if !(self.fov_deg > 1.0 && self.fov_deg < 179.0) {
            return Err(SimError::Config(format!(
                "render: fov_deg {} outside (1, 179)",
                self.fov_deg
            )));
        }
        Ok(())
    }
}

/// A backend, ready to draw.
pub enum Renderer {
    Cpu(CpuRenderer),
    #[cfg(feature = "gpu")]
    Gpu(Box<super::gpu_renderer::GpuRenderer>),
}

impl Renderer {
    /// Opens the backend `config.renderer` asks for. `Gpu` fails when no adapter exists;
    /// `Auto` takes a real (hardware) GPU when there is one, else the CPU rasterizer.
    pub fn new(config: &RenderConfig) -> Result<Renderer, SimError> {
        config.validate()?;
        match config.renderer {
            RendererKind::Cpu => Ok(Renderer::Cpu(
                CpuRenderer::new(config.threads).with_colour(config.colour),
            )),
            #[cfg(feature = "gpu")]
            RendererKind::Gpu => Ok(Renderer::Gpu(Box::new(
                super::gpu_renderer::GpuRenderer::new(false)?,
            ))),
            #[cfg(not(feature = "gpu"))]
            RendererKind::Gpu => Err(SimError::Render(
                "this build has no GPU backend (build with the `gpu` feature)".into(),
            )),
            RendererKind::Auto => {
                #[cfg(feature = "gpu")]
                if super::gpu_renderer::GpuRenderer::hardware_available()
                    && let Ok(gpu) = super::gpu_renderer::GpuRenderer::new(true)
                {
                    return Ok(Renderer::Gpu(Box::new(gpu)));
                }
                Ok(Renderer::Cpu(
                    CpuRenderer::new(config.threads).with_colour(config.colour),
                ))
            }
        }
    }

    /// Short name of the backend and adapter, e.g. `cpu (2 threads)` or `gpu (llvmpipe, Vulkan)`.
    pub fn describe(&self) -> String {
        match self {
            Renderer::Cpu(c) => format!("cpu ({} threads)", c.threads()),
            #[cfg(feature = "gpu")]
            Renderer::Gpu(g) => format!("gpu ({})", g.adapter_name()),
        }
    }

    /// Whether this is the CPU rasterizer.
    pub fn is_cpu(&self) -> bool {
        matches!(self, Renderer::Cpu(_))
    }

    /// Draws `scene` from each camera, reusing the buffers of `recycled` frames where their
    /// size matches.
    pub fn render(
        &mut self,
        scene: &FrameScene,
        meshes: &MeshLibrary,
        cameras: &[Camera],
        mut recycled: Vec<Frame>,
    ) -> Result<Vec<Frame>, SimError> {
        match self {
            Renderer::Cpu(c) => {
                let mut frames = Vec::with_capacity(cameras.len());
                for cam in cameras {
                    let mut frame = recycled
                        .pop()
                        .unwrap_or_else(|| Frame::empty(cam.width, cam.height));
                    c.render_into(scene, meshes, cam, &mut frame);
                    frames.push(frame);
                }
                Ok(frames)
            }
            #[cfg(feature = "gpu")]
            Renderer::Gpu(g) => g.render(scene, meshes, cameras),
        }
    }
}
