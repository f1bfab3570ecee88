//! Auto exposure's meter: the frame resampled to a few texels on the GPU,
//! copied into a read-back the frame loop picks up when it is ready.

use aresky_frame::gpu::display::{DisplayOp, DisplayPass};
use aresky_frame::gpu::readback::Readback;
use aresky_frame::gpu::transfer::output_texture;
use aresky_frame::wgpu;

/// Texels metered (32 rgba32float texels a row: 512 bytes, the row
/// alignment copies need).
pub const METER_SIZE: (u32, u32) = (32, 18);
const ROW_BYTES: u32 = METER_SIZE.0 * 16;

pub struct Meter {
    pass: DisplayPass,
    texture: wgpu::Texture,
    pub readback: Readback,
    /// Seconds of frames since the last metered frame came back.
    pub since_s: f64,
}

impl Meter {
    pub fn new(device: &wgpu::Device) -> Self {
        Meter {
            pass: DisplayPass::new(device, wgpu::TextureFormat::Rgba32Float),
            texture: output_texture(device, METER_SIZE.0, METER_SIZE.1),
            readback: Readback::new(
                device,
                u64::from(ROW_BYTES * METER_SIZE.1),
                "exposure meter",
            ),
            since_s: 0.0,
        }
    }

    /// Records the meter of `hdr` and its copy into the read-back (which
    /// must be free).
    pub fn encode(
        &self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        hdr: &wgpu::Texture,
    ) {
        let view = self.texture.create_view(&Default::default());
        self.pass
            .encode(device, encoder, DisplayOp::Blit, hdr, &view, METER_SIZE);
        encoder.copy_texture_to_buffer(
            self.texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: self.readback.buffer(),
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(ROW_BYTES),
                    rows_per_image: None,
                },
            },
            wgpu::Extent3d {
                width: METER_SIZE.0,
                height: METER_SIZE.1,
                depth_or_array_layers: 1,
            },
        );
    }
}
