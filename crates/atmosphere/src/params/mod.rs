//! Atmosphere definitions: the physical parameters the tables are computed
//! from, their TOML file format ([`file`]) and the built-in presets
//! ([`presets`]).

pub mod density;
pub mod dust;
pub mod file;
pub mod limits;
pub mod presets;

pub use density::{DensityLayer, DensityProfile};

use crate::physics::geometry::Shell;
use crate::physics::phase::PhaseFunction;
use glam::DVec3;

/// Molecular (Rayleigh) scatterers: scattering only, Rayleigh phase function.
#[derive(Debug, Clone, PartialEq)]
pub struct RayleighComponent {
    /// Scattering coefficient at density 1, m⁻¹ per channel.
    pub scattering_per_m: DVec3,
    pub density: DensityProfile,
}

/// Aerosols ("Mie"): scattering and extinction, a per-channel phase function.
#[derive(Debug, Clone, PartialEq)]
pub struct MieComponent {
    /// Scattering coefficient at density 1, m⁻¹ per channel.
    pub scattering_per_m: DVec3,
    /// Extinction coefficient at density 1, m⁻¹ per channel (≥ scattering).
    pub extinction_per_m: DVec3,
    pub phase: PhaseFunction,
    pub density: DensityProfile,
}

/// Absorbers without scattering (e.g. ozone).
#[derive(Debug, Clone, PartialEq)]
pub struct AbsorptionComponent {
    /// Absorption coefficient at density 1, m⁻¹ per channel.
    pub extinction_per_m: DVec3,
    pub density: DensityProfile,
}

/// A complete, validated atmosphere definition. Channel order is the order of
/// `wavelengths_nm` (R, G, B: longest first).
#[derive(Debug, Clone, PartialEq)]
pub struct AtmosphereParameters {
    pub name: String,
    /// Radius of the ground sphere, metres.
    pub bottom_radius_m: f64,
    /// Radius of the top of the atmosphere, metres.
    pub top_radius_m: f64,
    /// Wavelength of each channel, nanometres.
    pub wavelengths_nm: DVec3,
    /// Solar irradiance at the top of the atmosphere, W m⁻² nm⁻¹.
    pub solar_irradiance: DVec3,
    /// Angular radius of the sun disc, radians.
    pub sun_angular_radius_rad: f64,
    /// Largest sun zenith angle the tables cover, degrees, in (90, 180].
    pub max_sun_zenith_angle_deg: f64,
    /// Lambertian ground albedo per channel, in [0, 1].
    pub ground_albedo: DVec3,
    pub rayleigh: Option<RayleighComponent>,
    /// Aerosols; derived from `dust` when that is given.
    pub mie: Option<MieComponent>,
    pub absorption: Option<AbsorptionComponent>,
    /// Aerosols described physically (Mie theory); sets `mie`.
    pub dust: Option<dust::DustComponent>,
}

impl AtmosphereParameters {
    /// The same atmosphere with another dust optical depth (at the dust's
    /// reference wavelength): only the column amount changes, so Mie theory
    /// is not rerun. No-op without dust.
    pub fn with_dust_optical_depth(&self, optical_depth: f64) -> Self {
        let mut p = self.clone();
        if let Some(d) = &mut p.dust {
            d.optical_depth = optical_depth;
            p.mie = Some(d.mie_component());
        }
        p
    }

    /// The same atmosphere over a ground `elevation_m` above this one's
    /// bottom (below it if negative): the tables then start at the site's
    /// real altitude while the density profiles keep their absolute
    /// altitudes, so the gas and dust column above the new ground is the
    /// one above that altitude (`DensityProfile::raised`). The top stays.
    /// `dust` is dropped: its optical depth describes the old column (set
    /// τ first with [`Self::with_dust_optical_depth`]).
    pub fn with_ground_elevation(&self, elevation_m: f64) -> crate::error::Result<Self> {
        let depth = self.top_radius_m - self.bottom_radius_m;
        if !(elevation_m.is_finite() && elevation_m < 0.5 * depth && elevation_m > -0.5 * depth) {
            return Err(crate::error::Error::invalid(
                "ground_elevation_m",
                format!(
                    "{elevation_m} m: must be finite and within ±{:.0} m (half the atmosphere's {depth:.0} m depth) of its bottom",
                    0.5 * depth
                ),
            ));
        }
        if elevation_m == 0.0 {
            return Ok(self.clone());
        }
        let mut p = self.clone();
        p.bottom_radius_m += elevation_m;
        if let Some(c) = &mut p.rayleigh {
            let (density, k) = c.density.raised(elevation_m);
            c.density = density;
            c.scattering_per_m *= k;
        }
        if let Some(c) = &mut p.mie {
            let (density, k) = c.density.raised(elevation_m);
            c.density = density;
            c.scattering_per_m *= k;
            c.extinction_per_m *= k;
        }
        if let Some(c) = &mut p.absorption {
            let (density, k) = c.density.raised(elevation_m);
            c.density = density;
            c.extinction_per_m *= k;
        }
        p.dust = None;
        Ok(p)
    }

    pub fn shell(&self) -> Shell {
        Shell {
            bottom_radius_m: self.bottom_radius_m,
            top_radius_m: self.top_radius_m,
        }
    }

    /// cos(max_sun_zenith_angle): the smallest μs in the tables.
    pub fn mu_s_min(&self) -> f64 {
        self.max_sun_zenith_angle_deg.to_radians().cos()
    }

    /// The aerosols' vertical scattering optical depth per channel, from
    /// the ground to the top (0 without aerosols).
    pub fn aerosol_scattering_optical_depth(&self) -> DVec3 {
        self.mie.as_ref().map_or(DVec3::ZERO, |m| {
            let column =
                dust::column_length_m(&m.density, self.top_radius_m - self.bottom_radius_m);
            m.scattering_per_m * column
        })
    }

    /// Rayleigh scattering coefficient (m⁻¹) at altitude `h_m`.
    pub fn rayleigh_scattering_at(&self, h_m: f64) -> DVec3 {
        self.rayleigh
            .as_ref()
            .map_or(DVec3::ZERO, |c| c.scattering_per_m * c.density.density(h_m))
    }

    /// Mie scattering coefficient (m⁻¹) at altitude `h_m`.
    pub fn mie_scattering_at(&self, h_m: f64) -> DVec3 {
        self.mie
            .as_ref()
            .map_or(DVec3::ZERO, |c| c.scattering_per_m * c.density.density(h_m))
    }

    /// Rayleigh density ratio at `h_m` (0 without Rayleigh scatterers).
    pub fn rayleigh_density(&self, h_m: f64) -> f64 {
        self.rayleigh
            .as_ref()
            .map_or(0.0, |c| c.density.density(h_m))
    }

    /// Mie density ratio at `h_m` (0 without aerosols).
    pub fn mie_density(&self, h_m: f64) -> f64 {
        self.mie.as_ref().map_or(0.0, |c| c.density.density(h_m))
    }

    pub fn rayleigh_scattering_per_m(&self) -> DVec3 {
        self.rayleigh
            .as_ref()
            .map_or(DVec3::ZERO, |c| c.scattering_per_m)
    }

    pub fn mie_scattering_per_m(&self) -> DVec3 {
        self.mie
            .as_ref()
            .map_or(DVec3::ZERO, |c| c.scattering_per_m)
    }

    /// Total extinction coefficient (m⁻¹) at altitude `h_m`: Rayleigh
    /// scattering + Mie extinction + absorption (Bruneton 2017 eq. for
    /// `ComputeOpticalLengthToTopAtmosphereBoundary`, per component).
    pub fn extinction_at(&self, h_m: f64) -> DVec3 {
        let mut e = self.rayleigh_scattering_at(h_m);
        if let Some(m) = &self.mie {
            e += m.extinction_per_m * m.density.density(h_m);
        }
        if let Some(a) = &self.absorption {
            e += a.extinction_per_m * a.density.density(h_m);
        }
        e
    }

    /// The aerosol phase function per channel at scattering cosine ν (sr⁻¹);
    /// zero without aerosols.
    pub fn mie_phase(&self, nu: f64) -> DVec3 {
        self.mie
            .as_ref()
            .map_or(DVec3::ZERO, |m| m.phase.evaluate(nu))
    }

    /// [`Self::mie_phase`] at a precomputed argument.
    #[inline]
    pub fn mie_phase_at(&self, arg: &crate::physics::phase::PhaseArgument) -> DVec3 {
        self.mie
            .as_ref()
            .map_or(DVec3::ZERO, |m| m.phase.evaluate_at(arg))
    }

    /// [`Self::mie_phase_at`] with tables interpolated linearly
    /// (`PhaseFunction::evaluate_linear_at`).
    #[inline]
    pub fn mie_phase_linear_at(&self, arg: &crate::physics::phase::PhaseArgument) -> DVec3 {
        self.mie
            .as_ref()
            .map_or(DVec3::ZERO, |m| m.phase.evaluate_linear_at(arg))
    }

    /// All density profiles of the atmosphere.
    pub fn profiles(&self) -> impl Iterator<Item = &DensityProfile> {
        self.rayleigh
            .iter()
            .map(|c| &c.density)
            .chain(self.mie.iter().map(|c| &c.density))
            .chain(self.absorption.iter().map(|c| &c.density))
    }

    /// Radiance of the sun disc, W m⁻² sr⁻¹ nm⁻¹, at the top of the
    /// atmosphere: irradiance / (π α²) for a uniform disc of angular radius α.
    pub fn solar_radiance(&self) -> DVec3 {
        self.solar_irradiance
            / (std::f64::consts::PI * self.sun_angular_radius_rad * self.sun_angular_radius_rad)
    }
}
