// Bind group 0: the atmosphere's uniform, tables and sampler
// (tables::GpuAtmosphere::bind_group_layout).

@group(0) @binding(0) var<uniform> atmosphere: Atmosphere;
// Optical depth to the top boundary: x = μ, y = r.
@group(0) @binding(1) var optical_depth_texture: texture_2d<f32>;
// Sky irradiance: x = μs, y = r.
@group(0) @binding(2) var irradiance_texture: texture_2d<f32>;
// 4D tables in 3D textures: x = μs·Nν + ν, y = μ, z = r.
@group(0) @binding(3) var scattering_texture: texture_3d<f32>;
@group(0) @binding(4) var single_mie_scattering_texture: texture_3d<f32>;
// ln p of a tabulated phase function at u = sin(θ/2) = i / (n − 1).
@group(0) @binding(5) var<storage, read> phase_table: array<vec4<f32>>;
// Bilinear where the device filters rgba32float (HARDWARE_FILTERING).
@group(0) @binding(6) var table_sampler: sampler;
// The medium the ray quadrature integrates through (atmosphere/path.wgsl).
@group(0) @binding(7) var<uniform> medium: Medium;
// The Mie part of orders ≥ 2 ÷ its shape K (tables::MieQuotient), and K on
// atmosphere.mie_quotient_points angles θ_i = π i / (n − 1).
@group(0) @binding(8) var mie_quotient_texture: texture_3d<f32>;
@group(0) @binding(9) var<storage, read> mie_quotient_shape: array<vec4<f32>>;

// The constants PI, LOG_FLOOR, HORIZON_BAND_MU, LIFT_MARGIN_M,
// MAX_LIFT_FRACTION, IRRADIANCE_MU_S_MIN, SHADOW_WEIGHT_MU_S,
// MU_S_ANGLE_WEIGHT and the PHASE_* codes come from their Rust definitions
// (aresky_gpu::tables::atmosphere_prelude).

// Set by the pass: read the scattering tables with one bilinear sample in
// (μ, ν) per (r, μs) texel pair instead of four loads. The precomputation
// keeps exact texel loads.
override HARDWARE_FILTERING: bool = false;
