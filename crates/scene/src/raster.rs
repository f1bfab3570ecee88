//! The GPU planet renderer: the same heightfield as the CPU ray marcher,
//! triangulated (every second sample of each clipmap level, rings of
//! levels overlapping by one cell, then the global grid) with per-vertex
//! normals, albedo, Lambert light and terrain shadows from the same
//! [`SunShadows`], rasterised by wgpu into colour, normal and reversed-Z
//! depth targets that the atmosphere pass reads directly.
//! Positions are relative to the mesh's origin, a point near the camera
//! when the mesh is built; each frame adds origin − eye (computed in f64) in
//! the vertex shader, so f32 keeps centimetres near the camera and the mesh
//! is not rebuilt while the camera moves (`aresky view`).

use crate::camera::PlacedCamera;
use crate::heightfield::Heightfield;
use crate::raymarch::{Lighting, RenderedFrame, Shading};
use crate::shadows::SunShadows;
use crate::terrain::ProceduralTerrain;
use aresky_frame::wgpu;
use aresky_frame::wgpu::util::DeviceExt;
use aresky_frame::GpuContext;
use glam::{DMat4, DVec3, DVec4};
use rayon::prelude::*;
use std::f64::consts::PI;

/// Vertex: position relative to the mesh origin (m), normal, colour
/// (radiance or albedo).
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub struct TerrainVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub color: [f32; 3],
}

/// A triangle mesh of the terrain around a camera.
pub struct TerrainMesh {
    /// Positions are relative to this point (planet frame, m).
    pub origin: DVec3,
    pub vertices: Vec<TerrainVertex>,
    pub indices: Vec<u32>,
}

/// Samples per side of a level's mesh (every second heightfield sample).
const MESH_N: usize = 257;
/// Global mesh size (longitude × latitude).
const GLOBAL_W: usize = 1024;
const GLOBAL_H: usize = 512;
/// Each level draws cells out to this fraction of its extent (inside the
/// heightfield's blend start); the next level starts one cell inside it.
const LEVEL_REACH: f64 = 0.7;

fn shade(
    hf: &Heightfield,
    terrain: &ProceduralTerrain,
    shadows: Option<&SunShadows>,
    lighting: &Lighting,
    dir: DVec3,
    spacing_m: f64,
    origin: DVec3,
) -> TerrainVertex {
    let p = hf.surface_point(dir);
    let normal = hf.normal(dir, spacing_m);
    let h = p.length() - hf.radius();
    let c = normal.dot(dir).clamp(1e-3, 1.0);
    let albedo = DVec3::from_array(terrain.albedo(dir, h, (1.0 - c * c).sqrt() / c));
    let color = match lighting.shading {
        Shading::Albedo => albedo,
        Shading::Lit => {
            let cos = normal.dot(lighting.sun).max(0.0);
            let lit = match shadows {
                Some(s) if cos > 0.0 => cos * s.lit(hf, dir),
                _ => 0.0,
            };
            albedo * lighting.sun_irradiance * (lit / PI)
        }
    };
    TerrainVertex {
        position: (p - origin).as_vec3().to_array(),
        normal: normal.as_vec3().to_array(),
        color: color.as_vec3().to_array(),
    }
}

/// Appends an n × m vertex grid's two triangles per kept cell.
fn grid_indices(
    base: u32,
    n: usize,
    m: usize,
    keep: impl Fn(usize, usize) -> bool,
    out: &mut Vec<u32>,
) {
    for j in 0..m - 1 {
        for i in 0..n - 1 {
            if !keep(i, j) {
                continue;
            }
            let a = base + (j * n + i) as u32;
            let b = a + n as u32;
            out.extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
        }
    }
}

/// Triangulates the heightfield, lit as `lighting` says, with positions
/// relative to `origin` (planet frame, m; the camera's eye or a point near
/// it).
pub fn build_mesh(
    hf: &Heightfield,
    terrain: &ProceduralTerrain,
    origin: DVec3,
    lighting: &Lighting,
) -> TerrainMesh {
    let shadows = (lighting.shading == Shading::Lit).then(|| SunShadows::new(hf, lighting.sun));
    let lighting = Lighting {
        sun: lighting.sun.normalize(),
        ..*lighting
    };
    // Vertices of a rows × cols grid, row-major, at directions dir(i, j).
    let (shadows, lighting) = (shadows.as_ref(), &lighting);
    let grid =
        |rows: usize, cols: usize, cell: f64, dir: &(dyn Fn(usize, usize) -> DVec3 + Sync)| {
            (0..rows)
                .into_par_iter()
                .flat_map_iter(|j| {
                    (0..cols).map(move |i| {
                        shade(hf, terrain, shadows, lighting, dir(i, j), cell, origin)
                    })
                })
                .collect::<Vec<TerrainVertex>>()
        };
    let mut vertices = Vec::new();
    let mut indices = Vec::new();
    let mut inner = 0.0; // extent drawn by the finer levels (m, Chebyshev)
    for k in 0..hf.level_count() {
        let half = hf.level_half_extent_m(k);
        let cell = 2.0 * half / (MESH_N - 1) as f64;
        let coord = |i: usize| -half + i as f64 * cell;
        let base = vertices.len() as u32;
        vertices.extend(grid(MESH_N, MESH_N, cell, &|i, j| {
            hf.level_direction(coord(i), coord(j))
        }));
        let (lo, hi) = ((inner - cell).max(0.0), LEVEL_REACH * half);
        grid_indices(
            base,
            MESH_N,
            MESH_N,
            |i, j| {
                let m = coord(i)
                    .abs()
                    .max(coord(i + 1).abs())
                    .max(coord(j).abs())
                    .max(coord(j + 1).abs());
                m > lo && m - cell <= hi
            },
            &mut indices,
        );
        inner = hi;
    }
    // The rest of the planet (orbit views).
    let cell = 2.0 * PI * hf.radius() / GLOBAL_W as f64;
    let base = vertices.len() as u32;
    let global = grid(GLOBAL_H, GLOBAL_W + 1, cell, &|i, j| {
        let lat = 90.0 - 180.0 * j as f64 / (GLOBAL_H - 1) as f64;
        crate::terrain::direction(lat, 360.0 * i as f64 / GLOBAL_W as f64)
    });
    let up = hf.level_direction(0.0, 0.0);
    let (east, north) = crate::heightfield::tangent_basis(up);
    let radius = hf.radius();
    let inside_levels = |v: &TerrainVertex| {
        let d = (DVec3::from_array(v.position.map(|x| x as f64)) + origin).normalize();
        let c = d.dot(up);
        c > 0.3 && {
            let (x, y) = (d.dot(east) / c * radius, d.dot(north) / c * radius);
            x.abs().max(y.abs()) < inner - cell
        }
    };
    let n = GLOBAL_W + 1;
    grid_indices(
        base,
        n,
        GLOBAL_H,
        |i, j| {
            let corners = [(i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1)];
            !corners
                .iter()
                .all(|&(a, b)| inside_levels(&global[b * n + a]))
        },
        &mut indices,
    );
    vertices.extend(global);
    TerrainMesh {
        origin,
        vertices,
        indices,
    }
}

const RASTER_WGSL: &str = r#"
struct Camera {
    // Projection × view rotation: camera-relative positions to clip space.
    view_projection: mat4x4<f32>,
    // Mesh origin − eye (m), computed in f64 on the CPU.
    origin_from_eye: vec4<f32>,
}
@group(0) @binding(0) var<uniform> camera: Camera;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) distance: f32,
}

@vertex
fn vs_terrain(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>, @location(2) color: vec3<f32>) -> VertexOut {
    let relative = position + camera.origin_from_eye.xyz;
    return VertexOut(camera.view_projection * vec4<f32>(relative, 1.0), color, normal, length(relative));
}

struct FragmentOut {
    // rgb: colour, a: distance to the camera (m).
    @location(0) color: vec4<f32>,
    // xyz: unit normal.
    @location(1) normal: vec4<f32>,
}

@fragment
fn fs_terrain(in: VertexOut) -> FragmentOut {
    return FragmentOut(vec4<f32>(in.color, in.distance), vec4<f32>(normalize(in.normal), 0.0));
}
"#;

/// The GPU renderer's targets for one frame.
pub struct GpuTerrainFrame {
    /// rgba32float: colour (radiance or albedo), alpha = distance (m).
    pub color: wgpu::Texture,
    /// rgba32float: world normal.
    pub normals: wgpu::Texture,
    /// Depth32Float, reversed-Z (0 where nothing was drawn).
    pub depth: wgpu::Texture,
}

impl GpuTerrainFrame {
    /// Targets of `width` × `height` pixels.
    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let rgba = wgpu::TextureFormat::Rgba32Float;
        GpuTerrainFrame {
            color: target(device, width, height, rgba, "terrain colour"),
            normals: target(device, width, height, rgba, "terrain normals"),
            depth: target(
                device,
                width,
                height,
                wgpu::TextureFormat::Depth32Float,
                "terrain depth",
            ),
        }
    }

    /// (width, height) in pixels.
    pub fn size(&self) -> (u32, u32) {
        let s = self.color.size();
        (s.width, s.height)
    }
}

fn target(
    device: &wgpu::Device,
    w: u32,
    h: u32,
    format: wgpu::TextureFormat,
    label: &str,
) -> wgpu::Texture {
    aresky_frame::gpu::transfer::frame_texture(
        device,
        w,
        h,
        format,
        wgpu::TextureUsages::empty(),
        label,
    )
}

/// A terrain mesh in GPU buffers (uploaded once, drawn every frame).
pub struct GpuTerrainMesh {
    pub origin: DVec3,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
}

/// The raster pipeline, built once per device.
pub struct TerrainRaster {
    pipeline: wgpu::RenderPipeline,
    uniform: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

impl TerrainRaster {
    pub fn new(device: &wgpu::Device) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("terrain raster"),
            source: wgpu::ShaderSource::Wgsl(RASTER_WGSL.into()),
        });
        let rgba = wgpu::TextureFormat::Rgba32Float;
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("terrain raster"),
            layout: None,
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_terrain"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<TerrainVertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3],
                })],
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
                entry_point: Some("fs_terrain"),
                compilation_options: Default::default(),
                targets: &[Some(rgba.into()), Some(rgba.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("terrain camera"),
            size: 80,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &pipeline.get_bind_group_layout(0),
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniform.as_entire_binding(),
            }],
        });
        TerrainRaster {
            pipeline,
            uniform,
            bind_group,
        }
    }

    /// Uploads `mesh`.
    pub fn upload(&self, device: &wgpu::Device, mesh: &TerrainMesh) -> GpuTerrainMesh {
        let buffer = |label, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        GpuTerrainMesh {
            origin: mesh.origin,
            vertices: buffer(
                "terrain vertices",
                bytemuck::cast_slice(&mesh.vertices),
                wgpu::BufferUsages::VERTEX,
            ),
            indices: buffer(
                "terrain indices",
                bytemuck::cast_slice(&mesh.indices),
                wgpu::BufferUsages::INDEX,
            ),
            index_count: mesh.indices.len() as u32,
        }
    }

    /// Records the raster of `mesh` as `camera` sees it into `targets`
    /// (cleared first). One frame at a time: the camera is written to the
    /// raster's uniform through `queue`.
    pub fn encode(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        mesh: &GpuTerrainMesh,
        camera: &PlacedCamera,
        targets: &GpuTerrainFrame,
    ) {
        let mut rotation = camera.frame.view;
        rotation.w_axis = DVec4::new(0.0, 0.0, 0.0, 1.0);
        let vp: DMat4 = camera.frame.projection * rotation;
        let offset = (mesh.origin - camera.eye).as_vec3();
        let mut uniform = [0f32; 20];
        uniform[..16].copy_from_slice(&vp.as_mat4().to_cols_array());
        uniform[16..19].copy_from_slice(&offset.to_array());
        queue.write_buffer(&self.uniform, 0, bytemuck::cast_slice(&uniform));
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
            label: Some("terrain raster"),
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
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_vertex_buffer(0, mesh.vertices.slice(..));
        pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..mesh.index_count, 0, 0..1);
    }
}

/// Rasterises `mesh` as `camera` sees it (one-off: builds the pipeline,
/// uploads the mesh, submits).
pub fn render_gpu(ctx: &GpuContext, mesh: &TerrainMesh, camera: &PlacedCamera) -> GpuTerrainFrame {
    let raster = TerrainRaster::new(&ctx.device);
    let gpu_mesh = raster.upload(&ctx.device, mesh);
    let targets = GpuTerrainFrame::new(&ctx.device, camera.width as u32, camera.height as u32);
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    raster.encode(&ctx.queue, &mut encoder, &gpu_mesh, camera, &targets);
    ctx.queue.submit([encoder.finish()]);
    targets
}

/// Reads a GPU frame back as the CPU renderer's [`RenderedFrame`].
pub fn read_back(ctx: &GpuContext, frame: &GpuTerrainFrame) -> aresky_frame::Result<RenderedFrame> {
    use aresky_frame::gpu::transfer::read_texture_rgba32f;
    let color = read_texture_rgba32f(&ctx.device, &ctx.queue, &frame.color)?;
    let normals = read_texture_rgba32f(&ctx.device, &ctx.queue, &frame.normals)?;
    let depth = aresky_frame::gpu::transfer::read_depth(&ctx.device, &ctx.queue, &frame.depth)?;
    let size = frame.color.size();
    Ok(RenderedFrame {
        color: aresky_frame::LinearImage {
            width: size.width as usize,
            height: size.height as usize,
            data: color.iter().map(|c| [c[0], c[1], c[2]]).collect(),
        },
        distance_m: color.iter().map(|c| c[3]).collect(),
        normals: normals.iter().map(|n| [n[0], n[1], n[2]]).collect(),
        depth,
    })
}
