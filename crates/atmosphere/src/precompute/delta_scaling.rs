//! δ-M scaling of a sharply forward-peaked aerosol phase function for the
//! multiple-scattering orders (Wiscombe 1977), with single scattering kept
//! exact (the TMS idea of Nakajima & Tanaka 1988).
//!
//! The scattering density samples incoming light on cells π/polar wide.
//! Dust's diffraction peak (a few degrees) is narrower: point-sampling the
//! aureole it makes in the incoming field mis-counts its energy, and over the
//! ten to twenty orders a dusty Mars needs the error compounds (diffuse light
//! exceeding the incoming sunlight). So for orders ≥ 2 the part of the
//! phase function above its value at θ_c (1.25–2 cells by the column's
//! optical depth, `DensityQuadrature::truncation_angle`) is treated as not
//! scattered at all — a fraction f of scattering that continues forward:
//!
//! p* = min(p, p(θ_c)) / (1 − f),  β_s* = (1 − f) β_s,  β_e* = β_e − f β_s,
//!
//! while single scattering, the sun's aureole and the direct sun use the
//! true phase function and extinction.

use super::scattering_density::DensityQuadrature;
use crate::params::{AtmosphereParameters, MieComponent};
use crate::physics::phase::{PhaseFunction, TabulatedPhase, TABULATED_PHASE_POINTS};
use glam::DVec3;
use std::f64::consts::PI;
use std::sync::Arc;

/// A channel whose truncation would be smaller than this is left alone, so
/// that the orders keep their classic meaning where the grid resolves the
/// phase function: at the default 3.5° Earth's Cornette–Shanks g = 0.8 has
/// f = 0.24 %, the paper's Mars g = 0.76 0.12 %, Martian dust 2.3–9.1 %
/// (every channel truncated). The choice is per channel, so that it does
/// not depend on how the wavelengths are grouped in threes.
pub const MIN_TRUNCATION: f64 = 0.01;

/// The flat-topped phase function and the truncated fraction f per
/// channel, each channel cut at its own angle `theta_c` (radians; 0 leaves
/// the channel whole).
pub fn truncate_phase(phase: &PhaseFunction, theta_c: DVec3) -> (PhaseFunction, DVec3) {
    let n = TABULATED_PHASE_POINTS;
    let cap = DVec3::from_array(std::array::from_fn(|c| {
        if theta_c[c] > 0.0 {
            phase.evaluate(theta_c[c].cos())[c]
        } else {
            f64::INFINITY
        }
    }));
    let mut values = Vec::with_capacity(n);
    let mut angles = Vec::with_capacity(n);
    let mut kept = DVec3::ZERO;
    for i in 0..n {
        let u = i as f64 / (n - 1) as f64;
        let nu = 1.0 - 2.0 * u * u;
        let p = phase.evaluate(nu).min(cap).max(DVec3::splat(1e-300));
        // ∫ p dω = ∫ p(u) 8πu du, trapezoid.
        let w = if i == 0 || i == n - 1 { 0.5 } else { 1.0 };
        kept += p * (w * 8.0 * PI * u / (n - 1) as f64);
        angles.push((2.0 * u.asin()).to_degrees());
        values.push(p.to_array());
    }
    // A whole channel keeps its coefficient exactly, whatever the
    // trapezoid's error.
    let cut = theta_c.cmpgt(DVec3::ZERO);
    let f = DVec3::select(cut, (DVec3::ONE - kept).max(DVec3::ZERO), DVec3::ZERO);
    (
        PhaseFunction::Tabulated(Arc::new(TabulatedPhase::new(angles, values))),
        f,
    )
}

/// The channels worth truncating at `theta_c` (radians, per channel): their
/// angles (0 for a channel left whole, f < [`MIN_TRUNCATION`]), the
/// flat-topped phase function and f, as [`truncate_phase`] gives them.
fn truncation(phase: &PhaseFunction, theta_c: DVec3) -> (DVec3, PhaseFunction, DVec3) {
    let (cut, f) = truncate_phase(phase, theta_c);
    let worth = f.cmpge(DVec3::splat(MIN_TRUNCATION));
    let angles = DVec3::select(worth, theta_c, DVec3::ZERO);
    // Again only if some channel is to be left whole (dust: none is).
    if worth.all() || !worth.any() {
        return (angles, cut, f);
    }
    let (cut, f) = truncate_phase(phase, angles);
    (angles, cut, f)
}

/// The atmosphere the orders ≥ 2 are computed in, or None if its aerosols
/// have no peak narrower than `theta_c` (radians, per channel) worth
/// truncating in any channel.
pub fn delta_scaled(params: &AtmosphereParameters, theta_c: DVec3) -> Option<AtmosphereParameters> {
    let mie = params.mie.as_ref()?;
    let (angles, phase, f) = truncation(&mie.phase, theta_c);
    if angles == DVec3::ZERO {
        return None;
    }
    let mut scaled = params.clone();
    scaled.dust = None;
    scaled.mie = Some(MieComponent {
        scattering_per_m: mie.scattering_per_m * (DVec3::ONE - f),
        extinction_per_m: mie.extinction_per_m - mie.scattering_per_m * f,
        phase,
        density: mie.density.clone(),
    });
    Some(scaled)
}

/// θ_c per channel (radians) by the channel's own aerosol column, so that
/// neither the grouping of the wavelengths nor the GPU, which computes the
/// groups one by one, changes a wavelength's truncation.
pub fn column_angles(params: &AtmosphereParameters, q: &DensityQuadrature) -> DVec3 {
    let tau = params.aerosol_scattering_optical_depth();
    DVec3::from_array(tau.to_array().map(|t| q.truncation_angle(t)))
}

/// The angle θ_c (radians) at which the order chain truncates each
/// channel's aerosol peak for density quadrature `q` (its column's optical
/// depth decides, `DensityQuadrature::truncation_angle`), 0 where it
/// leaves the channel whole: the forward peak as the tables see it.
pub fn truncation_angles(params: &AtmosphereParameters, q: &DensityQuadrature) -> DVec3 {
    let Some(mie) = params.mie.as_ref() else {
        return DVec3::ZERO;
    };
    truncation(&mie.phase, column_angles(params, q)).0
}

/// 1 − f per channel: the share of the aerosol scattering coefficient the
/// scaled atmosphere `chain` keeps (1 where `params` has none).
pub fn kept_fraction(params: &AtmosphereParameters, chain: &AtmosphereParameters) -> DVec3 {
    let kept = chain.mie_scattering_per_m() / params.mie_scattering_per_m();
    DVec3::select(kept.is_finite_mask(), kept, DVec3::ONE)
}
