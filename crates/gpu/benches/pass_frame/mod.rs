//! The frame both pass timings run (`benches/gpu.rs`'s `bench_pass` and
//! `examples/gpu_benchmark.rs`): a synthetic w × h view from 2 m above a
//! planet, uploaded once, and one pass over it timed.

use aresky_composite::synthetic::{sphere_frame, SphereFrameSpec, SyntheticFrame};
use aresky_composite::CompositeSettings;
use aresky_gpu::timing::GpuTimer;
use aresky_gpu::transfer::{output_texture, upload_depth, upload_rgb};
use aresky_gpu::{AtmospherePass, GpuContext, PassInputs};
use std::time::Instant;

pub type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;

/// The frame's inputs on the GPU and the texture the pass writes.
pub struct PassFrame {
    frame: SyntheticFrame,
    color: wgpu::Texture,
    depth: wgpu::Texture,
    _out: wgpu::Texture,
    view: wgpu::TextureView,
}

impl PassFrame {
    /// 2 m above the ground of a planet of `bottom_radius_m`, 5° down,
    /// terrain 30 m below the datum.
    pub fn new(ctx: &GpuContext, (w, h): (usize, usize), bottom_radius_m: f64) -> Result<Self> {
        let frame = sphere_frame(&SphereFrameSpec {
            altitude_m: 2.0,
            pitch_deg: -5.0,
            terrain_above_datum_m: -30.0,
            ..SphereFrameSpec::new(w, h, bottom_radius_m)
        });
        let color = upload_rgb(&ctx.device, &ctx.queue, w, h, &frame.color.data)?;
        let depth = upload_depth(&ctx.device, &ctx.queue, w, h, &frame.depth)?;
        let out = output_texture(&ctx.device, w as u32, h as u32);
        let view = out.create_view(&Default::default());
        Ok(PassFrame {
            frame,
            color,
            depth,
            _out: out,
            view,
        })
    }

    /// One pass over the frame, submitted and waited for: its wall-clock
    /// time and, with a `timer`, its GPU time (both ms).
    pub fn run(
        &self,
        ctx: &GpuContext,
        pass: &AtmospherePass,
        timer: Option<&GpuTimer>,
    ) -> Result<(f64, Option<f64>)> {
        let inputs = PassInputs {
            color: &self.color,
            depth: &self.depth,
            normals: None,
            camera: self.frame.camera,
            planet: self.frame.planet,
            settings: CompositeSettings::new(glam::DVec3::new(0.6, 0.2, 0.4)),
        };
        let t = Instant::now();
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        pass.encode_timed(
            &mut encoder,
            &inputs,
            &self.view,
            timer.map(|t| t.render_pass_writes()),
        )?;
        if let Some(tm) = timer {
            tm.resolve(&mut encoder);
        }
        ctx.queue.submit([encoder.finish()]);
        ctx.wait()?;
        let wall_ms = t.elapsed().as_secs_f64() * 1e3;
        let gpu_ms = timer.map(|tm| tm.read_ms(&ctx.device)).transpose()?;
        Ok((wall_ms, gpu_ms))
    }
}
