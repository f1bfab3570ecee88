//! An N-wavelength atmosphere with its tables: the groups' models side by
//! side, the spectrum of sky radiance along a ray and to a point, and its
//! CIE XYZ.

use super::{SpectralAtmosphere, Spectrum};
use crate::error::Result;
use crate::evaluate::AtmosphereModel;
use crate::physics::spectra::xyz_weights;
use crate::precompute::{precompute_groups, PrecomputeSettings};
use glam::DVec3;

/// A spectrum of radiance (W m⁻² sr⁻¹ nm⁻¹, one value per wavelength) and
/// of the transmittance of its path.
#[derive(Debug, Clone, PartialEq)]
pub struct SpectralSample {
    pub radiance: Spectrum,
    pub transmittance: Spectrum,
}

/// The groups' models of a [`SpectralAtmosphere`].
#[derive(Debug, Clone)]
pub struct SpectralModel {
    pub atmosphere: SpectralAtmosphere,
    pub groups: Vec<AtmosphereModel>,
    /// CIE 1931 XYZ weights of each wavelength's bin, nm.
    pub weights: Vec<[f64; 3]>,
}

impl SpectralModel {
    /// Precomputes every group with `settings` (the CPU order chain, all
    /// groups together: `precompute_groups`).
    pub fn precompute(
        atmosphere: SpectralAtmosphere,
        settings: &PrecomputeSettings,
    ) -> Result<Self> {
        let groups = precompute_groups(&atmosphere.groups, settings, &|_| {})?
            .into_iter()
            .zip(&atmosphere.groups)
            .map(|(t, p)| AtmosphereModel::new(p.clone(), t))
            .collect();
        Ok(Self::from_groups(atmosphere, groups))
    }

    /// The model of `atmosphere` from its groups' models (tables computed
    /// or loaded elsewhere, e.g. from a cache), in group order.
    pub fn from_groups(atmosphere: SpectralAtmosphere, groups: Vec<AtmosphereModel>) -> Self {
        let weights = xyz_weights(&atmosphere.wavelengths_nm);
        SpectralModel {
            atmosphere,
            groups,
            weights,
        }
    }

    /// Two per-channel quantities of every group, as two spectra.
    fn gather(
        &self,
        per_group: impl Fn(&AtmosphereModel) -> (DVec3, DVec3),
    ) -> (Spectrum, Spectrum) {
        let answers: Vec<(DVec3, DVec3)> = self.groups.iter().map(per_group).collect();
        let set = &self.atmosphere.wavelengths_nm;
        (
            set.from_groups(|g| answers[g].0),
            set.from_groups(|g| answers[g].1),
        )
    }

    fn sample(&self, per_group: impl Fn(&AtmosphereModel) -> (DVec3, DVec3)) -> SpectralSample {
        let (radiance, transmittance) = self.gather(per_group);
        SpectralSample {
            radiance,
            transmittance,
        }
    }

    /// [`AtmosphereModel::sky_radiance`] at every wavelength.
    pub fn sky_radiance(&self, camera: DVec3, view: DVec3, sun: DVec3) -> SpectralSample {
        self.sample(|m| {
            let s = m.sky_radiance(camera, view, sun);
            (s.radiance, s.transmittance)
        })
    }

    /// [`AtmosphereModel::sky_radiance_to_point`] at every wavelength.
    pub fn sky_radiance_to_point(&self, camera: DVec3, point: DVec3, sun: DVec3) -> SpectralSample {
        self.sample(|m| {
            let s = m.sky_radiance_to_point(camera, point, sun);
            (s.radiance, s.transmittance)
        })
    }

    /// [`AtmosphereModel::sun_and_sky_irradiance`] at every wavelength: the
    /// sun's and the sky's irradiance (W m⁻² nm⁻¹) on a surface at `point`
    /// with `normal`.
    pub fn sun_and_sky_irradiance(
        &self,
        point: DVec3,
        normal: DVec3,
        sun: DVec3,
    ) -> (Spectrum, Spectrum) {
        self.gather(|m| m.sun_and_sky_irradiance(point, normal, sun))
    }

    /// The sun's irradiance at the top of the atmosphere per wavelength,
    /// W m⁻² nm⁻¹.
    pub fn solar_irradiance(&self) -> Spectrum {
        self.atmosphere
            .spectrum(|g| self.atmosphere.groups[g].solar_irradiance)
    }

    /// CIE 1931 XYZ of a radiance spectrum, scaled so that a spectrum of 1
    /// W m⁻² sr⁻¹ nm⁻¹ at every wavelength has Y = 1 (the renderers'
    /// radiance scale); × [`SpectralModel::candela_per_unit`] gives cd m⁻².
    pub fn xyz(&self, spectrum: &[f64]) -> [f64; 3] {
        let norm: f64 = self.weights.iter().map(|w| w[1]).sum();
        let mut xyz = [0.0; 3];
        for (l, w) in spectrum.iter().zip(&self.weights) {
            for c in 0..3 {
                xyz[c] += l * w[c] / norm;
            }
        }
        xyz
    }

    /// Luminance (cd m⁻²) of Y = 1 in [`SpectralModel::xyz`]'s scale:
    /// 683 lm W⁻¹ × ∫ȳ dλ over the wavelengths' bins.
    pub fn candela_per_unit(&self) -> f64 {
        super::candela_per_unit(&self.atmosphere.wavelengths_nm)
    }
}
