//! The GPU renderer's frame: colour, normal and reversed-Z depth targets
//! that the terrain ([`crate::clipmap::gpu`]) is drawn into and the
//! atmosphere pass reads directly, and their read-back as the CPU
//! renderer's [`RenderedFrame`].

use crate::raymarch::RenderedFrame;
use aresky_frame::wgpu;
use aresky_frame::GpuContext;

/// The GPU renderer's targets for one frame.
pub struct GpuTerrainFrame {
    /// rgba32float: colour (radiance or albedo), alpha = distance (m).
    pub color: wgpu::Texture,
    /// rgba32float: world normal, alpha the sun's visibility (lit
    /// fraction).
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
        sun_visibility: normals.iter().map(|n| n[3].clamp(0.0, 1.0)).collect(),
        depth,
    })
}
