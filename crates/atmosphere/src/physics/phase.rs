//! Phase functions, normalised so that ∫ p dω = 1 over the sphere (units sr⁻¹).
//! `nu` is the cosine of the scattering angle (1 = forward).

use glam::DVec3;
use std::f64::consts::PI;

/// Rayleigh phase function (paper eq. 2): p(ν) = 3/(16π) (1 + ν²).
pub fn rayleigh_phase(nu: f64) -> f64 {
    3.0 / (16.0 * PI) * (1.0 + nu * nu)
}

/// Cornette–Shanks phase function (paper eq. 5):
/// p(ν) = 3/(8π) (1 − g²)(1 + ν²) / ((2 + g²)(1 + g² − 2gν)^{3/2}).
pub fn cornette_shanks_phase(g: f64, nu: f64) -> f64 {
    let k = 3.0 / (8.0 * PI) * (1.0 - g * g) / (2.0 + g * g);
    let denom = (1.0 + g * g - 2.0 * g * nu).max(1e-300);
    k * (1.0 + nu * nu) / (denom * denom.sqrt())
}

/// Henyey–Greenstein phase function: p(ν) = (1 − g²) / (4π (1 + g² − 2gν)^{3/2}).
pub fn henyey_greenstein_phase(g: f64, nu: f64) -> f64 {
    let denom = (1.0 + g * g - 2.0 * g * nu).max(1e-300);
    (1.0 - g * g) / (4.0 * PI * denom * denom.sqrt())
}

/// The aerosol ("Mie") phase function of an atmosphere, one per channel.
#[derive(Debug, Clone, PartialEq)]
pub enum PhaseFunction {
    /// Cornette–Shanks with an asymmetry parameter per channel.
    CornetteShanks { g: DVec3 },
    /// Henyey–Greenstein with an asymmetry parameter per channel.
    HenyeyGreenstein { g: DVec3 },
}

impl PhaseFunction {
    /// Phase function value per channel, sr⁻¹, at scattering cosine `nu`.
    pub fn evaluate(&self, nu: f64) -> DVec3 {
        match self {
            PhaseFunction::CornetteShanks { g } => DVec3::new(
                cornette_shanks_phase(g.x, nu),
                cornette_shanks_phase(g.y, nu),
                cornette_shanks_phase(g.z, nu),
            ),
            PhaseFunction::HenyeyGreenstein { g } => DVec3::new(
                henyey_greenstein_phase(g.x, nu),
                henyey_greenstein_phase(g.y, nu),
                henyey_greenstein_phase(g.z, nu),
            ),
        }
    }

    /// Whether all channels have the same phase function.
    pub fn is_channel_independent(&self) -> bool {
        match self {
            PhaseFunction::CornetteShanks { g } | PhaseFunction::HenyeyGreenstein { g } => {
                g.x == g.y && g.y == g.z
            }
        }
    }

    /// A short name of the model, as in the atmosphere file.
    pub fn model_name(&self) -> &'static str {
        match self {
            PhaseFunction::CornetteShanks { .. } => "cornette-shanks",
            PhaseFunction::HenyeyGreenstein { .. } => "henyey-greenstein",
        }
    }
}
