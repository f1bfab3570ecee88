//! Where the terrain and the atmosphere run: the CPU (ray marcher and
//! composite) or a GPU (raster and pass), chosen once per program.

use crate::Result;
use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_frame::GpuContext;
use aresky_gpu::{AtmospherePass, GpuAtmosphere, PassConfig};

/// What the user asked for.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum DeviceChoice {
    /// A GPU adapter if there is one that is not a CPU driver (lavapipe is
    /// slower than the CPU path), else the CPU.
    Auto,
    Gpu,
    Cpu,
}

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
    pub fn choose(
        choice: DeviceChoice,
        model: &AtmosphereModel,
        cpu_threads: usize,
    ) -> Result<(Self, String)> {
        let cpu = |why: String| {
            (
                Backend::Cpu,
                format!("atmosphere pass on the CPU ({cpu_threads} threads){why}"),
            )
        };
        if choice == DeviceChoice::Cpu {
            return Ok(cpu(String::new()));
        }
        match GpuContext::new() {
            Ok(ctx) => {
                let is_cpu_driver =
                    ctx.adapter_info.device_type == aresky_frame::wgpu::DeviceType::Cpu;
                if choice == DeviceChoice::Auto && is_cpu_driver {
                    return Ok(cpu(format!(
                        "; the only adapter, {}, is a CPU driver (slower than the CPU path)",
                        ctx.describe()
                    )));
                }
                let line = format!("atmosphere pass on the GPU: {}", ctx.describe());
                Ok((Backend::Gpu(Box::new(GpuBackend::new(ctx, model)?)), line))
            }
            Err(e) if choice == DeviceChoice::Auto => Ok(cpu(format!(": {e}"))),
            Err(e) => Err(crate::Error::Input(format!("--device gpu: {e}"))),
        }
    }
}
