//! Atmospheres at N wavelengths (a [`WavelengthSet`]; a quantity at them
//! is a [`Spectrum`]). The tables have three channels, so an N-wavelength
//! atmosphere is N/3 ordinary three-wavelength ones (groups, the last
//! padded by repeating its last wavelength), all precomputed by one order
//! chain; the spectrum of a quantity is the groups' values side by side
//! (the set's `from_groups`). Colour is the CIE 1931 2° integral of that spectrum
//! ([`crate::physics::spectra::xyz_weights`]), and Bruneton 2017's
//! precomputed luminance ([`luminance`]) folds the groups' tables into one
//! linear-sRGB table set that the renderers read as they read any other.

pub mod luminance;
pub mod model;
pub mod query;
pub mod spectrum;

pub use model::SpectralModel;
pub use spectrum::{Spectrum, WavelengthSet};

use crate::error::{Error, Result};
use crate::params::presets::{mars_at, MARS_MEAN_DISTANCE_AU};
use crate::params::AtmosphereParameters;
use crate::physics::rayleigh::{
    air_king_factor, air_refractive_index, co2_king_factor, co2_refractive_index,
    rayleigh_cross_section, REFERENCE_NUMBER_DENSITY_PER_M3,
};
use crate::physics::spectra::{bin_edges_nm, ozone_cross_section_m2, solar_irradiance_astm_g173};
use glam::DVec3;
use rayon::prelude::*;

/// The wavelengths of the spectral presets: 15 from 360 to 830 nm, as
/// Bruneton 2017 and CosmoScout VR sample the visible.
pub const SPECTRAL_WAVELENGTHS: usize = 15;

/// `n` wavelengths evenly spaced from 360 to 830 nm (ascending).
pub fn visible_wavelengths_nm(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 360.0 + 470.0 * i as f64 / (n.max(2) - 1) as f64)
        .collect()
}

/// Luminance (cd m⁻²) of Y = 1 in the spectral renderers' scale (a
/// spectrum of 1 W m⁻² sr⁻¹ nm⁻¹ at every wavelength has Y = 1): 683 lm W⁻¹
/// × ∫ȳ dλ over the bins of `wavelengths_nm`.
pub fn candela_per_unit(wavelengths_nm: &[f64]) -> f64 {
    crate::physics::spectra::MAX_LUMINOUS_EFFICACY_LM_PER_W
        * crate::physics::spectra::xyz_weights(wavelengths_nm)
            .iter()
            .map(|w| w[1])
            .sum::<f64>()
}

/// An atmosphere at `wavelengths_nm` (ascending), as three-wavelength
/// groups.
#[derive(Debug, Clone)]
pub struct SpectralAtmosphere {
    pub name: String,
    pub wavelengths_nm: WavelengthSet,
    /// Group g holds wavelengths 3g, 3g + 1, 3g + 2 (channel order: longest
    /// first, as every atmosphere); the last group repeats its last
    /// wavelength where N is not a multiple of 3.
    pub groups: Vec<AtmosphereParameters>,
    /// The atmosphere at 680, 550 and 440 nm: the transmittance, sun and
    /// phase functions of the precomputed-luminance tables.
    pub representative: AtmosphereParameters,
}

impl SpectralAtmosphere {
    /// Every group and the representative over a ground `elevation_m`
    /// above the datum ([`AtmosphereParameters::with_ground_elevation`]).
    pub fn with_ground_elevation(mut self, elevation_m: f64) -> Result<Self> {
        for g in self.groups.iter_mut().chain([&mut self.representative]) {
            *g = g.with_ground_elevation(elevation_m)?;
        }
        Ok(self)
    }

    /// The atmosphere `make` builds for each triple of wavelengths (nm, in
    /// channel order) with each wavelength's bin-mean solar irradiance
    /// (W m⁻² nm⁻¹, from `solar(lo, hi)` over the bin around it).
    pub fn new(
        name: &str,
        wavelengths_nm: Vec<f64>,
        solar: impl Fn(f64, f64) -> f64 + Sync,
        make: impl Fn(DVec3, DVec3) -> AtmosphereParameters + Sync,
    ) -> Result<Self> {
        let wavelengths_nm = WavelengthSet::new(wavelengths_nm)?;
        let n = wavelengths_nm.len();
        let edges = bin_edges_nm(&wavelengths_nm);
        let irradiance: Vec<f64> = (0..n).map(|i| solar(edges[i], edges[i + 1])).collect();
        let irradiance = Spectrum::from(irradiance);
        // The representative wavelengths' sun, from their own 20 nm bins.
        let rep = DVec3::new(680.0, 550.0, 440.0);
        let rep_solar = rep.to_array().map(|w| solar(w - 10.0, w + 10.0));
        let (groups, representative) = rayon::join(
            || {
                (0..wavelengths_nm.group_count())
                    .into_par_iter()
                    .map(|g| {
                        make(
                            wavelengths_nm.group_nm(g),
                            wavelengths_nm.group_of(&irradiance, g),
                        )
                    })
                    .collect()
            },
            || make(rep, DVec3::from_array(rep_solar)),
        );
        Ok(SpectralAtmosphere {
            name: name.into(),
            wavelengths_nm,
            groups,
            representative,
        })
    }

    /// The physically based Mars of [`crate::params::presets::mars_with_dust`]
    /// at `wavelengths_nm`: CO₂ Rayleigh cross-sections from its refractive
    /// index and King factor (Sneep & Ubachs 2005), dust from Mie theory
    /// at each wavelength, the ASTM G173 extraterrestrial spectrum over each
    /// bin at the mean Sun–Mars distance, and the albedo of bright dusty
    /// ground interpolated in wavelength.
    pub fn mars(name: &str, optical_depth: f64, wavelengths_nm: Vec<f64>) -> Result<Self> {
        let sun = solar_irradiance_astm_g173();
        let d2 = MARS_MEAN_DISTANCE_AU * MARS_MEAN_DISTANCE_AU;
        Self::new(
            name,
            wavelengths_nm,
            |lo, hi| sun.bin_mean(lo, hi) / d2,
            |w, solar| {
                let co2 = gas_cross_sections_m2(w, co2_refractive_index, co2_king_factor);
                let albedo = w.to_array().map(mars_ground_albedo);
                mars_at(
                    name,
                    optical_depth,
                    w,
                    DVec3::from_array(co2),
                    solar,
                    DVec3::from_array(albedo),
                )
            },
        )
    }

    /// Earth at `wavelengths_nm`: the geometry, density profiles, grey
    /// aerosols (Ångström α = 0) and 300 DU ozone layer of the
    /// three-wavelength `earth` preset, with air's Rayleigh cross-sections
    /// from its refractive index and King factor (Peck & Reeder 1972,
    /// Bates 1984; Bodhaine et al. 1999 eqs. 2–6) at the standard
    /// atmosphere's sea-level number density, ozone's cross-sections
    /// averaged over each wavelength's bin, and the ASTM G173
    /// extraterrestrial spectrum at 1 AU over each bin.
    pub fn earth(name: &str, wavelengths_nm: Vec<f64>) -> Result<Self> {
        let sun = solar_irradiance_astm_g173();
        let ozone = ozone_cross_section_m2();
        let edges = bin_edges_nm(&wavelengths_nm);
        let bin_of = |nm: f64| {
            let i = wavelengths_nm.iter().position(|&w| w == nm);
            // The representative wavelengths have 20 nm bins of their own.
            i.map_or((nm - 10.0, nm + 10.0), |i| (edges[i], edges[i + 1]))
        };
        let base = crate::params::presets::earth();
        let peak_ozone_per_m3 = crate::params::presets::EARTH_OZONE_PEAK_NUMBER_DENSITY_PER_M3;
        Self::new(
            name,
            wavelengths_nm.clone(),
            |lo, hi| sun.bin_mean(lo, hi),
            |w, solar| {
                let air = gas_cross_sections_m2(w, air_refractive_index, air_king_factor)
                    .map(|s| s * REFERENCE_NUMBER_DENSITY_PER_M3);
                let o3 = w.to_array().map(|nm| {
                    let (lo, hi) = bin_of(nm);
                    ozone.bin_mean(lo, hi) * peak_ozone_per_m3
                });
                let mut p = base.clone();
                p.name = name.into();
                p.wavelengths_nm = w;
                p.solar_irradiance = solar;
                if let Some(r) = p.rayleigh.as_mut() {
                    r.scattering_per_m = DVec3::from_array(air);
                }
                if let Some(a) = p.absorption.as_mut() {
                    a.extinction_per_m = DVec3::from_array(o3);
                }
                p
            },
        )
    }

    /// The spectral form of `params` at `wavelengths_nm`, for the
    /// atmospheres that have one: the physically based Mars presets (any
    /// dust optical depth). Others are known at three wavelengths only.
    pub fn of(params: &AtmosphereParameters, wavelengths_nm: Vec<f64>) -> Result<Self> {
        if is_spectral_earth(params) {
            return Self::earth(&params.name, wavelengths_nm);
        }
        match spectral_mars_optical_depth(params) {
            Some(tau) => Self::mars(&params.name, tau, wavelengths_nm),
            _ => Err(Error::invalid(
                "wavelengths",
                format!(
                    "atmosphere `{}` is defined at three wavelengths only; the spectral ones are earth, mars, mars-clear, mars-dusty and mars-dust-storm",
                    params.name
                ),
            )),
        }
    }

    /// The same atmosphere with another dust optical depth (Mie theory is
    /// not rerun).
    pub fn with_dust_optical_depth(&self, optical_depth: f64) -> Self {
        SpectralAtmosphere {
            groups: self
                .groups
                .iter()
                .map(|g| g.with_dust_optical_depth(optical_depth))
                .collect(),
            representative: self.representative.with_dust_optical_depth(optical_depth),
            ..self.clone()
        }
    }

    /// A per-channel quantity of each group, as a spectrum (one value per
    /// wavelength).
    pub fn spectrum(&self, per_group: impl Fn(usize) -> DVec3) -> Spectrum {
        self.wavelengths_nm.from_groups(per_group)
    }
}

/// Rayleigh cross-sections (m², `rayleigh_cross_section`) of a gas at the
/// wavelengths `w` (nm) from its refractive index and King factor (both
/// functions of the wavelength in metres, at the reference number density).
fn gas_cross_sections_m2(
    w: DVec3,
    refractive_index: fn(f64) -> f64,
    king_factor: fn(f64) -> f64,
) -> [f64; 3] {
    w.to_array().map(|nm| {
        let m = nm * 1e-9;
        rayleigh_cross_section(
            refractive_index(m),
            REFERENCE_NUMBER_DENSITY_PER_M3,
            m,
            king_factor(m),
        )
    })
}

/// The dust optical depth of `params` if it is a physically based Mars
/// preset (at any optical depth), whose spectral form is known.
fn spectral_mars_optical_depth(params: &AtmosphereParameters) -> Option<f64> {
    let tau = params.dust.as_ref()?.optical_depth;
    let p = crate::params::presets::preset(&params.name)?;
    (p.dust.is_some() && p.with_dust_optical_depth(tau) == *params).then_some(tau)
}

/// Whether `params` is the `earth` preset, whose spectral form is known.
fn is_spectral_earth(params: &AtmosphereParameters) -> bool {
    params.name == "earth" && *params == crate::params::presets::earth()
}

/// Whether [`SpectralAtmosphere::of`] knows a spectral form of `params`.
pub fn has_spectral_form(params: &AtmosphereParameters) -> bool {
    is_spectral_earth(params) || spectral_mars_optical_depth(params).is_some()
}

/// Albedo of bright dusty Martian ground at `wavelength_nm`: linear between
/// 0.06 at 360 nm, 0.10 at 440, 0.20 at 550, 0.30 at 680 and 0.33 at 830
/// nm (the three-wavelength presets' 0.10/0.20/0.30, with the flattening of
/// bright-region spectra in the near infrared); approximate.
pub fn mars_ground_albedo(wavelength_nm: f64) -> f64 {
    const POINTS: [(f64, f64); 5] = [
        (360.0, 0.06),
        (440.0, 0.10),
        (550.0, 0.20),
        (680.0, 0.30),
        (830.0, 0.33),
    ];
    let w = wavelength_nm.clamp(POINTS[0].0, POINTS[4].0);
    let j = POINTS.partition_point(|p| p.0 < w).clamp(1, 4);
    let ((x0, y0), (x1, y1)) = (POINTS[j - 1], POINTS[j]);
    y0 + (y1 - y0) * (w - x0) / (x1 - x0)
}
