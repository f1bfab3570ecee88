//! Moving images and tables between the CPU and the GPU: rgba32float
//! textures from RGB data and back, and a depth texture from depth values
//! (depth formats cannot be written by copies, so a tiny render pass writes
//! it).

use crate::gpu::context::wait;
use crate::image::LinearImage;
use crate::{Error, Result};

/// RGB triples → RGBA (alpha 1).
pub fn to_rgba(rgb: &[f32]) -> Vec<[f32; 4]> {
    rgb.chunks_exact(3)
        .map(|c| [c[0], c[1], c[2], 1.0])
        .collect()
}

/// Reads a whole rgba32float texture (2D or 3D), texels in x-fastest order.
pub fn read_texture_rgba32f(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
) -> Result<Vec<[f32; 4]>> {
    let bytes = read_texture_bytes(device, queue, texture, 16, wgpu::TextureAspect::All)?;
    Ok(bytemuck::pod_collect_to_vec(&bytes))
}

/// Reads a whole rgba8 texture (a display image): RGBA bytes, row-major.
pub fn read_texture_rgba8(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
) -> Result<Vec<u8>> {
    read_texture_bytes(device, queue, texture, 4, wgpu::TextureAspect::All)
}

/// Reads a Depth32Float texture's depth values, row-major.
pub fn read_depth(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
) -> Result<Vec<f32>> {
    let bytes = read_texture_bytes(device, queue, texture, 4, wgpu::TextureAspect::DepthOnly)?;
    Ok(bytemuck::pod_collect_to_vec(&bytes))
}

/// Bytes of the buffer that reads back a texture of `size` (width, height,
/// depth) with `bytes_per_texel`: rows padded to wgpu's 256-byte copy
/// alignment. Callers check it against `max_buffer_size` first.
pub fn readback_bytes(size: [u32; 3], bytes_per_texel: u64) -> u64 {
    let [w, h, d] = size.map(u64::from);
    (w * bytes_per_texel).div_ceil(256) * 256 * h * d
}

/// The texels of a whole texture, rows without padding.
fn read_texture_bytes(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    bytes_per_texel: u64,
    aspect: wgpu::TextureAspect,
) -> Result<Vec<u8>> {
    let size = texture.size();
    let row = size.width as u64 * bytes_per_texel;
    let padded = row.div_ceil(256) * 256;
    let rows = size.height as u64 * size.depth_or_array_layers as u64;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("aresky readback"),
        size: readback_bytes(
            [size.width, size.height, size.depth_or_array_layers],
            bytes_per_texel,
        ),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            aspect,
            ..texture.as_image_copy()
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded as u32),
                rows_per_image: Some(size.height),
            },
        },
        size,
    );
    queue.submit([encoder.finish()]);
    let mapped = map_read(device, &buffer)?;
    let mut out = Vec::with_capacity((row * rows) as usize);
    for r in 0..rows {
        let start = (r * padded) as usize;
        out.extend_from_slice(&mapped[start..start + row as usize]);
    }
    Ok(out)
}

/// Waits for the submitted work, maps a MAP_READ buffer and copies it out.
pub fn map_read(device: &wgpu::Device, buffer: &wgpu::Buffer) -> Result<Vec<u8>> {
    let slice = buffer.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    wait(device)?;
    rx.recv()
        .map_err(|e| Error::Device(e.to_string()))?
        .map_err(|e| Error::Device(e.to_string()))?;
    let bytes = slice
        .get_mapped_range()
        .map_err(|e| Error::Device(e.to_string()))?
        .to_vec();
    buffer.unmap();
    Ok(bytes)
}

/// A 2D texture that shaders draw into and read, and that copies read
/// (`extra` adds usages): the render targets, outputs and images of a frame.
pub fn frame_texture(
    device: &wgpu::Device,
    width: u32,
    height: u32,
    format: wgpu::TextureFormat,
    extra: wgpu::TextureUsages,
    label: &str,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC
            | extra,
        view_formats: &[],
    })
}

fn image_texture(device: &wgpu::Device, w: u32, h: u32, label: &str) -> wgpu::Texture {
    frame_texture(
        device,
        w,
        h,
        wgpu::TextureFormat::Rgba32Float,
        wgpu::TextureUsages::COPY_DST,
        label,
    )
}

/// An rgba32float texture usable as the pass's output (render attachment,
/// readable back).
pub fn output_texture(device: &wgpu::Device, width: u32, height: u32) -> wgpu::Texture {
    image_texture(device, width, height, "aresky output")
}

/// Uploads RGB pixels (`width × height`, top row first) as rgba32float,
/// alpha 1.
pub fn upload_rgb(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    width: usize,
    height: usize,
    pixels: &[[f32; 3]],
) -> Result<wgpu::Texture> {
    upload_rgb_alpha(device, queue, width, height, pixels, None)
}

/// Uploads RGB pixels with a per-pixel alpha (None: 1) as rgba32float: a
/// G-buffer's normals with the sun's visibility, as the atmosphere pass
/// reads them.
pub fn upload_rgb_alpha(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    width: usize,
    height: usize,
    pixels: &[[f32; 3]],
    alpha: Option<&[f32]>,
) -> Result<wgpu::Texture> {
    for (name, len) in [
        ("image", Some(pixels.len())),
        ("alpha", alpha.map(<[f32]>::len)),
    ] {
        match len {
            Some(n) if n != width * height => {
                return Err(Error::input(
                    name,
                    format!("has {n} values, {width}×{height} needs {}", width * height),
                ))
            }
            _ => {}
        }
    }
    let texture = image_texture(device, width as u32, height as u32, "aresky image");
    let rgba: Vec<[f32; 4]> = pixels
        .iter()
        .enumerate()
        .map(|(i, p)| [p[0], p[1], p[2], alpha.map_or(1.0, |a| a[i])])
        .collect();
    queue.write_texture(
        texture.as_image_copy(),
        bytemuck::cast_slice(&rgba),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(width as u32 * 16),
            rows_per_image: Some(height as u32),
        },
        texture.size(),
    );
    Ok(texture)
}

/// Reads an rgba32float image back as linear RGB.
pub fn read_image(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
) -> Result<LinearImage> {
    let size = texture.size();
    let data = read_texture_rgba32f(device, queue, texture)?
        .into_iter()
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    Ok(LinearImage {
        width: size.width as usize,
        height: size.height as usize,
        data,
    })
}

const DEPTH_WGSL: &str = r#"
@group(0) @binding(0) var<storage, read> depth_values: array<f32>;
@group(0) @binding(1) var<uniform> width: vec4<u32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    return vec4<f32>(f32(i32(i & 1u) * 4 - 1), f32(i32(i & 2u) * 2 - 1), 0.0, 1.0);
}

@fragment
fn fs_depth(@builtin(position) p: vec4<f32>) -> @builtin(frag_depth) f32 {
    return depth_values[u32(p.y) * width.x + u32(p.x)];
}
"#;

/// A Depth32Float texture holding `depth` (`width × height`, top row first,
/// values in [0, 1]).
pub fn upload_depth(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    width: usize,
    height: usize,
    depth: &[f32],
) -> Result<wgpu::Texture> {
    use wgpu::util::DeviceExt;
    if depth.len() != width * height {
        return Err(Error::input(
            "depth",
            format!(
                "has {} values, {width}×{height} needs {}",
                depth.len(),
                width * height
            ),
        ));
    }
    if let Some(d) = depth.iter().find(|d| !(0.0..=1.0).contains(*d)) {
        return Err(Error::input(
            "depth",
            format!("value {d} is outside [0, 1]"),
        ));
    }
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("aresky depth"),
        size: wgpu::Extent3d {
            width: width as u32,
            height: height as u32,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Depth32Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    });
    let values = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("aresky depth values"),
        contents: bytemuck::cast_slice(depth),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let dims = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("aresky depth width"),
        contents: bytemuck::cast_slice(&[width as u32, 0, 0, 0]),
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("aresky depth upload"),
        source: wgpu::ShaderSource::Wgsl(DEPTH_WGSL.into()),
    });
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("aresky depth upload"),
        layout: None,
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_fullscreen"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: Default::default(),
        depth_stencil: Some(wgpu::DepthStencilState {
            format: wgpu::TextureFormat::Depth32Float,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Always),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_depth"),
            compilation_options: Default::default(),
            targets: &[],
        }),
        multiview_mask: None,
        cache: None,
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: values.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: dims.as_entire_binding(),
            },
        ],
    });
    let view = texture.create_view(&Default::default());
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("aresky depth upload"),
            color_attachments: &[],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &view,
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
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
    queue.submit([encoder.finish()]);
    Ok(texture)
}
