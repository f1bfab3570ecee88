//! The ranges of atmosphere parameters that are accepted. Outside them the
//! tables' parameterisation, the quadratures or f32 storage break down, so
//! a file or preset there is refused with the key named (README, "Known
//! limits", lists them).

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
