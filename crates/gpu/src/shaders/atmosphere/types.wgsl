// The atmosphere's uniform (tables::GpuAtmosphere::uniform; its layout is
// derived in Rust with encase and checked by the reflection test).

struct Atmosphere {
    solar_irradiance: vec4<f32>,
    solar_radiance: vec4<f32>,
    ground_albedo: vec4<f32>,
    // Asymmetry parameter per channel (Cornette–Shanks, Henyey–Greenstein;
    // the two-term phase function's g1).
    mie_phase_g: vec4<f32>,
    // The two-term phase function's g2 and first lobe's weight α.
    mie_phase_g2: vec4<f32>,
    mie_phase_alpha: vec4<f32>,
    bottom_radius: f32,
    top_radius: f32,
    mu_s_min: f32,
    sun_angular_radius: f32,
    // A PHASE_* code (tables::PhaseCode).
    mie_phase_model: u32,
    phase_points: u32,
    // 1 where the scattering tables hold multiple scattering alone and
    // single scattering is integrated per ray (atmosphere/single.wgsl).
    single_integrated: u32,
    // Angles of mie_quotient_shape, 0 where mie_quotient_texture is not
    // read (tables::MieQuotient; with single_integrated only).
    mie_quotient_points: u32,
    // Scattering table sizes (r, μ, μs, ν).
    scattering_dims: vec4<u32>,
    // Transmittance (μ, r) and irradiance (μs, r) table sizes.
    table_dims: vec4<u32>,
}

// The medium (medium::MediumUniform; layout derived with encase, checked by
// the reflection test): what the ray quadrature of atmosphere/path.wgsl
// integrates through.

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

struct Medium {
    // m⁻¹ per channel.
    rayleigh_scattering: vec4<f32>,
    mie_scattering: vec4<f32>,
    mie_extinction: vec4<f32>,
    absorption_extinction: vec4<f32>,
    // path::ExtinctionEnvelope: Rayleigh, Mie, absorption coefficients.
    ladder_largest: vec4<f32>,
    ladder_smallest: vec4<f32>,
    // Rayleigh, Mie, absorption (no layers: absent).
    profiles: array<DensityProfile, 3>,
    // RayQuadrature::levels_m, 4 per entry.
    levels: array<vec4<f32>, LEVEL_VEC4S>,
    // Gauss–Legendre rule: x = node on [−1, 1], y = weight.
    rule: array<vec4<f32>, MAX_RULE>,
    level_count: u32,
    rule_order: u32,
    max_segment_m: f32,
}
