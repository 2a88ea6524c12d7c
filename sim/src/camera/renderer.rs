//! Offscreen wgpu rendering of the scene into an sRGB image read back to the CPU.

use bytemuck::{Pod, Zeroable};
use msgs::{CameraFrame, SimTime};
use thiserror::Error;
use tracks::Track;

use super::bake::{bake_ground, BakeInputs, BakeRegion, BAKE_MAX_SIDE};
use super::mesh::{chunk, Chunk, Mesh, Vertex};
use super::params::{CameraParams, GraphicsBackend, Lighting};
use super::pose::CameraPose;
use super::scene::{bake_scene, build_scene, ground_bounds, SceneParams};

/// What a user needs to install when no graphics adapter exists.
pub const INSTALL_HINT: &str = "install a GPU driver, or Mesa's software renderer: \
`apt-get install -y --no-install-recommends libegl1 libgl1-mesa-dri` (OpenGL through llvmpipe) \
or `apt-get install -y --no-install-recommends mesa-vulkan-drivers` (Vulkan through lavapipe)";

/// Why the camera could not render.
#[derive(Debug, Error)]
pub enum CameraError {
    /// No adapter of the requested backend exists on this machine.
    #[error("no graphics adapter for backend {backend:?} ({detail}); {hint}")]
    NoAdapter {
        /// The backend that was asked for.
        backend: GraphicsBackend,
        /// What wgpu said.
        detail: String,
        /// How to get one.
        hint: &'static str,
    },
    /// The adapter refused to create a device.
    #[error("the graphics adapter {adapter} could not open a device: {0}", adapter = .1)]
    Device(String, String),
    /// The camera parameters cannot be rendered.
    #[error("invalid camera parameters: {0}")]
    Params(String),
    /// Reading the frame back failed.
    #[error("reading the rendered frame back failed: {0}")]
    Readback(String),
}

const COLOUR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The uniform block of the shader (`Frame` in scene.wgsl).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct FrameUniform {
    view_proj: [[f32; 4]; 4],
    cam_pos: [f32; 4],
    cam_right: [f32; 4],
    cam_up: [f32; 4],
    cam_fwd: [f32; 4],
    sun_dir: [f32; 4],
    sun_colour: [f32; 4],
    ambient: [f32; 4],
    gain: [f32; 4],
    haze: [f32; 4],
    seed: [f32; 4],
    bake: [f32; 4],
}

/// A headless renderer of one track's scene at one resolution.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    scene_pipeline: wgpu::RenderPipeline,
    sky_pipeline: wgpu::RenderPipeline,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    chunks: Vec<Chunk>,
    uniform: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    colour: wgpu::Texture,
    colour_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
    readback: wgpu::Buffer,
    padded_row: u32,
    params: CameraParams,
    seed_offset: [f32; 2],
    bake: [f32; 4],
    adapter: String,
}

fn backends_of(backend: GraphicsBackend) -> wgpu::Backends {
    match backend {
        GraphicsBackend::Auto => wgpu::Backends::VULKAN | wgpu::Backends::GL,
        GraphicsBackend::Vulkan => wgpu::Backends::VULKAN,
        GraphicsBackend::Gl => wgpu::Backends::GL,
        GraphicsBackend::Metal => wgpu::Backends::METAL,
        GraphicsBackend::Dx12 => wgpu::Backends::DX12,
    }
}

/// The order adapters are tried in, lowest first: hardware before software; on hardware
/// Vulkan before GL; in software Mesa's llvmpipe through GL before its lavapipe through Vulkan.
/// The software order matters because frames are bit-identical only within one backend: the
/// baselines and the networks' datasets were made with llvmpipe's GL frames (lavapipe's differ
/// in every frame of a lap, by up to 56 levels in a few dozen pixels), and lavapipe was also the
/// slower of the two where measured (5.4 to 5.7 ms a frame against 4.1 to 5.1 ms). So a machine
/// that has both, as many desktops do, renders what CI renders.
fn adapter_rank(
    device_type: wgpu::DeviceType,
    backend: wgpu::Backend,
    name: &str,
) -> (u8, u8, String) {
    let hardware = match device_type {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Other => 3,
        wgpu::DeviceType::Cpu => 4,
    };
    let preferred = if device_type == wgpu::DeviceType::Cpu {
        wgpu::Backend::Gl
    } else {
        wgpu::Backend::Vulkan
    };
    (hardware, u8::from(backend != preferred), name.to_string())
}

/// Picks an adapter deterministically, in [`adapter_rank`]'s order.
fn pick_adapter(backend: GraphicsBackend) -> Result<wgpu::Adapter, CameraError> {
    let backends = backends_of(backend);
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = backends;
    let instance = wgpu::Instance::new(desc);
    let adapters = pollster::block_on(instance.enumerate_adapters(backends));
    adapters
        .into_iter()
        .min_by_key(|a| {
            let info = a.get_info();
            adapter_rank(info.device_type, info.backend, &info.name)
        })
        .ok_or_else(|| CameraError::NoAdapter {
            backend,
            detail: format!("wgpu found none among {backends:?}"),
            hint: INSTALL_HINT,
        })
}

impl Renderer {
    /// Builds the scene of `track` and a device to render it with the camera of `params`.
    pub fn new(
        track: &Track,
        scene: &SceneParams,
        params: &CameraParams,
    ) -> Result<Renderer, CameraError> {
        if params.width == 0 || params.height == 0 || params.width > 4096 || params.height > 4096 {
            return Err(CameraError::Params(format!(
                "resolution {}x{} must be between 1x1 and 4096x4096",
                params.width, params.height
            )));
        }
        if !(params.fov_deg > 1.0 && params.fov_deg < 170.0) {
            return Err(CameraError::Params(format!(
                "fov_deg {} must be between 1 and 170",
                params.fov_deg
            )));
        }
        if !(params.near_m > 0.0 && params.far_m > params.near_m) {
            return Err(CameraError::Params("need 0 < near_m < far_m".into()));
        }
        let adapter = pick_adapter(params.backend)?;
        let info = adapter.get_info();
        let adapter_name = format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type);
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("rally camera"),
            required_features: wgpu::Features::empty(),
            required_limits:
                wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits()),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| CameraError::Device(e.to_string(), adapter_name.clone()))?;

        let mut mesh = build_scene(track, scene);
        let chunks = chunk(&mut mesh, CHUNK_M);
        let (vertices, indices) = upload_mesh(&device, &queue, &mesh);
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("scene.wgsl").into()),
        });
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame uniform"),
            size: std::mem::size_of::<FrameUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                fragment_texture(1),
                fragment_sampler(2),
                fragment_texture(3),
                fragment_sampler(4),
            ],
        });
        let noise_view = noise_texture(&device, &queue, scene.seed);
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("noise"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let attributes = wgpu::vertex_attr_array![
            0 => Float32x3, 1 => Float32, 2 => Float32x3, 3 => Float32x4, 4 => Float32x4
        ];
        // The normal's padding float sits between attributes 2 and 3.
        let attributes = [
            attributes[0],
            attributes[1],
            attributes[2],
            wgpu::VertexAttribute {
                offset: 32,
                ..attributes[3]
            },
            wgpu::VertexAttribute {
                offset: 48,
                ..attributes[4]
            },
        ];
        let vertex_layout = wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<Vertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &attributes,
        };
        let mut rng = msgs::SplitMix64::new(msgs::derive_seed(scene.seed, "camera.texture"));
        let seed_offset = [
            (rng.next_f64() * 1000.0) as f32,
            (rng.next_f64() * 1000.0) as f32,
        ];
        let region = BakeRegion::covering(
            ground_bounds(track),
            BAKE_MAX_SIDE.min(device.limits().max_texture_dimension_2d),
        );
        let bake_uniform = FrameUniform {
            view_proj: region.projection(),
            seed: [seed_offset[0], seed_offset[1], 0.0, 0.0],
            bake: region.uniform(),
            ..Zeroable::zeroed()
        };
        let ground_view = bake_ground(
            &BakeInputs {
                device: &device,
                queue: &queue,
                shader: &shader,
                vertex_layout: vertex_layout.clone(),
                noise: (&noise_view, &sampler),
                uniform: bytemuck::bytes_of(&bake_uniform),
            },
            &bake_scene(track, scene),
            &region,
        )
        .map_err(CameraError::Readback)?;
        // Trilinear: near ground magnified, far ground from the averaged mip levels.
        let ground_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("baked ground"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Nearest,
            ..Default::default()
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&noise_view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&sampler),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(&ground_view),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: wgpu::BindingResource::Sampler(&ground_sampler),
                },
            ],
        });
        let target = [Some(wgpu::ColorTargetState {
            format: COLOUR_FORMAT,
            blend: None,
            write_mask: wgpu::ColorWrites::ALL,
        })];
        let pipeline =
            |label, vs, fs, buffers: &[Option<wgpu::VertexBufferLayout>], depth_write| {
                device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some(label),
                    layout: Some(&pipeline_layout),
                    vertex: wgpu::VertexState {
                        module: &shader,
                        entry_point: Some(vs),
                        compilation_options: Default::default(),
                        buffers,
                    },
                    primitive: wgpu::PrimitiveState {
                        topology: wgpu::PrimitiveTopology::TriangleList,
                        // Every surface of the scene is wound counter-clockwise seen from the
                        // side its normal points to (scene.rs tests it), so the faces turned
                        // away are never seen where nothing is open; culling them cut a
                        // frame's instructions on llvmpipe by 12% (docs/camera/README.md).
                        cull_mode: Some(wgpu::Face::Back),
                        ..Default::default()
                    },
                    depth_stencil: Some(wgpu::DepthStencilState {
                        format: DEPTH_FORMAT,
                        depth_write_enabled: Some(depth_write),
                        depth_compare: Some(wgpu::CompareFunction::LessEqual),
                        stencil: Default::default(),
                        bias: Default::default(),
                    }),
                    multisample: Default::default(),
                    fragment: Some(wgpu::FragmentState {
                        module: &shader,
                        entry_point: Some(fs),
                        compilation_options: Default::default(),
                        targets: &target,
                    }),
                    multiview_mask: None,
                    cache: None,
                })
            };
        let scene_pipeline = pipeline(
            "scene",
            "vs_scene",
            "fs_scene",
            &[Some(vertex_layout)],
            true,
        );
        let sky_pipeline = pipeline("sky", "vs_sky", "fs_sky", &[], false);

        let size = wgpu::Extent3d {
            width: params.width,
            height: params.height,
            depth_or_array_layers: 1,
        };
        let texture = |label, format, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let colour = texture(
            "colour",
            COLOUR_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let depth = texture(
            "depth",
            DEPTH_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let padded_row = (params.width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: padded_row as u64 * params.height as u64,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Ok(Renderer {
            colour_view: colour.create_view(&Default::default()),
            depth_view: depth.create_view(&Default::default()),
            colour,
            device,
            queue,
            scene_pipeline,
            sky_pipeline,
            vertices,
            indices,
            chunks,
            uniform,
            bind_group,
            readback,
            padded_row,
            params: *params,
            seed_offset,
            bake: region.uniform(),
            adapter: adapter_name,
        })
    }

    /// The adapter in use: name, backend and device type.
    pub fn adapter(&self) -> &str {
        &self.adapter
    }

    /// The camera parameters this renderer was built for.
    pub fn params(&self) -> &CameraParams {
        &self.params
    }

    /// Renders the view of `camera` under `lighting`, stamped `stamp`.
    pub fn render(
        &mut self,
        camera: &CameraPose,
        lighting: &Lighting,
        stamp: SimTime,
    ) -> Result<CameraFrame, CameraError> {
        let uniform = self.uniform_of(camera, lighting);
        self.queue
            .write_buffer(&self.uniform, 0, bytemuck::bytes_of(&uniform));
        let mut encoder = self.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("frame"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &self.colour_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.depth_view,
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
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.set_pipeline(&self.scene_pipeline);
            pass.set_vertex_buffer(0, self.vertices.slice(..));
            pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
            for c in self
                .chunks
                .iter()
                .filter(|c| in_view(camera, &self.params, c))
            {
                pass.draw_indexed(c.first..c.first + c.count, 0, 0..1);
            }
            // The sky last, only where nothing was drawn (depth still at the far plane).
            pass.set_pipeline(&self.sky_pipeline);
            pass.draw(0..3, 0..1);
        }
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.colour,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row),
                    rows_per_image: Some(self.params.height),
                },
            },
            wgpu::Extent3d {
                width: self.params.width,
                height: self.params.height,
                depth_or_array_layers: 1,
            },
        );
        self.queue.submit([encoder.finish()]);
        let slice = self.readback.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| CameraError::Readback(e.to_string()))?;
        rx.recv()
            .map_err(|e| CameraError::Readback(e.to_string()))?
            .map_err(|e| CameraError::Readback(e.to_string()))?;
        let (w, h) = (self.params.width as usize, self.params.height as usize);
        let mut rgb = Vec::with_capacity(w * h * 3);
        {
            let data = slice
                .get_mapped_range()
                .map_err(|e| CameraError::Readback(e.to_string()))?;
            rgb.resize(w * h * 3, 0);
            for (row, out) in data
                .chunks(self.padded_row as usize)
                .zip(rgb.chunks_exact_mut(w * 3))
            {
                for (px, o) in row[..w * 4].chunks_exact(4).zip(out.chunks_exact_mut(3)) {
                    o.copy_from_slice(&px[..3]);
                }
            }
        }
        self.readback.unmap();
        Ok(CameraFrame {
            stamp,
            width: self.params.width,
            height: self.params.height,
            rgb,
        })
    }

    fn uniform_of(&self, camera: &CameraPose, lighting: &Lighting) -> FrameUniform {
        let p = &self.params;
        let tx = (p.fov_deg.to_radians() / 2.0).tan();
        let ty = tx * p.height as f64 / p.width as f64;
        let v4 = |v: [f64; 3], w: f64| [v[0] as f32, v[1] as f32, v[2] as f32, w as f32];
        let wb = lighting.white_balance;
        let e = lighting.exposure;
        let sky_tint = [0.85, 0.92, 1.1];
        FrameUniform {
            view_proj: camera.view_projection(p),
            cam_pos: v4(camera.position, 1.0),
            cam_right: v4(camera.right, tx),
            cam_up: v4(camera.up, ty),
            cam_fwd: v4(camera.forward, 0.0),
            sun_dir: v4(lighting.sun_direction(), lighting.sun_intensity),
            sun_colour: [1.0, 0.95, 0.85, 0.0],
            ambient: v4(
                [
                    lighting.ambient * sky_tint[0],
                    lighting.ambient * sky_tint[1],
                    lighting.ambient * sky_tint[2],
                ],
                lighting.haze_m.max(1.0),
            ),
            gain: v4([e * wb[0], e * wb[1], e * wb[2]], 0.0),
            haze: [0.62, 0.72, 0.85, 0.0],
            seed: [self.seed_offset[0], self.seed_offset[1], 0.0, 0.0],
            bake: self.bake,
        }
    }
}

/// Side of the tiled noise texture, texels.
const NOISE_SIZE: u32 = 256;

/// A tiled texture of seeded random lattice values, four independent channels.
fn noise_texture(device: &wgpu::Device, queue: &wgpu::Queue, seed: u64) -> wgpu::TextureView {
    let mut rng = msgs::SplitMix64::new(msgs::derive_seed(seed, "camera.noise_texture"));
    let texels: Vec<u8> = (0..NOISE_SIZE * NOISE_SIZE)
        .flat_map(|_| rng.next_u64().to_le_bytes()[..4].to_vec())
        .collect();
    let size = wgpu::Extent3d {
        width: NOISE_SIZE,
        height: NOISE_SIZE,
        depth_or_array_layers: 1,
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("noise"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: &texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        &texels,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(NOISE_SIZE * 4),
            rows_per_image: Some(NOISE_SIZE),
        },
        size,
    );
    texture.create_view(&Default::default())
}

/// Side of the square chunks the scene is cut into for culling, m.
const CHUNK_M: f32 = 8.0;

/// Whether any part of the chunk's bounding box can be in the camera's view: the box is tested
/// against the four side planes of the view pyramid and the image plane.
fn in_view(camera: &CameraPose, params: &CameraParams, c: &Chunk) -> bool {
    // A little wider than the true pyramid so that a box on the edge is never lost.
    let tx = (params.fov_deg.to_radians() / 2.0).tan() * 1.05;
    let ty = tx * params.height as f64 / params.width as f64;
    let (f, r, u) = (camera.forward, camera.right, camera.up);
    let comb = |a: f64, v: [f64; 3], b: f64, w: [f64; 3]| {
        [
            a * v[0] + b * w[0],
            a * v[1] + b * w[1],
            a * v[2] + b * w[2],
        ]
    };
    let planes = [
        f,
        comb(tx, f, -1.0, r),
        comb(tx, f, 1.0, r),
        comb(ty, f, -1.0, u),
        comb(ty, f, 1.0, u),
    ];
    planes.iter().all(|n| {
        // The box corner farthest along the plane's inward normal.
        let d: f64 = (0..3)
            .map(|k| {
                let corner = if n[k] >= 0.0 { c.max[k] } else { c.min[k] } as f64;
                n[k] * (corner - camera.position[k])
            })
            .sum();
        d >= 0.0
    })
}

fn upload_mesh(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    mesh: &Mesh,
) -> (wgpu::Buffer, wgpu::Buffer) {
    let buffer = |label, bytes: &[u8], usage| {
        let b = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: bytes.len() as u64,
            usage: usage | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        queue.write_buffer(&b, 0, bytes);
        b
    };
    (
        buffer(
            "vertices",
            bytemuck::cast_slice(&mesh.vertices),
            wgpu::BufferUsages::VERTEX,
        ),
        buffer(
            "indices",
            bytemuck::cast_slice(&mesh.indices),
            wgpu::BufferUsages::INDEX,
        ),
    )
}

/// A filterable 2-D texture the fragment shader reads, at `binding`.
fn fragment_texture(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: true },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// A filtering sampler of the fragment shader, at `binding`.
fn fragment_sampler(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
        count: None,
    }
}

#[cfg(test)]
mod tests {
    use super::adapter_rank;
    use wgpu::{Backend, DeviceType};

    fn first(candidates: &[(DeviceType, Backend, &str)]) -> (DeviceType, Backend) {
        let best = candidates
            .iter()
            .min_by_key(|(d, b, n)| adapter_rank(*d, *b, n))
            .unwrap();
        (best.0, best.1)
    }

    #[test]
    fn software_rendering_prefers_llvmpipe_through_gl() {
        let both = [
            (DeviceType::Cpu, Backend::Vulkan, "llvmpipe"),
            (DeviceType::Cpu, Backend::Gl, "llvmpipe"),
        ];
        assert_eq!(first(&both), (DeviceType::Cpu, Backend::Gl));
    }

    #[test]
    fn hardware_comes_first_and_prefers_vulkan() {
        let all = [
            (DeviceType::Cpu, Backend::Gl, "llvmpipe"),
            (DeviceType::Cpu, Backend::Vulkan, "llvmpipe"),
            (DeviceType::IntegratedGpu, Backend::Gl, "gpu"),
            (DeviceType::IntegratedGpu, Backend::Vulkan, "gpu"),
        ];
        assert_eq!(first(&all), (DeviceType::IntegratedGpu, Backend::Vulkan));
        let discrete = [
            (DeviceType::IntegratedGpu, Backend::Vulkan, "a"),
            (DeviceType::DiscreteGpu, Backend::Gl, "b"),
        ];
        assert_eq!(first(&discrete), (DeviceType::DiscreteGpu, Backend::Gl));
    }
}
