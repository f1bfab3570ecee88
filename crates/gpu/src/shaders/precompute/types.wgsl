// The precomputation's uniform (precompute::uniforms::PrecomputeUniform;
// layout derived with encase, checked by the reflection test).

// The last members are sized to 16 bytes so that uniform arrays of layers
// and of profiles have strides that are multiples of 16 (32 and 144 bytes).
struct DensityLayer {
    width_m: f32,
    exp_term: f32,
    exp_scale_per_m: f32,
    linear_term_per_m: f32,
    @size(16) constant_term: f32,
}

struct DensityProfile {
    layers: array<DensityLayer, MAX_LAYERS>,
    @size(16) layer_count: u32,
}

struct Precompute {
    // m⁻¹ per channel.
    rayleigh_scattering: vec4<f32>,
    mie_scattering: vec4<f32>,
    mie_extinction: vec4<f32>,
    absorption_extinction: vec4<f32>,
    // path::ExtinctionEnvelope: Rayleigh, Mie, absorption coefficients.
    ladder_largest: vec4<f32>,
    ladder_smallest: vec4<f32>,
    // The per-channel factors of an accumulation (1, or the tail's).
    scale: vec4<f32>,
    // Rayleigh, Mie, absorption (no layers: absent).
    profiles: array<DensityProfile, 3>,
    // RayQuadrature::levels_m, 4 per entry.
    levels: array<vec4<f32>, LEVEL_VEC4S>,
    // Gauss–Legendre rule: x = node on [−1, 1], y = weight.
    rule: array<vec4<f32>, MAX_RULE>,
    level_count: u32,
    rule_order: u32,
    max_segment_m: f32,
    // Scattering order being computed (≥ 2 for the density).
    order: u32,
    density_polar: u32,
    density_azimuth: u32,
    irradiance_polar: u32,
    irradiance_azimuth: u32,
    // View nodes of the phase kernels (PhaseKernels::view_count).
    kernel_views: u32,
    // ScatteringGrid::texel_mu_s of every μs index, 4 per entry.
    mu_s_texels: array<vec4<f32>, MU_S_VEC4S>,
}
