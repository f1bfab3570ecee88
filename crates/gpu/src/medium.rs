//! The medium an atmosphere shader integrates through: the WGSL `Medium`
//! struct (scattering and extinction coefficients, density profiles, the
//! ray quadrature's levels and rule, the optical-depth ladder's
//! coefficients) in bind group 0, from an atmosphere, its quadrature and
//! its extinction envelope. The precomputation's steps and the evaluation's
//! integrated single scattering walk their rays with it
//! (`shaders/atmosphere/path.wgsl`).

use crate::{Error, Result};
use aresky_atmosphere::params::density::DensityProfile;
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::path::ExtinctionEnvelope;
use aresky_atmosphere::precompute::quadrature::RayQuadrature;
use aresky_frame::gpu::layout::{ShaderType, Vec4f};
use bytemuck::Zeroable;
use wgpu::util::DeviceExt;

const MAX_LAYERS: usize = 4;
const MAX_LEVELS: usize = 32;
const MAX_RULE: usize = 16;

/// `prelude` with the uniform's array sizes and the ray ladder's
/// constants (`precompute::path`).
pub(crate) fn with_medium_constants(
    prelude: aresky_frame::gpu::prelude::Prelude,
) -> aresky_frame::gpu::prelude::Prelude {
    use aresky_atmosphere::precompute::path::{
        FIRST_PIECE_OPTICAL_DEPTH, MAX_OPTICAL_PIECES, NEGLIGIBLE_OPTICAL_DEPTH,
    };
    prelude
        .u32("MAX_LAYERS", MAX_LAYERS as u32)
        .u32("LEVEL_VEC4S", (MAX_LEVELS / 4) as u32)
        .u32("MAX_RULE", MAX_RULE as u32)
        .f32("FIRST_PIECE_OPTICAL_DEPTH", FIRST_PIECE_OPTICAL_DEPTH)
        .f32("NEGLIGIBLE_OPTICAL_DEPTH", NEGLIGIBLE_OPTICAL_DEPTH)
        .u32("MAX_OPTICAL_PIECES", MAX_OPTICAL_PIECES as u32)
}

/// The WGSL `DensityLayer`.
#[derive(Debug, Clone, Copy, Zeroable, ShaderType)]
pub(crate) struct LayerUniform {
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
pub(crate) struct ProfileUniform {
    layers: [LayerUniform; MAX_LAYERS],
    /// Sized as the WGSL's `@size(16)` (the profiles' stride: 144 bytes).
    #[shader(size(16))]
    layer_count: u32,
}

/// The WGSL `Medium` struct.
#[derive(Debug, Clone, Copy, Zeroable, ShaderType)]
pub(crate) struct MediumUniform {
    rayleigh_scattering: Vec4f,
    mie_scattering: Vec4f,
    mie_extinction: Vec4f,
    absorption_extinction: Vec4f,
    ladder_largest: Vec4f,
    ladder_smallest: Vec4f,
    profiles: [ProfileUniform; 3],
    levels: [Vec4f; MAX_LEVELS / 4],
    rule: [Vec4f; MAX_RULE],
    level_count: u32,
    rule_order: u32,
    max_segment_m: f32,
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

impl MediumUniform {
    /// `p`'s medium walked with `quad`, its rays cut by `envelope`'s
    /// optical depths; an error where the GPU's arrays cannot hold it.
    pub(crate) fn new(
        p: &AtmosphereParameters,
        quad: &RayQuadrature,
        envelope: &ExtinctionEnvelope,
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
        let mut u = MediumUniform::zeroed();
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
        Ok(u)
    }

    /// The medium in a uniform buffer (binding 7 of group 0).
    pub(crate) fn buffer(&self, device: &wgpu::Device) -> wgpu::Buffer {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("aresky medium"),
            contents: &aresky_frame::gpu::layout::uniform_bytes(self),
            usage: wgpu::BufferUsages::UNIFORM,
        })
    }
}

/// The medium the evaluation walks `p` with: the precomputation's default
/// scattering rule and `p`'s own extinction, as
/// `aresky_atmosphere::evaluate::AtmosphereModel` does.
pub(crate) fn evaluation_medium(p: &AtmosphereParameters) -> Result<MediumUniform> {
    let order = aresky_atmosphere::precompute::PrecomputeSettings::default().scattering_gauss_order;
    MediumUniform::new(
        p,
        &RayQuadrature::new(p, order),
        &ExtinctionEnvelope::of(&[p]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use aresky_frame::gpu::reflect::check_layout;
    use aresky_frame::layout_of;

    /// The medium's uniforms have the shader's layout (naga's reflection
    /// of the atmosphere's shader).
    #[test]
    fn medium_uniforms_match_the_shader() {
        let source = format!(
            "{}\n@group(0) @binding(9) var<uniform> u: Medium;",
            crate::GpuAtmosphere::wgsl()
        );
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
        let medium = layout_of!(MediumUniform {
            rayleigh_scattering,
            mie_scattering,
            mie_extinction,
            absorption_extinction,
            ladder_largest,
            ladder_smallest,
            profiles,
            levels,
            rule,
            level_count,
            rule_order,
            max_segment_m,
        });
        check_layout(&medium, &source, "Medium");
    }
}
