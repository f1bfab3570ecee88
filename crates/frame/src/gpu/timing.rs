//! GPU time of a piece of work from timestamp queries: the time the GPU
//! spent, without the CPU's submission and waiting. Read back waited for
//! (benchmarks) or without waiting (a frame loop: [`GpuTimer::try_read_ms`]).

use crate::gpu::context::GpuContext;
use crate::gpu::readback::Readback;
use crate::Result;

/// Two timestamps, around a render pass or around a whole encoder.
pub struct GpuTimer {
    query_set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: Readback,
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
        Some(GpuTimer {
            query_set,
            resolve: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("aresky timer"),
                size: 16,
                usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            }),
            readback: Readback::new(device, 16, "aresky timer read-back"),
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

    /// Resolves the two timestamps; call at the end of the timed encoder,
    /// and only while [`GpuTimer::is_free`].
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.resolve_query_set(&self.query_set, 0..2, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, self.readback.buffer(), 0, 16);
    }

    /// Whether the timer may time new work (no read of it is under way).
    pub fn is_free(&self) -> bool {
        self.readback.is_free()
    }

    fn ms(&self, bytes: &[u8]) -> f64 {
        let ticks: &[u64] = bytemuck::cast_slice(bytes);
        ticks[1].wrapping_sub(ticks[0]) as f64 * self.period_ns * 1e-6
    }

    /// Milliseconds between the two timestamps (after the work is
    /// submitted), waited for.
    pub fn read_ms(&self, device: &wgpu::Device) -> Result<f64> {
        Ok(self.ms(&self.readback.take_now(device)?))
    }

    /// Asks for the time of the work just submitted, for
    /// [`GpuTimer::try_read_ms`].
    pub fn request(&self) {
        self.readback.request();
    }

    /// The requested time once the GPU has it, without waiting.
    pub fn try_read_ms(&self, device: &wgpu::Device) -> Result<Option<f64>> {
        Ok(self.readback.try_take(device)?.map(|b| self.ms(&b)))
    }
}
