//! The clipmap on the GPU: each level's samples in a layer of two
//! rgba32float texture arrays (written only where [`Clipmap::apply`] says
//! something changed), the global grid in two textures, one static grid of
//! 257² vertices (indices only: the shader finds its sample from the vertex
//! index) drawn once per kept level, and a latitude–longitude sphere; both
//! in blocks, of which only those that may be in the view are drawn.

use super::blocks::{Frustum, Sphere, BLOCK, BLOCKS, GLOBAL_BLOCK, GLOBAL_BLOCKS};
use super::{Clipmap, PlaneFrame, Rect, Samples, GLOBAL_H, GLOBAL_W, HALF, SIZE};
use crate::camera::PlacedCamera;
use crate::raster::GpuTerrainFrame;
use crate::raymarch::{Lighting, Shading};
use aresky_frame::gpu::layout::{uniform_bytes, Mat4f, ShaderType, Vec4f, Vec4i};
use aresky_frame::wgpu;
use aresky_frame::wgpu::util::DeviceExt;
use glam::{DMat4, DVec3, DVec4, Vec2, Vec3};
use std::ops::Range;

/// The terrain shader: the lattice's sizes (`SIZE`, `HALF`, `RATIO`, PI)
/// from their Rust definitions, then `clipmap.wgsl`.
fn clipmap_wgsl() -> String {
    aresky_frame::gpu::prelude::Prelude::new()
        .i32("SIZE", SIZE as i32)
        .i32("HALF", HALF as i32)
        .i32("RATIO", super::RATIO as i32)
        .f32("PI", std::f64::consts::PI)
        .then(include_str!("clipmap.wgsl"))
}
/// Levels' ring meshes leave out the cells this close to their centre,
/// which the finer level always covers (its window is ±32 of these cells
/// around a centre at most 2 cells away).
const HOLE: i64 = 28;

/// The clipmap's textures, meshes and pipelines on one device.
pub struct GpuClipmap {
    level_pipeline: wgpu::RenderPipeline,
    global_pipeline: wgpu::RenderPipeline,
    uniform: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    level_a: wgpu::Texture,
    level_b: wgpu::Texture,
    global_a: wgpu::Texture,
    global_b: wgpu::Texture,
    level_indices: wgpu::Buffer,
    /// Index ranges of each block of the ring (all but the hole; row-major
    /// by block) and of the hole.
    blocks: Vec<Range<u32>>,
    hole: Range<u32>,
    global_indices: wgpu::Buffer,
    global_blocks: Vec<Range<u32>>,
    /// Draw only the blocks the camera may see (on by default).
    pub cull: bool,
}

fn texture(
    device: &wgpu::Device,
    (w, h, layers): (usize, usize, usize),
    label: &str,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: w as u32,
            height: h as u32,
            depth_or_array_layers: layers as u32,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba32Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    })
}

/// Writes the `w × h` block at (x, y) of the row-major `stride`-wide grid
/// `data` into layer `layer` of `texture` at the same place.
#[allow(clippy::too_many_arguments)]
fn write_block(
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    layer: usize,
    data: &[[f32; 4]],
    stride: usize,
    (x, y): (usize, usize),
    (w, h): (usize, usize),
) {
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d {
                x: x as u32,
                y: y as u32,
                z: layer as u32,
            },
            aspect: wgpu::TextureAspect::All,
        },
        bytemuck::cast_slice(data),
        wgpu::TexelCopyBufferLayout {
            offset: ((y * stride + x) * 16) as u64,
            bytes_per_row: Some((stride * 16) as u32),
            rows_per_image: None,
        },
        wgpu::Extent3d {
            width: w as u32,
            height: h as u32,
            depth_or_array_layers: 1,
        },
    );
}

/// The toroidal slot spans (start, length) that lattice range `r` covers.
fn spans(r: [i64; 2]) -> Vec<(usize, usize)> {
    let len = (r[1] - r[0] + 1) as usize;
    let start = super::slot(r[0]);
    if start + len <= SIZE {
        vec![(start, len)]
    } else {
        vec![(start, SIZE - start), (0, len - (SIZE - start))]
    }
}

/// Appends the indices of the cells (i, j) in `cells` of a grid `n`
/// vertices wide that `keep` says; returns their range.
fn grid_indices(
    out: &mut Vec<u32>,
    n: usize,
    (ci, cj): (Range<usize>, Range<usize>),
    keep: impl Fn(usize, usize) -> bool,
) -> Range<u32> {
    let start = out.len() as u32;
    for j in cj {
        for i in ci.clone() {
            if keep(i, j) {
                let a = (j * n + i) as u32;
                let b = a + n as u32;
                out.extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
            }
        }
    }
    start..out.len() as u32
}

/// The ranges of `blocks` that `visible` says, adjacent ones merged.
fn visible_ranges(blocks: &[Range<u32>], visible: impl Fn(usize) -> bool) -> Vec<Range<u32>> {
    let mut out: Vec<Range<u32>> = Vec::new();
    for (b, r) in blocks.iter().enumerate() {
        if r.is_empty() || !visible(b) {
            continue;
        }
        match out.last_mut() {
            Some(last) if last.end == r.start => last.end = r.end,
            _ => out.push(r.clone()),
        }
    }
    out
}

impl GpuClipmap {
    /// Everything for `map`, uploaded whole.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, map: &Clipmap) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("clipmap"),
            source: wgpu::ShaderSource::Wgsl(clipmap_wgsl().into()),
        });
        let layers = map.levels.len();
        let level_a = texture(device, (SIZE, SIZE, layers), "clipmap heights, albedo");
        let level_b = texture(device, (SIZE, SIZE, layers), "clipmap normals, lit");
        let global_a = texture(device, (GLOBAL_W, GLOBAL_H, 1), "global heights, albedo");
        let global_b = texture(device, (GLOBAL_W, GLOBAL_H, 1), "global normals, lit");
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("clipmap frame"),
            size: FrameUniform::min_size().get(),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let tex_entry = |binding, dim| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension: dim,
                multisampled: false,
            },
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("clipmap"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                tex_entry(1, wgpu::TextureViewDimension::D2Array),
                tex_entry(2, wgpu::TextureViewDimension::D2Array),
                tex_entry(3, wgpu::TextureViewDimension::D2),
                tex_entry(4, wgpu::TextureViewDimension::D2),
            ],
        });
        let array_view = |t: &wgpu::Texture| {
            t.create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(wgpu::TextureViewDimension::D2Array),
                ..Default::default()
            })
        };
        let views = [
            array_view(&level_a),
            array_view(&level_b),
            global_a.create_view(&Default::default()),
            global_b.create_view(&Default::default()),
        ];
        let mut entries = vec![wgpu::BindGroupEntry {
            binding: 0,
            resource: uniform.as_entire_binding(),
        }];
        for (i, v) in views.iter().enumerate() {
            entries.push(wgpu::BindGroupEntry {
                binding: i as u32 + 1,
                resource: wgpu::BindingResource::TextureView(v),
            });
        }
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("clipmap"),
            layout: &layout,
            entries: &entries,
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("clipmap"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = |vs: &str, fs: &str| {
            let rgba = wgpu::TextureFormat::Rgba32Float;
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(vs),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some(vs),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: wgpu::PrimitiveState {
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: wgpu::TextureFormat::Depth32Float,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::Greater),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some(fs),
                    compilation_options: Default::default(),
                    targets: &[Some(rgba.into()), Some(rgba.into())],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let n = SIZE;
        let in_hole = |i: usize| {
            let (a, b) = (i as i64 - HALF, i as i64 + 1 - HALF);
            a >= -HOLE && b <= HOLE
        };
        let mut indices = Vec::new();
        let blocks = (0..BLOCKS * BLOCKS)
            .map(|b| {
                let (bi, bj) = (b % BLOCKS * BLOCK, b / BLOCKS * BLOCK);
                let cells = (bi..bi + BLOCK, bj..bj + BLOCK);
                grid_indices(&mut indices, n, cells, |i, j| !(in_hole(i) && in_hole(j)))
            })
            .collect();
        let hole = grid_indices(&mut indices, n, (0..n - 1, 0..n - 1), |i, j| {
            in_hole(i) && in_hole(j)
        });
        let index_buffer = |label, data: &[u32]| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(data),
                usage: wgpu::BufferUsages::INDEX,
            })
        };
        let mut global = Vec::new();
        let (bw, bh) = GLOBAL_BLOCK;
        let global_blocks = (0..GLOBAL_BLOCKS * GLOBAL_BLOCKS)
            .map(|b| {
                let (i0, j0) = (b % GLOBAL_BLOCKS * bw, b / GLOBAL_BLOCKS * bh);
                let cells = (i0..i0 + bw, j0..(j0 + bh).min(GLOBAL_H - 1));
                grid_indices(&mut global, GLOBAL_W + 1, cells, |_, _| true)
            })
            .collect();
        let gpu = GpuClipmap {
            level_pipeline: pipeline("vs_level", "fs_level"),
            global_pipeline: pipeline("vs_global", "fs_global"),
            uniform,
            bind_group,
            level_a,
            level_b,
            global_a,
            global_b,
            level_indices: index_buffer("clipmap level indices", &indices),
            blocks,
            hole,
            global_indices: index_buffer("clipmap global indices", &global),
            global_blocks,
            cull: true,
        };
        gpu.upload_all(queue, map);
        gpu
    }

    /// Uploads every kept level and the global grid.
    pub fn upload_all(&self, queue: &wgpu::Queue, map: &Clipmap) {
        for (k, level) in map.levels.iter().enumerate() {
            self.upload_level(queue, k, level, (true, true));
        }
        self.upload_global(queue, &map.global);
    }

    fn upload_level(&self, queue: &wgpu::Queue, k: usize, level: &Samples, (a, b): (bool, bool)) {
        if level.a.is_empty() {
            return;
        }
        let whole = ((0, 0), (SIZE, SIZE));
        if a {
            write_block(queue, &self.level_a, k, &level.a, SIZE, whole.0, whole.1);
        }
        if b {
            write_block(queue, &self.level_b, k, &level.b, SIZE, whole.0, whole.1);
        }
    }

    fn upload_global(&self, queue: &wgpu::Queue, global: &Samples) {
        let whole = ((0, 0), (GLOBAL_W, GLOBAL_H));
        write_block(
            queue,
            &self.global_a,
            0,
            &global.a,
            GLOBAL_W,
            whole.0,
            whole.1,
        );
        write_block(
            queue,
            &self.global_b,
            0,
            &global.b,
            GLOBAL_W,
            whole.0,
            whole.1,
        );
    }

    /// Uploads the rectangles [`Clipmap::apply`] returned (toroidal: a
    /// rectangle that wraps is written in up to four blocks).
    pub fn upload_changes(&self, queue: &wgpu::Queue, map: &Clipmap, changed: &[Vec<Rect>]) {
        for (k, rects) in changed.iter().enumerate() {
            let level = &map.levels[k];
            for r in rects {
                for (x, w) in spans(r.x) {
                    for (y, h) in spans(r.y) {
                        write_block(queue, &self.level_a, k, &level.a, SIZE, (x, y), (w, h));
                        write_block(queue, &self.level_b, k, &level.b, SIZE, (x, y), (w, h));
                    }
                }
            }
        }
    }

    /// Uploads the lit fractions (normals and lit) of everything, after
    /// [`Clipmap::apply_relight`].
    pub fn upload_lit(&self, queue: &wgpu::Queue, map: &Clipmap) {
        for (k, level) in map.levels.iter().enumerate() {
            self.upload_level(queue, k, level, (false, true));
        }
        write_block(
            queue,
            &self.global_b,
            0,
            &map.global.b,
            GLOBAL_W,
            (0, 0),
            (GLOBAL_W, GLOBAL_H),
        );
    }

    /// Records the terrain of `map` as `camera` sees it under `lighting`
    /// into `targets` (cleared first). One frame at a time: the camera is
    /// written to the uniform through `queue`.
    pub fn encode(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        map: &Clipmap,
        camera: &PlacedCamera,
        lighting: &Lighting,
        targets: &GpuTerrainFrame,
    ) {
        let uniform = FrameUniform::new(map, camera, lighting);
        queue.write_buffer(&self.uniform, 0, &uniform_bytes(&uniform));
        let views = [
            targets.color.create_view(&Default::default()),
            targets.normals.create_view(&Default::default()),
            targets.depth.create_view(&Default::default()),
        ];
        let clear = wgpu::Operations {
            load: wgpu::LoadOp::Clear(wgpu::Color {
                r: 0.0,
                g: 0.0,
                b: 0.0,
                a: f64::INFINITY,
            }),
            store: wgpu::StoreOp::Store,
        };
        let attachment = |view| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: clear,
            })
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("clipmap terrain"),
            color_attachments: &[attachment(&views[0]), attachment(&views[1])],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &views[2],
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(0.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_pipeline(&self.level_pipeline);
        pass.set_index_buffer(self.level_indices.slice(..), wgpu::IndexFormat::Uint32);
        let frustum = Frustum::new(camera);
        let sees = |s: &[Sphere], b: usize| !self.cull || s.get(b).is_none_or(|s| frustum.sees(s));
        let kept: Vec<usize> = (0..map.layout.centres.len())
            .filter(|&k| map.layout.centres[k].is_some())
            .collect();
        for (n, &k) in kept.iter().enumerate() {
            let spheres = &map.spheres[k];
            let k = k as u32;
            for r in visible_ranges(&self.blocks, |b| sees(spheres, b)) {
                pass.draw_indexed(r, 0, k..k + 1);
            }
            if n == 0 {
                // The hole lies inside the four central blocks.
                let c = BLOCKS / 2;
                let central = [(c - 1, c - 1), (c, c - 1), (c - 1, c), (c, c)];
                if central.iter().any(|&(i, j)| sees(spheres, j * BLOCKS + i)) {
                    pass.draw_indexed(self.hole.clone(), 0, k..k + 1);
                }
            }
        }
        pass.set_pipeline(&self.global_pipeline);
        pass.set_index_buffer(self.global_indices.slice(..), wgpu::IndexFormat::Uint32);
        for r in visible_ranges(&self.global_blocks, |b| sees(&map.global_spheres, b)) {
            pass.draw_indexed(r, 0, 0..1);
        }
    }
}

/// The shader's `Level`.
#[derive(Debug, Clone, Copy, Default, ShaderType)]
pub struct LevelUniform {
    /// Lattice centre (x, y); kept (1/0); the next finer level kept (1/0).
    pub centre: Vec4i,
    /// The centre's plane point x, y (m), spacing (m), |R up + x e + y n| (m).
    pub plane: Vec4f,
    /// Unit direction of the centre.
    pub centre_dir: Vec4f,
    /// The centre's datum point − the eye (m).
    pub centre_from_eye: Vec4f,
}

/// The shader's `Frame`.
#[derive(Debug, Clone, Copy, ShaderType)]
pub struct FrameUniform {
    pub view_projection: Mat4f,
    /// The plane's axes; `east[3]`: the datum radius (m).
    pub east: Vec4f,
    pub north: Vec4f,
    pub up: Vec4f,
    /// The eye, planet frame (m).
    pub eye: Vec4f,
    /// Unit direction to the sun; `[3]`: 1 for albedo shading.
    pub sun: Vec4f,
    /// W m⁻² nm⁻¹ per channel.
    pub sun_irradiance: Vec4f,
    /// Level count, coarsest kept level (−1: none).
    pub counts: Vec4i,
    pub levels: [LevelUniform; super::MAX_LEVELS],
}

fn v4(v: DVec3, w: f64) -> Vec4f {
    Vec4f([v.x as f32, v.y as f32, v.z as f32, w as f32])
}

impl FrameUniform {
    /// The uniform for drawing `map` as `camera` sees it under `lighting`.
    pub fn new(map: &Clipmap, camera: &PlacedCamera, lighting: &Lighting) -> Self {
        let mut rotation = camera.frame.view;
        rotation.w_axis = DVec4::new(0.0, 0.0, 0.0, 1.0);
        let vp: DMat4 = camera.frame.projection * rotation;
        let f: &PlaneFrame = &map.layout.frame;
        let albedo = f64::from(u8::from(lighting.shading == Shading::Albedo));
        let centres = &map.layout.centres;
        let coarsest = centres.iter().rposition(|c| c.is_some());
        let mut levels = [LevelUniform::default(); super::MAX_LEVELS];
        for (k, lv) in levels.iter_mut().enumerate() {
            let Some(c) = centres.get(k).copied().flatten() else {
                continue;
            };
            let finer = k > 0 && centres[k - 1].is_some();
            let s = super::spacing_m(k);
            let (x, y) = (c[0] as f64 * s, c[1] as f64 * s);
            let q = f.up * f.radius_m + f.east * x + f.north * y;
            let dir = q.normalize();
            *lv = LevelUniform {
                centre: Vec4i([c[0] as i32, c[1] as i32, 1, i32::from(finer)]),
                plane: Vec4f([x as f32, y as f32, s as f32, q.length() as f32]),
                centre_dir: v4(dir, 0.0),
                // In f64: the centre and the eye are millions of metres
                // from the planet's centre, and metres from each other.
                centre_from_eye: v4(dir * f.radius_m - camera.eye, 0.0),
            };
        }
        FrameUniform {
            view_projection: Mat4f(vp.as_mat4().to_cols_array_2d()),
            east: v4(f.east, f.radius_m),
            north: v4(f.north, 0.0),
            up: v4(f.up, 0.0),
            eye: v4(camera.eye, 0.0),
            sun: v4(lighting.sun.normalize(), albedo),
            sun_irradiance: v4(lighting.sun_irradiance, 0.0),
            counts: Vec4i([
                centres.len() as i32,
                coarsest.map_or(-1, |k| k as i32),
                0,
                0,
            ]),
            levels,
        }
    }
}

/// p − C (m) for the point `cells` lattice steps from level `lv`'s centre C
/// at height `h` (m), in f32 as the shader's `level_offset` computes it:
/// p = (R + h) q / |q| with q = R up + x e + y n, rewritten so that no term
/// cancels. With L = |q|, Lc = |q_c| and κ = L² − Lc² = dx (2 xc + dx) +
/// dy (2 yc + dy):
/// p − C = (Lc h / L − R κ / (L (L + Lc))) u_c + (R + h) / L (dx e + dy n).
pub fn level_offset(frame: &FrameUniform, lv: &LevelUniform, cells: Vec2, h: f32) -> Vec3 {
    let r = frame.east[3];
    let d = cells * lv.plane[2];
    let (xc, yc) = (lv.plane[0], lv.plane[1]);
    let (x, y) = (xc + d.x, yc + d.y);
    let l = (r * r + x * x + y * y).sqrt();
    let lc = lv.plane[3];
    let kappa = d.x * (2.0 * xc + d.x) + d.y * (2.0 * yc + d.y);
    let radial = lc * h / l - r * kappa / (l * (l + lc));
    let e = Vec3::from_slice(&frame.east[..3]);
    let n = Vec3::from_slice(&frame.north[..3]);
    radial * Vec3::from_slice(&lv.centre_dir[..3]) + ((r + h) / l) * (d.x * e + d.y * n)
}

/// Draws `map` as `camera` sees it under `lighting` (one-off: builds the
/// pipelines, uploads the clipmap, submits).
pub fn render_gpu(
    ctx: &aresky_frame::GpuContext,
    map: &Clipmap,
    camera: &PlacedCamera,
    lighting: &Lighting,
) -> GpuTerrainFrame {
    let gpu = GpuClipmap::new(&ctx.device, &ctx.queue, map);
    let targets = GpuTerrainFrame::new(&ctx.device, camera.width as u32, camera.height as u32);
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    gpu.encode(&ctx.queue, &mut encoder, map, camera, lighting, &targets);
    ctx.queue.submit([encoder.finish()]);
    targets
}

/// One frame's terrain: the clipmap on the GPU, its CPU copy (the layout
/// on screen) and the light.
#[derive(Clone, Copy)]
pub struct TerrainDraw<'a> {
    pub gpu: &'a GpuClipmap,
    pub map: &'a Clipmap,
    pub lighting: &'a Lighting,
}

impl TerrainDraw<'_> {
    /// [`GpuClipmap::encode`] of this terrain.
    pub fn encode(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        camera: &PlacedCamera,
        targets: &GpuTerrainFrame,
    ) {
        self.gpu
            .encode(queue, encoder, self.map, camera, self.lighting, targets);
    }
}

#[cfg(test)]
mod layout_tests {
    use super::*;
    use aresky_frame::gpu::reflect::check_layout;
    use aresky_frame::layout_of;

    /// The terrain's uniforms have the shader's layout (naga's reflection).
    #[test]
    fn clipmap_uniforms_match_the_shader() {
        let level = layout_of!(LevelUniform {
            centre,
            plane,
            centre_dir,
            centre_from_eye
        });
        let wgsl = clipmap_wgsl();
        check_layout(&level, &wgsl, "Level");
        let frame = layout_of!(FrameUniform {
            view_projection,
            east,
            north,
            up,
            eye,
            sun,
            sun_irradiance,
            counts,
            levels,
        });
        check_layout(&frame, &wgsl, "Frame");
    }
}
