//! Where the terrain and the atmosphere run: the CPU (ray marcher and
//! composite) or a GPU (raster and pass), chosen once per program.

use crate::Result;
use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_composite::CompositeSettings;
use aresky_frame::gpu::timing::GpuTimer;
use aresky_frame::wgpu;
use aresky_frame::GpuContext;
use aresky_gpu::{AtmospherePass, GpuAtmosphere, PassConfig, PassInputs};
use aresky_model::Device;
use aresky_scene::clipmap::gpu::TerrainDraw;
use aresky_scene::raster::GpuTerrainFrame;
use aresky_scene::PlacedCamera;

/// The GPU side: the device, the atmosphere's tables in textures and the
/// pass built for them.
pub struct GpuBackend {
    pub ctx: GpuContext,
    pub atmosphere: GpuAtmosphere,
    pub pass: AtmospherePass,
}

impl GpuBackend {
    /// Uploads `model`'s tables to `ctx` and builds the pass for them.
    pub fn new(ctx: GpuContext, model: &AtmosphereModel) -> Result<Self> {
        let atmosphere = GpuAtmosphere::upload(&ctx.device, &ctx.queue, model)?;
        Self::from_atmosphere(ctx, atmosphere)
    }

    /// Records one frame: the `terrain` drawn into `targets` as `camera`
    /// sees it, then the atmosphere over them into `output` (a view
    /// of an rgba32float texture of the targets' size), linear radiance.
    pub fn encode_frame(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        terrain: &TerrainDraw,
        camera: &PlacedCamera,
        settings: &CompositeSettings,
        targets: &GpuTerrainFrame,
        output: &wgpu::TextureView,
    ) -> Result<()> {
        self.encode_frame_timed(encoder, terrain, camera, settings, targets, output, None)
    }

    /// [`Self::encode_frame`] with GPU timestamps around the terrain and
    /// around the atmosphere pass (timers that write inside encoders).
    #[allow(clippy::too_many_arguments)]
    pub fn encode_frame_timed(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        terrain: &TerrainDraw,
        camera: &PlacedCamera,
        settings: &CompositeSettings,
        targets: &GpuTerrainFrame,
        output: &wgpu::TextureView,
        timers: Option<(&GpuTimer, &GpuTimer)>,
    ) -> Result<()> {
        if let Some((t, _)) = timers {
            t.write(encoder, 0);
        }
        terrain.encode(&self.ctx.queue, encoder, camera, targets);
        if let Some((t, p)) = timers {
            t.write(encoder, 1);
            p.write(encoder, 0);
        }
        self.pass.encode(
            encoder,
            &PassInputs {
                color: &targets.color,
                depth: &targets.depth,
                normals: Some(&targets.normals),
                camera: camera.frame,
                planet: crate::planet::PLANET,
                settings: *settings,
            },
            output,
        )?;
        if let Some((t, p)) = timers {
            p.write(encoder, 1);
            t.resolve(encoder);
            p.resolve(encoder);
        }
        Ok(())
    }

    /// The backend over tables already on `ctx`'s device (computed there by
    /// `GpuPrecomputer`).
    pub fn from_atmosphere(ctx: GpuContext, atmosphere: GpuAtmosphere) -> Result<Self> {
        let pass = AtmospherePass::new(&ctx.device, &atmosphere, PassConfig::default())?;
        Ok(GpuBackend {
            ctx,
            atmosphere,
            pass,
        })
    }

    /// Replaces the tables (a new atmosphere or dust load), keeping the
    /// device.
    pub fn set_atmosphere(&mut self, atmosphere: GpuAtmosphere) -> Result<()> {
        self.pass = AtmospherePass::new(&self.ctx.device, &atmosphere, PassConfig::default())?;
        self.atmosphere = atmosphere;
        Ok(())
    }
}

pub enum Backend {
    Cpu,
    Gpu(Box<GpuBackend>),
}

impl Backend {
    /// The backend for `choice`, and a line saying what was chosen and why.
    /// `frame`: the largest frame (width, height in pixels) it will
    /// render; a GPU that cannot hold it is an error for `Gpu` and passed
    /// over for `Auto`.
    pub fn choose(
        choice: Device,
        model: &AtmosphereModel,
        cpu_threads: usize,
        frame: (usize, usize),
    ) -> Result<(Self, String)> {
        let cpu = |why: String| {
            (
                Backend::Cpu,
                format!("atmosphere pass on the CPU ({cpu_threads} threads){why}"),
            )
        };
        if choice == Device::Cpu {
            return Ok(cpu(String::new()));
        }
        match GpuContext::new() {
            Ok(ctx) => {
                if let Err(e) = ctx.check_frame_size(frame.0, frame.1) {
                    if choice == Device::Auto {
                        return Ok(cpu(format!(
                            "; the frame is beyond the GPU's limits ({e}), {}",
                            ctx.describe()
                        )));
                    }
                    return Err(crate::Error::Input(format!("--device gpu: {e}")));
                }
                let is_cpu_driver = ctx.is_cpu_driver();
                if choice == Device::Auto && is_cpu_driver {
                    return Ok(cpu(format!(
                        "; the only adapter, {}, is a CPU driver (slower than the CPU path)",
                        ctx.describe()
                    )));
                }
                let line = format!("atmosphere pass on the GPU: {}", ctx.describe());
                Ok((Backend::Gpu(Box::new(GpuBackend::new(ctx, model)?)), line))
            }
            Err(e) if choice == Device::Auto => Ok(cpu(format!(": {e}"))),
            Err(e) => Err(crate::Error::Input(format!("--device gpu: {e}"))),
        }
    }
}
