//! The atmosphere post-process pass over a renderer's colour and depth
//! (`shaders/pass.wgsl`), the GPU twin of `aresky_composite::composite`.
//!
//! ```ignore
//! let pass = AtmospherePass::new(&device, &atmosphere, PassConfig::default())?;
//! pass.encode(&mut encoder, &inputs, &output_view)?;
//! ```

use crate::tables::GpuAtmosphere;
use crate::{Error, Result};
use aresky_frame::gpu::layout::{uniform_bytes, Mat4f, ShaderType, Vec4f};
use aresky_frame::pass::{validate_frame, CompositeSettings, SurfaceMode};
use aresky_frame::{CameraFrame, PlanetFrame, Unprojector};
use glam::{DMat4, Mat4};
use wgpu::util::DeviceExt;

/// The WGSL `Frame` struct.
#[derive(Debug, Clone, Copy, ShaderType)]
struct FrameUniform {
    ndc_to_planet: Mat4f,
    world_to_planet: Mat4f,
    camera: Vec4f,
    sun_direction: Vec4f,
    solar_scale: f32,
    exposure: f32,
    far_depth: f32,
    surface_mode: u32,
    sun_disc_scale: f32,
}

/// The pass's shader: the atmosphere's functions, the surface modes'
/// codes and the pass.
fn pass_wgsl() -> String {
    let codes = [
        ("LIT_COLOR", SurfaceMode::LitColor as u32),
        ("ALBEDO", SurfaceMode::Albedo as u32),
    ];
    let prelude = aresky_frame::gpu::prelude::Prelude::new().codes("SURFACE", &codes);
    format!(
        "{}\n{}",
        GpuAtmosphere::wgsl(),
        prelude.then(&crate::shaders::join(crate::shaders::PASS))
    )
}

/// How the pass is built.
#[derive(Debug, Clone, Copy)]
pub struct PassConfig {
    /// Format of the output attachment (rgba16float or rgba32float).
    pub output_format: wgpu::TextureFormat,
    /// Read the scattering tables with hardware bilinear filtering in
    /// (μ, ν) where the device has `FLOAT32_FILTERABLE` (4 samples per
    /// lookup instead of 16 loads; weights at the sampler's precision,
    /// 8 bits of fraction on many GPUs). Off: exact texel loads.
    pub hardware_filtering: bool,
}

impl Default for PassConfig {
    fn default() -> Self {
        PassConfig {
            output_format: wgpu::TextureFormat::Rgba32Float,
            hardware_filtering: true,
        }
    }
}

/// One frame of the renderer.
pub struct PassInputs<'a> {
    /// Linear HDR colour (rgba16float or rgba32float): the lit surface
    /// without atmosphere, or the albedo for [`SurfaceMode::Albedo`].
    pub color: &'a wgpu::Texture,
    /// Depth32Float in [0, 1], in `camera.depth`'s convention.
    pub depth: &'a wgpu::Texture,
    /// World-space normals (xyz), for [`SurfaceMode::Albedo`]; alpha is the
    /// sun's visibility past the terrain, `Inputs::sun_visibility` of the
    /// CPU pass (write 1 where nothing shadows; a format without alpha
    /// reads 1). It scales the direct sun, never the skylight.
    pub normals: Option<&'a wgpu::Texture>,
    pub camera: CameraFrame,
    pub planet: PlanetFrame,
    pub settings: CompositeSettings,
}

/// The post-process pass: a render pipeline drawing one full-screen
/// triangle into the output.
pub struct AtmospherePass {
    device: wgpu::Device,
    pipeline: wgpu::RenderPipeline,
    frame_layout: wgpu::BindGroupLayout,
    atmosphere_group: wgpu::BindGroup,
    bottom_radius_m: f64,
    sun_angular_radius_rad: f64,
    dummy_normals: wgpu::Texture,
}

fn frame_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let tex = |binding, sample_type| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type,
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    };
    let float = wgpu::TextureSampleType::Float { filterable: false };
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("aresky frame"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            },
            tex(1, float),
            tex(2, wgpu::TextureSampleType::Depth),
            tex(3, float),
        ],
    })
}

fn is_float_colour(f: wgpu::TextureFormat) -> bool {
    matches!(
        f,
        wgpu::TextureFormat::Rgba16Float | wgpu::TextureFormat::Rgba32Float
    )
}

impl AtmospherePass {
    pub fn new(
        device: &wgpu::Device,
        atmosphere: &GpuAtmosphere,
        config: PassConfig,
    ) -> Result<Self> {
        if !is_float_colour(config.output_format) {
            return Err(Error::input(
                "output format",
                format!(
                    "{:?} is not rgba16float or rgba32float",
                    config.output_format
                ),
            ));
        }
        let source = pass_wgsl();
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("aresky atmosphere pass"),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let frame_layout = frame_layout(device);
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("aresky atmosphere pass"),
            bind_group_layouts: &[Some(atmosphere.bind_group_layout()), Some(&frame_layout)],
            immediate_size: 0,
        });
        let filtered = [(
            "HARDWARE_FILTERING",
            if config.hardware_filtering && crate::tables::hardware_filtering(device) {
                1.0
            } else {
                0.0
            },
        )];
        let options = wgpu::PipelineCompilationOptions {
            constants: &filtered,
            ..Default::default()
        };
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("aresky atmosphere pass"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_fullscreen"),
                compilation_options: options.clone(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_composite"),
                compilation_options: options,
                targets: &[Some(wgpu::ColorTargetState {
                    format: config.output_format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let dummy_normals = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("aresky no normals"),
            size: wgpu::Extent3d {
                width: 1,
                height: 1,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba16Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        Ok(AtmospherePass {
            device: device.clone(),
            pipeline,
            frame_layout,
            atmosphere_group: atmosphere.bind_group().clone(),
            bottom_radius_m: atmosphere.params.bottom_radius_m,
            sun_angular_radius_rad: atmosphere.params.sun_angular_radius_rad,
            dummy_normals,
        })
    }

    fn validate(&self, inputs: &PassInputs) -> Result<()> {
        let size = inputs.color.size();
        let (w, h) = (size.width, size.height);
        if !is_float_colour(inputs.color.format()) {
            return Err(Error::input(
                "color",
                format!(
                    "format {:?} is not rgba16float or rgba32float",
                    inputs.color.format()
                ),
            ));
        }
        if inputs.depth.format() != wgpu::TextureFormat::Depth32Float {
            return Err(Error::input(
                "depth",
                format!("format {:?} is not depth32float", inputs.depth.format()),
            ));
        }
        let d = inputs.depth.size();
        if (d.width, d.height) != (w, h) {
            return Err(Error::input(
                "depth",
                format!("is {}×{}, the colour image is {w}×{h}", d.width, d.height),
            ));
        }
        if let Some(n) = inputs.normals {
            let s = n.size();
            if (s.width, s.height) != (w, h) {
                return Err(Error::input(
                    "normals",
                    format!("are {}×{}, the colour image is {w}×{h}", s.width, s.height),
                ));
            }
        }
        validate_frame(
            &inputs.planet,
            &inputs.settings,
            inputs.settings.surface == SurfaceMode::Albedo && inputs.normals.is_none(),
        )?;
        Ok(())
    }

    fn frame_uniform(&self, inputs: &PassInputs) -> Result<FrameUniform> {
        let un = Unprojector::new(&inputs.camera)?;
        let planet = &inputs.planet;
        let to_planet = DMat4::from_quat(planet.orientation.inverse());
        let ndc_to_planet = to_planet * un.inverse_relative();
        let cam = planet.point_to_planet_m(un.camera_world);
        let sun = inputs.settings.sun_in_planet(planet);
        let (cos_radius, disc_scale) = inputs.settings.sun_disc(self.sun_angular_radius_rad);
        let r = cam.length();
        if r.is_nan() || r <= 0.5 * self.bottom_radius_m {
            return Err(Error::input(
                "camera",
                "is near the planet's centre (check the planet frame and the length unit)",
            ));
        }
        let m = |m: DMat4| Mat4f(m.as_mat4().to_cols_array_2d());
        Ok(FrameUniform {
            ndc_to_planet: m(ndc_to_planet),
            world_to_planet: Mat4f(
                Mat4::from_quat(planet.orientation.inverse().as_quat()).to_cols_array_2d(),
            ),
            camera: Vec4f([
                cam.x as f32,
                cam.y as f32,
                cam.z as f32,
                planet.metres_per_unit as f32,
            ]),
            sun_direction: Vec4f([sun.x as f32, sun.y as f32, sun.z as f32, cos_radius as f32]),
            solar_scale: inputs.settings.solar_scale as f32,
            exposure: inputs.settings.exposure as f32,
            far_depth: un.far_depth() as f32,
            surface_mode: inputs.settings.surface as u32,
            sun_disc_scale: disc_scale as f32,
        })
    }

    /// Records the pass into `encoder`, writing every pixel of `output`
    /// (same size as the inputs).
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        inputs: &PassInputs,
        output: &wgpu::TextureView,
    ) -> Result<()> {
        self.encode_timed(encoder, inputs, output, None)
    }

    /// [`Self::encode`] with optional timestamp writes (benchmarks).
    pub fn encode_timed(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        inputs: &PassInputs,
        output: &wgpu::TextureView,
        timestamps: Option<wgpu::RenderPassTimestampWrites>,
    ) -> Result<()> {
        self.validate(inputs)?;
        let uniform = self.frame_uniform(inputs)?;
        let buffer = self
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("aresky frame"),
                contents: &uniform_bytes(&uniform),
                usage: wgpu::BufferUsages::UNIFORM,
            });
        let view = |t: &wgpu::Texture| t.create_view(&Default::default());
        let normals = inputs.normals.unwrap_or(&self.dummy_normals);
        let group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("aresky frame"),
            layout: &self.frame_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&view(inputs.color)),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&view(inputs.depth)),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(&view(normals)),
                },
            ],
        });
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("aresky atmosphere pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: output,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.atmosphere_group, &[]);
        pass.set_bind_group(1, &group, &[]);
        pass.draw(0..3, 0..1);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The uniform's Rust layout is the shader's (naga's reflection).
    #[test]
    fn frame_uniform_matches_the_shader() {
        let rust = aresky_frame::layout_of!(FrameUniform {
            ndc_to_planet,
            world_to_planet,
            camera,
            sun_direction,
            solar_scale,
            exposure,
            far_depth,
            surface_mode,
            sun_disc_scale,
        });
        aresky_frame::gpu::reflect::check_layout(&rust, &pass_wgsl(), "Frame");
    }
}
