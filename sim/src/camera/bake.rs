//! The ground's albedo baked into a mipmapped texture when the scene is built.
//!
//! The dirt, its tyre marks and loose edges, the verge and the grass never change during a run,
//! yet shading them procedurally took a dozen noise reads and a few transcendental functions per
//! pixel, most of a frame's time on a software rasteriser. They are drawn once, top down, into a
//! world-aligned texture with the same shader functions (`fs_bake` in scene.wgsl), and the
//! frame's shader reads that texture (trilinear, one read) plus one fine grain read. Mip levels
//! are box-filtered on the CPU, in linear light, so distant ground averages instead of aliasing.

use super::mesh::Mesh;

/// Texel size of the baked ground, m: fine enough for the 3 cm grain of the tyre marks' edges
/// seen from 0.35 m above the ground.
pub const BAKE_TEXEL_M: f64 = 0.04;
/// Largest side of the baked texture, texels; on larger tracks the texels grow instead (the
/// fine grain read in the frame's shader keeps the near field textured).
pub const BAKE_MAX_SIDE: u32 = 4096;

/// Where the baked texture lies in the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BakeRegion {
    /// World x of the texture's left edge, m.
    pub x0: f64,
    /// World y of the texture's top edge (its largest y), m.
    pub y1: f64,
    /// Width and height, m.
    pub size_m: [f64; 2],
    /// Width and height, texels.
    pub texels: [u32; 2],
}

impl BakeRegion {
    /// The region covering `bounds` ([x0, y0, x1, y1], m) at [`BAKE_TEXEL_M`], or coarser where
    /// a side would exceed `max_side` texels.
    pub fn covering(bounds: [f64; 4], max_side: u32) -> BakeRegion {
        let w = (bounds[2] - bounds[0]).max(BAKE_TEXEL_M);
        let h = (bounds[3] - bounds[1]).max(BAKE_TEXEL_M);
        let texel = BAKE_TEXEL_M.max(w.max(h) / max_side as f64);
        let texels = [
            ((w / texel).ceil() as u32).clamp(1, max_side),
            ((h / texel).ceil() as u32).clamp(1, max_side),
        ];
        BakeRegion {
            x0: bounds[0],
            y1: bounds[3],
            size_m: [texels[0] as f64 * texel, texels[1] as f64 * texel],
            texels,
        }
    }

    /// The orthographic view-projection (column-major, as the shader's `view_proj`) that maps
    /// the region onto the whole render target, top of the texture at its largest y.
    pub fn projection(&self) -> [[f32; 4]; 4] {
        let sx = 2.0 / self.size_m[0];
        let sy = 2.0 / self.size_m[1];
        let x0 = self.x0;
        let y0 = self.y1 - self.size_m[1];
        [
            [sx as f32, 0.0, 0.0, 0.0],
            [0.0, sy as f32, 0.0, 0.0],
            // Depth is unused: the bake draws the ground grid, then the track over it.
            [0.0, 0.0, 0.0, 0.0],
            [(-1.0 - x0 * sx) as f32, (-1.0 - y0 * sy) as f32, 0.5, 1.0],
        ]
    }

    /// The shader's `bake` uniform: x0, y1 and the reciprocal width and height, so that
    /// uv = ((x - x0) / width, (y1 - y) / height).
    pub fn uniform(&self) -> [f32; 4] {
        [
            self.x0 as f32,
            self.y1 as f32,
            (1.0 / self.size_m[0]) as f32,
            (1.0 / self.size_m[1]) as f32,
        ]
    }

    /// Number of mip levels down to 1x1.
    pub fn mip_levels(&self) -> u32 {
        32 - self.texels[0].max(self.texels[1]).leading_zeros()
    }
}

/// The sRGB-encoded byte of each linear value in 0..=4095 (`value / 4095`), for encoding
/// filtered mip texels without a `powf` each.
fn srgb_encode_table() -> Vec<u8> {
    (0..4096)
        .map(|i| {
            let l = i as f64 / 4095.0;
            let s = if l <= 0.003_130_8 {
                12.92 * l
            } else {
                1.055 * l.powf(1.0 / 2.4) - 0.055
            };
            (s * 255.0).round().clamp(0.0, 255.0) as u8
        })
        .collect()
}

/// Linear value of each sRGB byte.
fn srgb_decode_table() -> [f32; 256] {
    let mut t = [0.0f32; 256];
    for (i, v) in t.iter_mut().enumerate() {
        let s = i as f64 / 255.0;
        *v = if s <= 0.040_45 {
            s / 12.92
        } else {
            ((s + 0.055) / 1.055).powf(2.4)
        } as f32;
    }
    t
}

/// The next mip level of an sRGB RGBA8 image of `w` x `h` texels: each texel the mean, in
/// linear light, of the (up to) 2 x 2 texels it covers. Returns the level and its size.
pub fn downsample(level: &[u8], w: u32, h: u32) -> (Vec<u8>, u32, u32) {
    let decode = srgb_decode_table();
    let encode = srgb_encode_table();
    let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
    let mut out = vec![0u8; (nw * nh * 4) as usize];
    for y in 0..nh {
        for x in 0..nw {
            let mut sum = [0.0f32; 3];
            let mut n = 0.0f32;
            for yy in (2 * y).min(h - 1)..=(2 * y + 1).min(h - 1) {
                for xx in (2 * x).min(w - 1)..=(2 * x + 1).min(w - 1) {
                    let i = ((yy * w + xx) * 4) as usize;
                    for c in 0..3 {
                        sum[c] += decode[level[i + c] as usize];
                    }
                    n += 1.0;
                }
            }
            let o = ((y * nw + x) * 4) as usize;
            for c in 0..3 {
                out[o + c] = encode[((sum[c] / n) * 4095.0).round() as usize];
            }
            out[o + 3] = 255;
        }
    }
    (out, nw, nh)
}

/// What the bake needs from the renderer being built.
pub struct BakeInputs<'a> {
    /// The renderer's device and queue.
    pub device: &'a wgpu::Device,
    /// The queue of `device`.
    pub queue: &'a wgpu::Queue,
    /// The scene shader (scene.wgsl), with `vs_scene` and `fs_bake`.
    pub shader: &'a wgpu::ShaderModule,
    /// The scene's vertex buffer layout.
    pub vertex_layout: wgpu::VertexBufferLayout<'a>,
    /// The tiled noise texture and its sampler.
    pub noise: (&'a wgpu::TextureView, &'a wgpu::Sampler),
    /// The frame uniform's bytes for the bake: the region's projection and the seed offset.
    pub uniform: &'a [u8],
}

/// Renders `mesh` (ground grid, then track surface) into a texture of `region` and fills its mip
/// chain; returns the texture's view, or why reading the bake back failed.
pub fn bake_ground(
    inputs: &BakeInputs,
    mesh: &Mesh,
    region: &BakeRegion,
) -> Result<wgpu::TextureView, String> {
    use wgpu::util::DeviceExt;
    let BakeInputs { device, queue, .. } = *inputs;
    let format = wgpu::TextureFormat::Rgba8UnormSrgb;
    let [w, h] = region.texels;
    let levels = region.mip_levels();
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("baked ground"),
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        mip_level_count: levels,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC
            | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("bake uniform"),
        contents: inputs.uniform,
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("bake vertices"),
        contents: bytemuck::cast_slice(&mesh.vertices),
        usage: wgpu::BufferUsages::VERTEX,
    });
    let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("bake indices"),
        contents: bytemuck::cast_slice(&mesh.indices),
        usage: wgpu::BufferUsages::INDEX,
    });
    // The bake reads only the uniform and the noise: its layout is derived from the shader.
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("bake"),
        layout: None,
        vertex: wgpu::VertexState {
            module: inputs.shader,
            entry_point: Some("vs_scene"),
            compilation_options: Default::default(),
            buffers: &[Some(inputs.vertex_layout.clone())],
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: None,
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: inputs.shader,
            entry_point: Some("fs_bake"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("bake"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: uniform.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(inputs.noise.0),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: wgpu::BindingResource::Sampler(inputs.noise.1),
            },
        ],
    });
    let level0 = texture.create_view(&wgpu::TextureViewDescriptor {
        base_mip_level: 0,
        mip_level_count: Some(1),
        ..Default::default()
    });
    let padded_row =
        (w * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("bake readback"),
        size: padded_row as u64 * h as u64,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("bake"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &level0,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.set_vertex_buffer(0, vertices.slice(..));
        pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..mesh.indices.len() as u32, 0, 0..1);
    }
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture: &texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &readback,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded_row),
                rows_per_image: Some(h),
            },
        },
        wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
    );
    queue.submit([encoder.finish()]);
    let slice = readback.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| format!("baking the ground: {e}"))?;
    rx.recv()
        .map_err(|e| format!("baking the ground: {e}"))?
        .map_err(|e| format!("baking the ground: {e}"))?;
    let mut level = Vec::with_capacity((w * h * 4) as usize);
    {
        let data = slice
            .get_mapped_range()
            .map_err(|e| format!("baking the ground: {e}"))?;
        for row in data.chunks(padded_row as usize).take(h as usize) {
            level.extend_from_slice(&row[..(w * 4) as usize]);
        }
    }
    readback.unmap();
    let (mut lw, mut lh) = (w, h);
    for mip in 1..levels {
        let (next, nw, nh) = downsample(&level, lw, lh);
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: mip,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            &next,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(nw * 4),
                rows_per_image: Some(nh),
            },
            wgpu::Extent3d {
                width: nw,
                height: nh,
                depth_or_array_layers: 1,
            },
        );
        (level, lw, lh) = (next, nw, nh);
    }
    Ok(texture.create_view(&Default::default()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn region_covers_the_bounds_and_caps_its_side() {
        let r = BakeRegion::covering([-10.0, -5.0, 30.0, 15.0], 4096);
        assert_eq!(r.texels, [1000, 500]);
        assert!(r.size_m[0] >= 40.0 && r.size_m[1] >= 20.0);
        let big = BakeRegion::covering([0.0, 0.0, 1000.0, 10.0], 4096);
        assert_eq!(big.texels[0], 4096);
        assert!(big.size_m[0] >= 1000.0);
        assert_eq!(
            BakeRegion::covering([0.0, 0.0, 1.0, 1.0], 4096).mip_levels(),
            5
        );
    }

    #[test]
    fn projection_maps_the_corners_to_the_target_corners() {
        let r = BakeRegion::covering([-10.0, -5.0, 30.0, 15.0], 4096);
        let m = r.projection();
        let at = |x: f64, y: f64| {
            let (x, y) = (x as f32, y as f32);
            [
                m[0][0] * x + m[1][0] * y + m[3][0],
                m[0][1] * x + m[1][1] * y + m[3][1],
            ]
        };
        let bl = at(r.x0, r.y1 - r.size_m[1]);
        let tr = at(r.x0 + r.size_m[0], r.y1);
        assert!((bl[0] + 1.0).abs() < 1e-5 && (bl[1] + 1.0).abs() < 1e-5);
        assert!((tr[0] - 1.0).abs() < 1e-5 && (tr[1] - 1.0).abs() < 1e-5);
    }

    #[test]
    fn downsampling_averages_in_linear_light() {
        // Black and white average to linear 0.5, sRGB byte 188, not 128.
        let level = [0, 0, 0, 255, 255, 255, 255, 255];
        let (out, w, h) = downsample(&level, 2, 1);
        assert_eq!((w, h), (1, 1));
        assert_eq!(&out[..3], &[188, 188, 188]);
        // A flat image stays flat, odd sizes included.
        let flat = vec![90u8; 3 * 3 * 4];
        let (out, w, h) = downsample(&flat, 3, 3);
        assert_eq!((w, h), (1, 1));
        assert_eq!(&out[..3], &[90, 90, 90]);
    }
}
