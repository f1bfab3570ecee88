//! The radiance of the previous scattering order, as seen along a ray: the
//! source of the next order's scattering density and irradiance.

use crate::evaluate::LOG_FLOOR;
use crate::params::AtmosphereParameters;
use crate::physics::phase::rayleigh_phase;
use crate::tables::grid::{shadow_weight, MuSNuWeights, RMuWeights};
use crate::tables::parameterization::ScatteringGrid;
use crate::tables::Table4D;
use glam::DVec3;

pub enum PreviousOrder<'a> {
    /// Order 1: Rayleigh and Mie tables without their phase functions.
    Single {
        rayleigh: &'a Table4D,
        mie: &'a Table4D,
    },
    /// Order ≥ 2: radiance of that order (phase functions included).
    Multiple(&'a Table4D),
}

impl PreviousOrder<'_> {
    /// Radiance (W m⁻² sr⁻¹ nm⁻¹) arriving at radius r from direction (μ, ν).
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn radiance(
        &self,
        params: &AtmosphereParameters,
        grid: &ScatteringGrid,
        r: f64,
        mu: f64,
        mu_s: f64,
        nu: f64,
        intersects_ground: bool,
    ) -> DVec3 {
        let rm = grid.r_mu_weights(r, mu, intersects_ground);
        let sn = grid.mu_s_nu_weights(mu, mu_s, nu);
        self.radiance_at(params, &rm, &sn, mu_s, nu)
    }

    /// [`Self::radiance`] with the lookup's weights already computed (they
    /// serve every wavelength group).
    #[inline]
    pub fn radiance_at(
        &self,
        params: &AtmosphereParameters,
        rm: &RMuWeights,
        sn: &MuSNuWeights,
        mu_s: f64,
        nu: f64,
    ) -> DVec3 {
        // Geometric in μs and ν under a low sun, as the render-time
        // lookups: the light of a low sun's sunlit air falls steeply with
        // both in the planet's shadow, where linear interpolation would
        // over-light the next order (`Table4D::sample_in_mu_s_nu`).
        let geometric = shadow_weight(mu_s);
        let sample = |t: &Table4D| t.sample_in_mu_s_nu(rm, sn, LOG_FLOOR, geometric);
        match self {
            PreviousOrder::Single { rayleigh, mie } => {
                sample(rayleigh) * rayleigh_phase(nu) + sample(mie) * params.mie_phase(nu)
            }
            PreviousOrder::Multiple(t) => sample(t),
        }
    }
}
