//! The constants of the precomputation's shaders: the WGSL `Precompute`
//! struct (densities, extinction, quadrature levels and rule) from an
//! atmosphere and its settings.

use crate::{Error, Result};
use aresky_atmosphere::params::density::DensityProfile;
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::path::ExtinctionEnvelope;
use aresky_atmosphere::precompute::quadrature::RayQuadrature;
use aresky_atmosphere::precompute::scattering_density::PhaseKernels;
use aresky_atmosphere::precompute::{scattering_grid, PrecomputeSettings};
use aresky_frame::gpu::layout::{ShaderType, Vec4f};
use bytemuck::Zeroable;

const MAX_LAYERS: usize = 4;
const MAX_LEVELS: usize = 32;
const MAX_RULE: usize = 16;
pub(super) const MAX_POLAR: usize = 64;
pub(super) const MAX_MODES: usize = 32;
/// μs texels the constants hold (`tables::MAX_SCATTERING_AXES`).
const MAX_MU_S: usize = aresky_atmosphere::tables::MAX_SCATTERING_AXES[2];

/// The uniforms' array sizes and the density's largest quadrature, as the
/// shader's constants.
pub(super) fn array_sizes() -> aresky_frame::gpu::prelude::Prelude {
    aresky_frame::gpu::prelude::Prelude::new()
        .u32("MAX_LAYERS", MAX_LAYERS as u32)
        .u32("LEVEL_VEC4S", (MAX_LEVELS / 4) as u32)
        .u32("MAX_RULE", MAX_RULE as u32)
        .u32("MU_S_VEC4S", (MAX_MU_S / 4) as u32)
        .u32("MAX_POLAR", MAX_POLAR as u32)
        .u32("MAX_MODES", MAX_MODES as u32)
}

/// The WGSL `DensityLayer`.
#[derive(Debug, Clone, Copy, Zeroable, ShaderType)]
struct LayerUniform {
    width_m: f32,
    exp_term: f32,
    exp_scale_per_m: f32,
    linear_term_per_m: f32,
    /// Sized as the WGSL's `@size(16)`, so that a uniform array of layers
    /// has a stride that is a multiple of 16 (32 bytes).
    #[shader(size(16))]
    constant_term: f32,
}

/// The WGSL `DensityProfile`.
#[derive(Debug, Clone, Copy, Zeroable, ShaderType)]
struct ProfileUniform {
    layers: [LayerUniform; MAX_LAYERS],
    /// Sized as the WGSL's `@size(16)` (the profiles' stride: 144 bytes).
    #[shader(size(16))]
    layer_count: u32,
}

/// The WGSL `Precompute` struct.
#[derive(Debug, Clone, Copy, Zeroable, ShaderType)]
pub(super) struct PrecomputeUniform {
    rayleigh_scattering: Vec4f,
    mie_scattering: Vec4f,
    mie_extinction: Vec4f,
    absorption_extinction: Vec4f,
    ladder_largest: Vec4f,
    ladder_smallest: Vec4f,
    /// The per-channel factors of an accumulation (1, or the tail's).
    scale: Vec4f,
    profiles: [ProfileUniform; 3],
    levels: [Vec4f; MAX_LEVELS / 4],
    rule: [Vec4f; MAX_RULE],
    level_count: u32,
    rule_order: u32,
    max_segment_m: f32,
    order: u32,
    density_polar: u32,
    density_azimuth: u32,
    irradiance_polar: u32,
    irradiance_azimuth: u32,
    /// View nodes of the phase kernels (`PhaseKernels::view_count`).
    kernel_views: u32,
    /// `ScatteringGrid::texel_mu_s` of every μs index, 4 per entry.
    mu_s_texels: [Vec4f; MAX_MU_S / 4],
}

fn v4(v: glam::DVec3) -> Vec4f {
    Vec4f([v.x as f32, v.y as f32, v.z as f32, 0.0])
}

fn profile_uniform(p: Option<&DensityProfile>, what: &str) -> Result<ProfileUniform> {
    let mut u = ProfileUniform::zeroed();
    let Some(p) = p else { return Ok(u) };
    if p.layers.len() > MAX_LAYERS {
        return Err(Error::input(
            format!("{what} density"),
            format!(
                "has {} layers; the GPU takes at most {MAX_LAYERS}",
                p.layers.len()
            ),
        ));
    }
    for (o, l) in u.layers.iter_mut().zip(&p.layers) {
        *o = LayerUniform {
            width_m: l.width_m as f32,
            exp_term: l.exp_term as f32,
            exp_scale_per_m: l.exp_scale_per_m as f32,
            linear_term_per_m: l.linear_term_per_m as f32,
            constant_term: l.constant_term as f32,
        };
    }
    u.layer_count = p.layers.len() as u32;
    Ok(u)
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

    pub(super) fn new(
        p: &AtmosphereParameters,
        quad: &RayQuadrature,
        envelope: &ExtinctionEnvelope,
        settings: &PrecomputeSettings,
        order: u32,
    ) -> Result<Self> {
        let levels = quad.levels_m();
        if levels.len() > MAX_LEVELS {
            return Err(Error::input(
                "atmosphere",
                format!(
                    "needs {} quadrature levels; the GPU takes at most {MAX_LEVELS}",
                    levels.len()
                ),
            ));
        }
        let (x, w) = quad.rule();
        if x.len() > MAX_RULE {
            return Err(Error::input(
                "gauss order",
                format!("{} points; the GPU takes at most {MAX_RULE}", x.len()),
            ));
        }
        let mut u = PrecomputeUniform::zeroed();
        u.rayleigh_scattering = v4(p.rayleigh_scattering_per_m());
        u.mie_scattering = v4(p.mie_scattering_per_m());
        u.mie_extinction = v4(p
            .mie
            .as_ref()
            .map_or(glam::DVec3::ZERO, |m| m.extinction_per_m));
        u.absorption_extinction = v4(p
            .absorption
            .as_ref()
            .map_or(glam::DVec3::ZERO, |a| a.extinction_per_m));
        u.ladder_largest = v4(envelope.largest_per_m);
        u.ladder_smallest = v4(envelope.smallest_per_m);
        u.profiles = [
            profile_uniform(p.rayleigh.as_ref().map(|c| &c.density), "rayleigh")?,
            profile_uniform(p.mie.as_ref().map(|c| &c.density), "mie")?,
            profile_uniform(p.absorption.as_ref().map(|c| &c.density), "absorption")?,
        ];
        for (i, l) in levels.iter().enumerate() {
            u.levels[i / 4][i % 4] = *l as f32;
        }
        for (i, (x, w)) in x.iter().zip(w).enumerate() {
            u.rule[i] = Vec4f([*x as f32, *w as f32, 0.0, 0.0]);
        }
        u.level_count = levels.len() as u32;
        u.rule_order = x.len() as u32;
        u.max_segment_m = quad.max_segment_m() as f32;
        u.order = order;
        u.density_polar = settings.density.polar as u32;
        u.density_azimuth = settings.density.azimuth as u32;
        u.irradiance_polar = settings.irradiance_polar as u32;
        u.irradiance_azimuth = settings.irradiance_azimuth as u32;
        u.scale = Vec4f([1.0; 4]);
        u.kernel_views = PhaseKernels::view_count(&settings.density) as u32;
        let grid = scattering_grid(p, &settings.resolution);
        for i in 0..settings.resolution.scattering_mu_s.min(MAX_MU_S) {
            u.mu_s_texels[i / 4][i % 4] = grid.texel_mu_s(i) as f32;
        }
        Ok(u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use aresky_frame::gpu::reflect::check_layout;
    use aresky_frame::layout_of;

    /// The precomputation's uniforms have the shader's layout (naga's
    /// reflection of the composed shader).
    #[test]
    fn precompute_uniforms_match_the_shader() {
        let source = super::super::precompute_wgsl();
        let layer = layout_of!(LayerUniform {
            width_m,
            exp_term,
            exp_scale_per_m,
            linear_term_per_m,
            constant_term,
        });
        check_layout(&layer, &source, "DensityLayer");
        let profile = layout_of!(ProfileUniform {
            layers,
            layer_count
        });
        check_layout(&profile, &source, "DensityProfile");
        let precompute = layout_of!(PrecomputeUniform {
            rayleigh_scattering,
            mie_scattering,
            mie_extinction,
            absorption_extinction,
            ladder_largest,
            ladder_smallest,
            scale,
            profiles,
            levels,
            rule,
            level_count,
            rule_order,
            max_segment_m,
            order,
            density_polar,
            density_azimuth,
            irradiance_polar,
            irradiance_azimuth,
            kernel_views,
            mu_s_texels,
        });
        check_layout(&precompute, &source, "Precompute");
    }
}
