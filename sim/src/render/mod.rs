//! Headless rendering of RGB, depth and instance masks: an extract step from the snapshot, a CPU
//! rasterizer and a wgpu backend that draw the same meshes with the same shading.

mod camera;
mod cpu_renderer;
mod extract;
#[cfg(feature = "gpu")]
mod gpu_renderer;
mod lighting;
mod mesh;
mod renderer;

pub use camera::{Camera, FAR_M, NEAR_M};
pub use cpu_renderer::CpuRenderer;
pub use extract::{DrawItem, FrameScene, MeshLibrary, PointLight, extract, linear};
pub use hearth_api::{Frame, InstanceId};
pub use mesh::{Mesh, Vertex};
pub use renderer::{RenderConfig, Renderer, RendererKind};
