//! The display end of a frame on the GPU (`display.wgsl`): the tone map
//! of [`crate::tonemap`] (exposure, curve, sRGB) from a linear rgba32float
//! image to a display texture, and a blit of a display image to another
//! (the swapchain). Both resample when the sizes differ (dynamic
//! resolution).

use crate::gpu::layout::{uniform_bytes, ShaderType, Vec2f};
use crate::tonemap::{Quantise, ToneMapper};
use wgpu::util::DeviceExt;

/// The WGSL `Display` struct.
#[derive(Debug, Clone, Copy, ShaderType)]
struct DisplayUniform {
    input_size: Vec2f,
    output_size: Vec2f,
    exposure: f32,
    /// A `TONE_*` code (`ToneMapper as u32`).
    mapper: u32,
    /// 1: triangular dither before the 8-bit target rounds.
    dither: u32,
}

/// The display shader: the tone mappers' codes, then `display.wgsl` (its
/// functions are tested against their Rust twins in `aresky-gpu`).
pub fn display_wgsl() -> String {
    let codes = ToneMapper::NAMES.map(|n| n.to_ascii_uppercase());
    let codes: Vec<(&str, u32)> = codes
        .iter()
        .zip(ToneMapper::ALL)
        .map(|(n, m)| (n.as_str(), m as u32))
        .collect();
    crate::gpu::prelude::Prelude::new()
        .codes("TONE", &codes)
        .then(include_str!("display.wgsl"))
}

/// What a display pass does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DisplayOp {
    /// Linear radiance × exposure through the curve, then sRGB-encoded and
    /// (to an 8-bit target) quantised as `quantise` says.
    ToneMap {
        exposure: f32,
        mapper: ToneMapper,
        quantise: Quantise,
    },
    /// A copy of display-encoded values.
    Blit,
}

/// Tone map and blit pipelines for one output format.
pub struct DisplayPass {
    tone_map: wgpu::RenderPipeline,
    blit: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
}

impl DisplayPass {
    /// Pipelines writing `output_format` (a non-sRGB format: the shader
    /// encodes sRGB itself).
    pub fn new(device: &wgpu::Device, output_format: wgpu::TextureFormat) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("aresky display"),
            source: wgpu::ShaderSource::Wgsl(display_wgsl().into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("aresky display"),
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
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: false },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("aresky display"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = |entry: &str| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(entry),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_fullscreen"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: Default::default(),
                depth_stencil: None,
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    targets: &[Some(output_format.into())],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        DisplayPass {
            tone_map: pipeline("fs_tone_map"),
            blit: pipeline("fs_blit"),
            layout,
        }
    }

    /// Records `op` from `input` (rgba32float for a tone map, any float
    /// format for a blit) into `output` of `output_size` pixels.
    pub fn encode(
        &self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        op: DisplayOp,
        input: &wgpu::Texture,
        output: &wgpu::TextureView,
        output_size: (u32, u32),
    ) {
        let (exposure, mapper, dither, pipeline) = match op {
            DisplayOp::ToneMap {
                exposure,
                mapper,
                quantise,
            } => {
                let dither = u32::from(quantise == Quantise::Triangular);
                (exposure, mapper as u32, dither, &self.tone_map)
            }
            DisplayOp::Blit => (1.0, 0, 0, &self.blit),
        };
        let size = input.size();
        let uniform = DisplayUniform {
            input_size: Vec2f([size.width as f32, size.height as f32]),
            output_size: Vec2f([output_size.0 as f32, output_size.1 as f32]),
            exposure,
            mapper,
            dither,
        };
        let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("aresky display"),
            contents: &uniform_bytes(&uniform),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let view = input.create_view(&Default::default());
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("aresky display"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
            ],
        });
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("aresky display"),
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
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &group, &[]);
        pass.draw(0..3, 0..1);
    }
}

/// An 8-bit display texture (rgba8unorm, values already sRGB-encoded) that
/// can be drawn into, sampled and read back (screenshots).
pub fn display_texture(device: &wgpu::Device, width: u32, height: u32) -> wgpu::Texture {
    crate::gpu::transfer::frame_texture(
        device,
        width,
        height,
        wgpu::TextureFormat::Rgba8Unorm,
        wgpu::TextureUsages::empty(),
        "aresky display image",
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The uniform's Rust layout is the shader's (naga's reflection).
    #[test]
    fn display_uniform_matches_the_shader() {
        let rust = crate::layout_of!(DisplayUniform {
            input_size,
            output_size,
            exposure,
            mapper,
            dither
        });
        crate::gpu::reflect::check_layout(&rust, &display_wgsl(), "Display");
    }
}
