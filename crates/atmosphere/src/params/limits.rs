//! The ranges of atmosphere parameters that are accepted. Outside them the
//! tables' parameterisation, the quadratures or f32 storage break down, so
//! a file or preset there is refused with the key named (`docs/limits.md`
//! lists them).

/// Smallest ground radius, metres (a 1 km body).
pub const MIN_RADIUS_M: f64 = 1.0e3;
/// Largest ground or top radius, metres (a million kilometres: past any
/// planet; beyond it r² loses the altitude in f64 ray geometry).
pub const MAX_RADIUS_M: f64 = 1.0e9;
/// Thinnest atmosphere (top − bottom radius), metres.
pub const MIN_THICKNESS_M: f64 = 1.0;
/// Largest scattering, extinction or absorption coefficient at density 1,
/// m⁻¹ (an optical depth of one per metre; air is ~1e-5).
pub const MAX_COEFFICIENT_PER_M: f64 = 1.0;
/// Largest solar irradiance, W m⁻² nm⁻¹ (the Sun gives ~2 at Earth).
pub const MAX_SOLAR_IRRADIANCE: f64 = 1.0e6;
/// The most layers a density profile may have on the CPU: every layer
/// costs each optical-depth integral a pass over the ray (0.18 s of
/// precomputation per layer); real profiles have one to four, and the GPU's
/// precomputation takes four.
pub const MAX_DENSITY_LAYERS: usize = 16;
/// Largest real part n of a dust refractive index (minerals are 1.3–3).
pub const MAX_REAL_INDEX: f64 = 10.0;
/// Largest imaginary part k of a dust refractive index (Martian dust is
/// ≤ 0.01, soot 0.7, metals ≲ 10). The logarithmic-derivative recurrence
/// starts above |m|x, so time and memory grow with k: 1e4 took 21 s.
pub const MAX_IMAGINARY_INDEX: f64 = 10.0;
/// Smallest angular radius of the sun, radians (the Sun seen from 1000 AU
/// is 4.6e-6): the sun disc's radiance, irradiance / (π α²), stays finite
/// in f32.
pub const MIN_SUN_ANGULAR_RADIUS_RAD: f64 = 1.0e-6;
/// Largest dust optical depth (the 2018 global storm peaked near 11 at
/// Opportunity's site; beyond 20 the scattering orders converge too
/// slowly for the tables to be trusted).
pub const MAX_DUST_OPTICAL_DEPTH: f64 = 20.0;
