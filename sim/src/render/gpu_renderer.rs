//! The wgpu backend: headless, on any adapter (a GPU, or lavapipe/llvmpipe). The only file in
//! Hearth that talks to wgpu. Depth is written as the bits of an `f32` to an `R32Uint` colour
//! target (GL cannot copy depth textures, and GLES cannot render to `R32Float` without
//! `EXT_color_buffer_float`), and instance ids to another `R32Uint`.

use std::collections::HashMap;

use glam::Mat4;
use wgpu::util::DeviceExt;

use super::camera::Camera;
use super::extract::{FrameScene, MeshLibrary};
use super::lighting::MAX_LIGHTS;
use crate::error::SimError;
use hearth_api::{Frame, InstanceId};

const COLOUR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;
const INSTANCE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;
const Z_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Every format the pipeline renders to.
const TARGET_FORMATS: [wgpu::TextureFormat; 4] =
    [COLOUR_FORMAT, DEPTH_FORMAT, INSTANCE_FORMAT, Z_FORMAT];

/// The first of the pipeline's target formats `adapter` cannot render to, if any.
fn unrenderable_format(adapter: &wgpu::Adapter) -> Option<wgpu::TextureFormat> {
    TARGET_FORMATS.into_iter().find(|&format| {
        !adapter
            .get_texture_format_features(format)
            .allowed_usages
            .contains(wgpu::TextureUsages::RENDER_ATTACHMENT)
    })
}

/// Per-draw data: model and normal matrices, albedo and glow, instance id (144 bytes).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct InstanceData {
    model: [[f32; 4]; 4],
    normal: [[f32; 4]; 3],
    albedo_glow: [f32; 4],
    instance: [u32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    view: [[f32; 4]; 4],
    light_count: [u32; 4],
    light_position: [[f32; 4]; MAX_LIGHTS],
    light_colour: [[f32; 4]; MAX_LIGHTS],
}

/// Meshes uploaded for one mesh library: where each mesh's indices start and its vertex base.
struct UploadedMeshes {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    ranges: Vec<(u32, u32, i32)>,
}

struct Targets {
    width: u32,
    height: u32,
    colour: wgpu::Texture,
    depth: wgpu::Texture,
    instance: wgpu::Texture,
    z: wgpu::Texture,
    readback: wgpu::Buffer,
    padded_row: u32,
}

/// A wgpu device with Hearth's pipeline.
pub struct GpuRenderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    pipeline: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    adapter: String,
    meshes: HashMap<u64, UploadedMeshes>,
    targets: Option<Targets>,
}

fn err(e: impl std::fmt::Display) -> SimError {
    SimError::Render(e.to_string())
}

impl GpuRenderer {
    /// Opens the first adapter `WGPU_BACKEND` allows (all backends when unset). With
    /// `hardware_only`, software adapters (lavapipe, llvmpipe) are refused.
    pub fn new(hardware_only: bool) -> Result<GpuRenderer, SimError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        if hardware_only && std::env::var_os("WGPU_BACKEND").is_none() {
            // Probing for a real GPU: the native APIs only, not GL (whose EGL probe is slow and noisy).
            desc.backends = wgpu::Backends::PRIMARY;
        }
        Self::open(desc, hardware_only)
    }

    /// Opens the first adapter of `desc`'s backends; an adapter that cannot render to one of the
    /// targets' formats is refused with a message naming it, rather than failing validation later.
    fn open(desc: wgpu::InstanceDescriptor, hardware_only: bool) -> Result<GpuRenderer, SimError> {
        let instance = wgpu::Instance::new(desc);
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            ..Default::default()
        }))
        .map_err(|e| err(format!("no GPU adapter: {e}")))?;
        let info = adapter.get_info();
        if hardware_only
            && matches!(
                info.device_type,
                wgpu::DeviceType::Cpu | wgpu::DeviceType::Other
            )
        {
            return Err(err(format!("{} is a software adapter", info.name)));
        }
        if let Some(format) = unrenderable_format(&adapter) {
            return Err(err(format!(
                "{} ({:?}) cannot render to {format:?}",
                info.name, info.backend
            )));
        }
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("hearth"),
            required_features: wgpu::Features::empty(),
            required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(err)?;
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("hearth shader"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shader.wgsl").into()),
        });
        let layout_entry = wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: None,
            entries: &[layout_entry],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: None,
            bind_group_layouts: &[Some(&bgl)],
            immediate_size: 0,
        });
        let vertex_attrs =
            wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32, 3 => Float32];
        let instance_attrs = wgpu::vertex_attr_array![
            4 => Float32x4, 5 => Float32x4, 6 => Float32x4, 7 => Float32x4,
            8 => Float32x4, 9 => Float32x4, 10 => Float32x4, 11 => Float32x4, 12 => Uint32x4
        ];
        let buffers = [
            Some(wgpu::VertexBufferLayout {
                array_stride: 32,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &vertex_attrs,
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<InstanceData>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &instance_attrs,
            }),
        ];
        let target = |format| {
            Some(wgpu::ColorTargetState {
                format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })
        };
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("hearth pipeline"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &buffers,
            },
            primitive: wgpu::PrimitiveState {
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: Z_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[
                    target(COLOUR_FORMAT),
                    target(DEPTH_FORMAT),
                    target(INSTANCE_FORMAT),
                ],
            }),
            multiview_mask: None,
            cache: None,
        });
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &bgl,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let adapter = format!("{}, {:?}", info.name, info.backend);
        Ok(GpuRenderer {
            device,
            queue,
            pipeline,
            globals,
            bind_group,
            adapter,
            meshes: HashMap::new(),
            targets: None,
        })
    }

    /// Whether a hardware GPU adapter exists, probed once per process.
    pub fn hardware_available() -> bool {
        static PROBE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
        *PROBE.get_or_init(|| GpuRenderer::new(true).is_ok())
    }

    /// The adapter's name and API.
    pub fn adapter_name(&self) -> &str {
        &self.adapter
    }

    fn upload(&mut self, meshes: &MeshLibrary) -> u64 {
        let key = meshes.id();
        if !self.meshes.contains_key(&key) {
            let count: usize = meshes.meshes.iter().map(|m| m.vertices.len()).sum();
            let mut vertices: Vec<[f32; 8]> = Vec::with_capacity(count);
            let mut indices: Vec<u32> = Vec::new();
            let mut ranges = Vec::new();
            for m in &meshes.meshes {
                ranges.push((
                    indices.len() as u32,
                    m.indices.len() as u32,
                    vertices.len() as i32,
                ));
                vertices.extend(m.vertices.iter().map(|v| {
                    [
                        v.position[0],
                        v.position[1],
                        v.position[2],
                        v.normal[0],
                        v.normal[1],
                        v.normal[2],
                        v.shade,
                        v.glow,
                    ]
                }));
                indices.extend_from_slice(&m.indices);
            }
            let vertices = self
                .device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("vertices"),
                    contents: bytemuck::cast_slice(&vertices),
                    usage: wgpu::BufferUsages::VERTEX,
                });
            let indices = self
                .device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("indices"),
                    contents: bytemuck::cast_slice(&indices),
                    usage: wgpu::BufferUsages::INDEX,
                });
            // One library at a time is enough for an environment: drop the others.
            self.meshes.clear();
            self.meshes.insert(
                key,
                UploadedMeshes {
                    vertices,
                    indices,
                    ranges,
                },
            );
        }
        key
    }

    fn targets(&mut self, width: u32, height: u32) -> &Targets {
        if self
            .targets
            .as_ref()
            .is_none_or(|t| t.width != width || t.height != height)
        {
            let tex = |format, usage| {
                self.device.create_texture(&wgpu::TextureDescriptor {
                    label: None,
                    size: wgpu::Extent3d {
                        width,
                        height,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage,
                    view_formats: &[],
                })
            };
            let out = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
            let padded_row = (width * 4).div_ceil(256) * 256;
            let readback = self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("readback"),
                size: (padded_row * height * 3) as u64,
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            });
            self.targets = Some(Targets {
                width,
                height,
                colour: tex(COLOUR_FORMAT, out),
                depth: tex(DEPTH_FORMAT, out),
                instance: tex(INSTANCE_FORMAT, out),
                z: tex(Z_FORMAT, wgpu::TextureUsages::RENDER_ATTACHMENT),
                readback,
                padded_row,
            });
        }
        self.targets.as_ref().expect("just created")
    }

    /// Draws `scene` from each camera.
    pub fn render(
        &mut self,
        scene: &FrameScene,
        meshes: &MeshLibrary,
        cameras: &[Camera],
    ) -> Result<Vec<Frame>, SimError> {
        let key = self.upload(meshes);
        let instances: Vec<InstanceData> = scene
            .items
            .iter()
            .map(|item| {
                let n = item.normal;
                InstanceData {
                    model: item.model.to_cols_array_2d(),
                    normal: [
                        n.x_axis.extend(0.0).to_array(),
                        n.y_axis.extend(0.0).to_array(),
                        n.z_axis.extend(0.0).to_array(),
                    ],
                    albedo_glow: item.albedo.extend(item.glow).to_array(),
                    instance: [item.instance.raw(), 0, 0, 0],
                }
            })
            .collect();
        let instance_buffer = self
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("instances"),
                contents: bytemuck::cast_slice(&instances),
                usage: wgpu::BufferUsages::VERTEX,
            });
        let mut lights = Globals {
            view_proj: Mat4::IDENTITY.to_cols_array_2d(),
            view: Mat4::IDENTITY.to_cols_array_2d(),
            light_count: [scene.lights.len().min(MAX_LIGHTS) as u32, 0, 0, 0],
            light_position: [[0.0; 4]; MAX_LIGHTS],
            light_colour: [[0.0; 4]; MAX_LIGHTS],
        };
        for (i, l) in scene.lights.iter().take(MAX_LIGHTS).enumerate() {
            lights.light_position[i] = l.position.extend(1.0).to_array();
            lights.light_colour[i] = l.colour.extend(0.0).to_array();
        }
        let mut frames = Vec::with_capacity(cameras.len());
        for cam in cameras {
            let mut globals = lights;
            globals.view_proj = (cam.projection() * cam.view()).to_cols_array_2d();
            globals.view = cam.view().to_cols_array_2d();
            self.queue
                .write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
            self.targets(cam.width, cam.height);
            let t = self.targets.as_ref().expect("targets");
            let uploaded = &self.meshes[&key];
            let views =
                [&t.colour, &t.depth, &t.instance].map(|tex| tex.create_view(&Default::default()));
            let z_view = t.z.create_view(&Default::default());
            let mut encoder = self.device.create_command_encoder(&Default::default());
            {
                let attach = |view, clear| {
                    Some(wgpu::RenderPassColorAttachment {
                        view,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(clear),
                            store: wgpu::StoreOp::Store,
                        },
                    })
                };
                let black = wgpu::Color {
                    r: 0.0,
                    g: 0.0,
                    b: 0.0,
                    a: 1.0,
                };
                let zero = wgpu::Color {
                    r: 0.0,
                    g: 0.0,
                    b: 0.0,
                    a: 0.0,
                };
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("frame"),
                    color_attachments: &[
                        attach(&views[0], black),
                        attach(&views[1], zero),
                        attach(&views[2], zero),
                    ],
                    depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                        view: &z_view,
                        depth_ops: Some(wgpu::Operations {
                            load: wgpu::LoadOp::Clear(1.0),
                            store: wgpu::StoreOp::Store,
                        }),
                        stencil_ops: None,
                    }),
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
                pass.set_pipeline(&self.pipeline);
                pass.set_bind_group(0, &self.bind_group, &[]);
                pass.set_vertex_buffer(0, uploaded.vertices.slice(..));
                pass.set_vertex_buffer(1, instance_buffer.slice(..));
                pass.set_index_buffer(uploaded.indices.slice(..), wgpu::IndexFormat::Uint32);
                for (i, item) in scene.items.iter().enumerate() {
                    let (first, count, base) = uploaded.ranges[item.mesh as usize];
                    pass.draw_indexed(first..first + count, base, i as u32..i as u32 + 1);
                }
            }
            let plane = (t.padded_row * t.height) as u64;
            for (k, tex) in [&t.colour, &t.depth, &t.instance].into_iter().enumerate() {
                encoder.copy_texture_to_buffer(
                    wgpu::TexelCopyTextureInfo {
                        texture: tex,
                        mip_level: 0,
                        origin: wgpu::Origin3d::ZERO,
                        aspect: wgpu::TextureAspect::All,
                    },
                    wgpu::TexelCopyBufferInfo {
                        buffer: &t.readback,
                        layout: wgpu::TexelCopyBufferLayout {
                            offset: plane * k as u64,
                            bytes_per_row: Some(t.padded_row),
                            rows_per_image: None,
                        },
                    },
                    wgpu::Extent3d {
                        width: t.width,
                        height: t.height,
                        depth_or_array_layers: 1,
                    },
                );
            }
            self.queue.submit([encoder.finish()]);
            let slice = t.readback.slice(..);
            let (tx, rx) = std::sync::mpsc::channel();
            slice.map_async(wgpu::MapMode::Read, move |r| {
                let _ = tx.send(r);
            });
            self.device
                .poll(wgpu::PollType::wait_indefinitely())
                .map_err(err)?;
            rx.recv().map_err(err)?.map_err(err)?;
            let mut frame = Frame::empty(t.width, t.height);
            {
                let data = slice.get_mapped_range().map_err(err)?;
                let (w, h, row) = (t.width as usize, t.height as usize, t.padded_row as usize);
                for y in 0..h {
                    for x in 0..w {
                        let i = y * w + x;
                        let o = y * row + x * 4;
                        frame.rgb[i * 3..i * 3 + 3].copy_from_slice(&data[o..o + 3]);
                        let d = plane as usize + o;
                        frame.depth_m[i] =
                            f32::from_le_bytes([data[d], data[d + 1], data[d + 2], data[d + 3]]);
                        let s = 2 * plane as usize + o;
                        frame.instance[i] = InstanceId::from_raw(u32::from_le_bytes([
                            data[s],
                            data[s + 1],
                            data[s + 2],
                            data[s + 3],
                        ]));
                    }
                }
            }
            t.readback.unmap();
            frames.push(frame);
        }
        Ok(frames)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Depth used to go to an `R32Float` target, which GLES does not render to without
    /// `EXT_color_buffer_float`: on a machine whose only adapter was GL (llvmpipe), creating the
    /// pipeline failed wgpu's validation and panicked. Skipped where no GL adapter opens.
    #[test]
    fn regression_gles_adapter_could_not_render_depth() {
        let gl = || {
            let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
            desc.backends = wgpu::Backends::GL;
            desc
        };
        let instance = wgpu::Instance::new(gl());
        let Ok(adapter) =
            pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions::default()))
        else {
            eprintln!("no GL adapter here: skipping");
            return;
        };
        if let Some(format) = unrenderable_format(&adapter) {
            panic!("{format:?} is not renderable on {:?}", adapter.get_info());
        }
        let renderer = GpuRenderer::open(gl(), false).expect("the GL adapter opens");
        assert!(
            renderer.adapter_name().contains("Gl"),
            "{}",
            renderer.adapter_name()
        );
    }
}
