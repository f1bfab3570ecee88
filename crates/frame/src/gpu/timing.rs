//! GPU time of a piece of work from timestamp queries (benchmarks): the
//! time the GPU spent, without the CPU's submission and waiting.

use crate::gpu::context::GpuContext;
use crate::gpu::transfer::map_read;
use crate::Result;

/// Two timestamps, around a render pass or around a whole encoder.
pub struct GpuTimer {
    query_set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
    period_ns: f64,
    /// Whether timestamps can be written between passes
    /// (`TIMESTAMP_QUERY_INSIDE_ENCODERS`).
    pub inside_encoders: bool,
}

impl GpuTimer {
    /// `None` if the adapter has no timestamp queries.
    pub fn new(ctx: &GpuContext) -> Option<Self> {
        if !ctx.timestamps {
            return None;
        }
        let device = &ctx.device;
        let query_set = device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("aresky timer"),
            ty: wgpu::QueryType::Timestamp,
            count: 2,
        });
        let buffer = |usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("aresky timer"),
                size: 16,
                usage,
                mapped_at_creation: false,
            })
        };
        Some(GpuTimer {
            query_set,
            resolve: buffer(wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC),
            readback: buffer(wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ),
            period_ns: ctx.queue.get_timestamp_period() as f64,
            inside_encoders: ctx
                .device
                .features()
                .contains(wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS),
        })
    }

    /// Timestamps at the start and end of one render pass.
    pub fn render_pass_writes(&self) -> wgpu::RenderPassTimestampWrites<'_> {
        wgpu::RenderPassTimestampWrites {
            query_set: &self.query_set,
            beginning_of_pass_write_index: Some(0),
            end_of_pass_write_index: Some(1),
        }
    }

    /// Timestamp `index` (0: start, 1: end) between passes; needs
    /// `inside_encoders`.
    pub fn write(&self, encoder: &mut wgpu::CommandEncoder, index: u32) {
        encoder.write_timestamp(&self.query_set, index);
    }

    /// Resolves the two timestamps; call at the end of the timed encoder.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.resolve_query_set(&self.query_set, 0..2, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.readback, 0, 16);
    }

    /// Milliseconds between the two timestamps (after the work is submitted).
    pub fn read_ms(&self, device: &wgpu::Device) -> Result<f64> {
        let bytes = map_read(device, &self.readback)?;
        let ticks: &[u64] = bytemuck::cast_slice(&bytes);
        Ok(ticks[1].wrapping_sub(ticks[0]) as f64 * self.period_ns * 1e-6)
    }
}
