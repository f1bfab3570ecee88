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
    // Scattering table sizes (r, μ, μs, ν).
    scattering_dims: vec4<u32>,
    // Transmittance (μ, r) and irradiance (μs, r) table sizes.
    table_dims: vec4<u32>,
}
