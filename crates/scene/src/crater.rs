//! A crater's profile, the one shape every crater of the terrain has: the
//! catalogue's craters (`terrain`) and the procedural field's
//! (`crater_field`).

/// A crater's profile, wherever it lies: what [`crater_shape`] needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CraterShape {
    pub radius_m: f64,
    pub depth_m: f64,
    pub rim_m: f64,
}

/// Radius of the simple-to-complex transition on Mars, m (D ≈ 7 km,
/// Garvin et al. 2003): larger craters have a flat floor and a central
/// peak.
const COMPLEX_RADIUS_M: f64 = 3500.0;

/// Height offset of crater `c` at `x` radii from its centre: a parabolic
/// bowl, or for complex craters a flat floor (inner half) with a central
/// peak of ~half the depth, then the rim and its ejecta blanket falling
/// off as x⁻³ (McGetchin et al. 1973), tapered to 0 at four radii.
pub(crate) fn crater_shape(c: &CraterShape, x: f64) -> f64 {
    if x > 4.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return c.rim_m * x.powi(-3) * (1.0 - ((x - 1.0) / 3.0).powi(2));
    }
    if c.radius_m < COMPLEX_RADIUS_M {
        // Parabolic bowl from −depth at the centre to the rim crest.
        return -c.depth_m + (c.depth_m + c.rim_m) * x * x;
    }
    let wall = ((x - 0.5) / 0.5).max(0.0);
    let peak = 0.5 * c.depth_m * (-(x / 0.12).powi(2)).exp();
    -c.depth_m + (c.depth_m + c.rim_m) * wall * wall + peak
}
