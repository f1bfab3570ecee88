// The precomputation's uniform (precompute::uniforms::PrecomputeUniform;
// layout derived with encase, checked by the reflection test). The medium
// its steps integrate through is group 0's (atmosphere/types.wgsl).

struct Precompute {
    // The per-channel factors of an accumulation (1, or the tail's).
    scale: vec4<f32>,
    // Scattering order being computed (≥ 2 for the density).
    order: u32,
    density_polar: u32,
    density_azimuth: u32,
    irradiance_polar: u32,
    irradiance_azimuth: u32,
    // ScatteringGrid::texel_mu_s of every μs index, 4 per entry.
    mu_s_texels: array<vec4<f32>, MU_S_VEC4S>,
}
