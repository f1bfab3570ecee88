//! The constants of the precomputation's steps: the WGSL `Precompute`
//! struct (the order, the accumulation's factors, the density and
//! irradiance quadratures, the μs texels) from an atmosphere and its
//! settings. The medium the steps integrate through is group 0's
//! (`crate::medium`).

use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::{scattering_grid, PrecomputeSettings};
use aresky_frame::gpu::layout::{ShaderType, Vec4f};
use bytemuck::Zeroable;

pub(super) const MAX_POLAR: usize = 128;
pub(super) const MAX_MODES: usize = 64;
/// μs texels the constants hold (`tables::MAX_SCATTERING_AXES`).
const MAX_MU_S: usize = aresky_atmosphere::tables::MAX_SCATTERING_AXES[2];

/// The uniform's array sizes and the density's largest quadrature, as the
/// shader's constants.
pub(super) fn array_sizes() -> aresky_frame::gpu::prelude::Prelude {
    aresky_frame::gpu::prelude::Prelude::new()
        .u32("MU_S_VEC4S", (MAX_MU_S / 4) as u32)
        .u32("MAX_POLAR", MAX_POLAR as u32)
        .u32("MAX_MODES", MAX_MODES as u32)
}

/// The WGSL `Precompute` struct.
#[derive(Debug, Clone, Copy, Zeroable, ShaderType)]
pub(super) struct PrecomputeUniform {
    /// The per-channel factors of an accumulation (1, or the tail's).
    scale: Vec4f,
    order: u32,
    density_polar: u32,
    density_azimuth: u32,
    irradiance_polar: u32,
    irradiance_azimuth: u32,
    /// `ScatteringGrid::texel_mu_s` of every μs index, 4 per entry.
    mu_s_texels: [Vec4f; MAX_MU_S / 4],
}

impl PrecomputeUniform {
    /// The same constants for another order (1: single, 2: reading single
    /// scattering, 3: reading a radiance).
    pub(super) fn with_order(mut self, order: u32) -> Self {
        self.order = order;
        self
    }

    /// The same constants with other per-channel accumulation factors.
    pub(super) fn with_scale(mut self, scale: [f32; 3]) -> Self {
        self.scale = Vec4f([scale[0], scale[1], scale[2], 0.0]);
        self
    }

    pub(super) fn new(p: &AtmosphereParameters, settings: &PrecomputeSettings, order: u32) -> Self {
        let mut u = PrecomputeUniform::zeroed();
        u.order = order;
        u.density_polar = settings.density.polar as u32;
        u.density_azimuth = settings.density.azimuth as u32;
        u.irradiance_polar = settings.irradiance_polar as u32;
        u.irradiance_azimuth = settings.irradiance_azimuth as u32;
        u.scale = Vec4f([1.0; 4]);
        let grid = scattering_grid(p, &settings.resolution);
        for i in 0..settings.resolution.scattering_mu_s.min(MAX_MU_S) {
            u.mu_s_texels[i / 4][i % 4] = grid.texel_mu_s(i) as f32;
        }
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use aresky_frame::gpu::reflect::check_layout;
    use aresky_frame::layout_of;

    /// The precomputation's uniform has the shader's layout (naga's
    /// reflection of the composed shader).
    #[test]
    fn precompute_uniform_matches_the_shader() {
        let source = super::super::precompute_wgsl();
        let precompute = layout_of!(PrecomputeUniform {
            scale,
            order,
            density_polar,
            density_azimuth,
            irradiance_polar,
            irradiance_azimuth,
            mu_s_texels,
        });
        check_layout(&precompute, &source, "Precompute");
    }
}
