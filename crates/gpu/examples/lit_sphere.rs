//! How a wgpu renderer adds the atmosphere: this program is "the user's
//! renderer" — it draws a Lambert-lit sphere of Mars in kilometres with a
//! reversed-Z depth buffer, knowing nothing of the atmosphere — and then
//! runs the atmosphere pass over its colour and depth with its own device.
//!
//! ```text
//! cargo run --release -p aresky-gpu --example lit_sphere [-- out.png]
//! ```

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_atmosphere::tables::TableResolution;
use aresky_composite::{CameraFrame, CompositeSettings, DepthConvention, PlanetFrame};
use aresky_frame::tonemap::{to_srgb8, ToneMapper};
use aresky_gpu::transfer::{output_texture, read_image};
use aresky_gpu::{AtmospherePass, GpuAtmosphere, GpuContext, PassConfig, PassInputs};
use glam::{DQuat, DVec3};
use wgpu::util::DeviceExt;

const W: u32 = 960;
const H: u32 = 540;

const RENDERER_WGSL: &str = r#"
struct Uniforms {
    view_proj: mat4x4<f32>,
    sun: vec4<f32>,
    irradiance: vec4<f32>,
    albedo: vec4<f32>,
}
@group(0) @binding(0) var<uniform> u: Uniforms;

struct Out {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
}

@vertex
fn vs(@location(0) p: vec3<f32>, @location(1) n: vec3<f32>) -> Out {
    return Out(u.view_proj * vec4<f32>(p, 1.0), n);
}

// Lambert with the unattenuated sun: what the pass's lit-colour mode expects.
@fragment
fn fs(in: Out) -> @location(0) vec4<f32> {
    let c = u.albedo.rgb * u.irradiance.rgb * max(dot(normalize(in.normal), u.sun.xyz), 0.0) / 3.14159265;
    return vec4<f32>(c, 1.0);
}
"#;

/// A UV sphere: interleaved position (km) and normal, and triangle indices.
fn sphere(radius_km: f32, rings: u32, segments: u32) -> (Vec<[f32; 6]>, Vec<u32>) {
    let mut vertices = Vec::new();
    for i in 0..=rings {
        let theta = std::f32::consts::PI * i as f32 / rings as f32;
        for j in 0..=segments {
            let phi = 2.0 * std::f32::consts::PI * j as f32 / segments as f32;
            let n = [
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            ];
            vertices.push([
                n[0] * radius_km,
                n[1] * radius_km,
                n[2] * radius_km,
                n[0],
                n[1],
                n[2],
            ]);
        }
    }
    let mut indices = Vec::new();
    for i in 0..rings {
        for j in 0..segments {
            let a = i * (segments + 1) + j;
            let b = a + segments + 1;
            indices.extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
        }
    }
    (vertices, indices)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out_path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "lit_sphere.png".into());
    // The renderer's device (here from aresky's helper; any wgpu device works).
    let ctx = GpuContext::new()?;
    let (device, queue) = (&ctx.device, &ctx.queue);
    println!("adapter: {}", ctx.describe());

    // The atmosphere, precomputed on the CPU at reduced size and uploaded.
    let params = preset("mars-collienne").ok_or("no preset")?;
    let settings = PrecomputeSettings {
        resolution: TableResolution::small(),
        ..PrecomputeSettings::with_orders(4)
    };
    let model = AtmosphereModel::new(params.clone(), precompute(&params, &settings, &|_| {})?);
    let atmosphere = GpuAtmosphere::upload(device, queue, &model)?;

    // The renderer's world: kilometres, planet at the origin, camera 600 km
    // up looking across the limb, sun low over the terminator.
    let radius_km = params.bottom_radius_m / 1000.0;
    let eye = DVec3::new(0.0, -(radius_km + 600.0), 0.0);
    // 22° below the horizontal: the limb (32° below it from 600 km) in the
    // lower part of the view, space above.
    // (The local vertical at the eye is −y; +z is horizontal.)
    let pitch = 22f64.to_radians();
    let target = eye + DVec3::new(0.0, pitch.sin(), pitch.cos());
    let view = glam::dcamera::rh::view::look_at_mat4(eye, target, -DVec3::Y);
    let projection = glam::dcamera::rh::proj::directx::perspective_infinite_reverse(
        50f64.to_radians(),
        W as f64 / H as f64,
        1.0,
    );
    let sun = DVec3::new(-0.8, -0.3, 0.5).normalize();

    let (vertices, indices) = sphere(radius_km as f32, 256, 512);
    let vertex_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("sphere vertices"),
        contents: bytemuck::cast_slice(&vertices),
        usage: wgpu::BufferUsages::VERTEX,
    });
    let index_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("sphere indices"),
        contents: bytemuck::cast_slice(&indices),
        usage: wgpu::BufferUsages::INDEX,
    });
    let mut uniforms = [0f32; 28];
    uniforms[..16].copy_from_slice(&(projection * view).as_mat4().to_cols_array());
    uniforms[16..19].copy_from_slice(&sun.as_vec3().to_array());
    uniforms[20..23].copy_from_slice(&params.solar_irradiance.as_vec3().to_array());
    uniforms[24..27].copy_from_slice(&[0.35, 0.2, 0.12]);
    let uniform_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("renderer uniforms"),
        contents: bytemuck::cast_slice(&uniforms),
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("renderer"),
        source: wgpu::ShaderSource::Wgsl(RENDERER_WGSL.into()),
    });
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("renderer"),
        layout: None,
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs"),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: 24,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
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
            entry_point: Some("fs"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::TextureFormat::Rgba16Float.into())],
        }),
        multiview_mask: None,
        cache: None,
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: uniform_buffer.as_entire_binding(),
        }],
    });
    let target_texture = |format, label| {
        device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width: W,
                height: H,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        })
    };
    let color = target_texture(wgpu::TextureFormat::Rgba16Float, "renderer colour");
    let depth = target_texture(wgpu::TextureFormat::Depth32Float, "renderer depth");
    let output = output_texture(device, W, H);

    // The atmosphere pass, built once.
    let pass = AtmospherePass::new(device, &atmosphere, PassConfig::default())?;

    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let color_view = color.create_view(&Default::default());
        let depth_view = depth.create_view(&Default::default());
        let mut rp = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("renderer"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &color_view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &depth_view,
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
        rp.set_pipeline(&pipeline);
        rp.set_bind_group(0, &bind_group, &[]);
        rp.set_vertex_buffer(0, vertex_buffer.slice(..));
        rp.set_index_buffer(index_buffer.slice(..), wgpu::IndexFormat::Uint32);
        rp.draw_indexed(0..indices.len() as u32, 0, 0..1);
    }
    // The whole integration: the frame's matrices, the planet frame (metres
    // per renderer unit: 1000), the sun; then one call.
    pass.encode(
        &mut encoder,
        &PassInputs {
            color: &color,
            depth: &depth,
            normals: None,
            camera: CameraFrame {
                view,
                projection,
                depth: DepthConvention::ReversedZ,
            },
            planet: PlanetFrame {
                center: DVec3::ZERO,
                orientation: DQuat::IDENTITY,
                metres_per_unit: 1000.0,
            },
            settings: CompositeSettings::new(sun),
        },
        &output.create_view(&Default::default()),
    )?;
    queue.submit([encoder.finish()]);

    let image = read_image(device, queue, &output)?;
    let peak = image.data.iter().flatten().fold(0.0f32, |a, &b| a.max(b));
    let mean = image.data.iter().flatten().sum::<f32>() / (3 * image.data.len()) as f32;
    println!("radiance: peak {peak:.3e}, mean {mean:.3e} W m⁻² sr⁻¹ nm⁻¹");
    let pixels = to_srgb8(&image, 10.0, ToneMapper::Exponential);
    image::save_buffer(&out_path, &pixels, W, H, image::ColorType::Rgb8)?;
    println!("wrote {out_path}");
    Ok(())
}
