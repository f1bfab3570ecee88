//! Dust described physically: a size distribution and a complex refractive
//! index, with the optical depth as the parameter. Mie theory gives the
//! extinction, scattering and phase function per channel; the optical depth
//! at the reference wavelength sets the column amount.

use super::{DensityProfile, MieComponent};
use crate::physics::mie::{mie_ensemble_cached, phase_grid_u, SizeDistribution};
use crate::physics::phase::{PhaseFunction, TabulatedPhase};
use glam::DVec3;
use num_complex::Complex64;
use rayon::prelude::*;
use std::sync::Arc;

/// A refractive index m = n + ik tabulated against wavelength (linear
/// interpolation; no extrapolation).
#[derive(Debug, Clone, PartialEq)]
pub struct RefractiveIndexTable {
    /// Name of a built-in table, if it is one (kept for files).
    pub name: Option<String>,
    pub wavelengths_nm: Vec<f64>,
    pub n: Vec<f64>,
    pub k: Vec<f64>,
}

impl RefractiveIndexTable {
    /// Martian dust, Wolff et al. 2009 (as tabulated in public Mie data; see
    /// the reference facts).
    pub fn wolff_2009() -> Self {
        RefractiveIndexTable {
            name: Some("wolff-2009".into()),
            wavelengths_nm: vec![
                263.0, 350.0, 440.0, 500.0, 550.0, 600.0, 670.0, 750.0, 880.0, 1000.0,
            ],
            n: vec![
                1.488, 1.495, 1.499, 1.500, 1.500, 1.499, 1.497, 1.496, 1.495, 1.494,
            ],
            k: vec![
                1.33e-2, 1.15e-2, 7.7e-3, 5.5e-3, 3.6e-3, 1.8e-3, 1.06e-3, 1.0e-3, 1.29e-3, 1.74e-3,
            ],
        }
    }

    pub fn named(name: &str) -> Option<Self> {
        (name == "wolff-2009").then(Self::wolff_2009)
    }

    /// m at `wavelength_nm`, or None outside the table.
    pub fn at(&self, wavelength_nm: f64) -> Option<Complex64> {
        let w = &self.wavelengths_nm;
        if wavelength_nm < w[0] || wavelength_nm > *w.last()? {
            return None;
        }
        let j = w
            .partition_point(|&x| x <= wavelength_nm)
            .clamp(1, w.len() - 1);
        let f = (wavelength_nm - w[j - 1]) / (w[j] - w[j - 1]);
        Some(Complex64::new(
            self.n[j - 1] + (self.n[j] - self.n[j - 1]) * f,
            self.k[j - 1] + (self.k[j] - self.k[j - 1]) * f,
        ))
    }
}

/// Optical properties of the dust for a unit optical depth.
#[derive(Debug, Clone, PartialEq)]
pub struct DustOptics {
    /// Extinction and scattering coefficients at density 1 for τ = 1, m⁻¹.
    pub extinction_per_m: DVec3,
    pub scattering_per_m: DVec3,
    /// Single-scattering albedo, asymmetry parameter and Q_ext per channel.
    pub single_scattering_albedo: DVec3,
    pub asymmetry: DVec3,
    pub q_ext: DVec3,
    pub phase: PhaseFunction,
}

/// The `[dust]` description and its optics.
#[derive(Debug, Clone, PartialEq)]
pub struct DustComponent {
    /// Vertical optical depth, ground to top, at the reference wavelength.
    pub optical_depth: f64,
    pub reference_wavelength_nm: f64,
    pub size_distribution: SizeDistribution,
    pub refractive_index: RefractiveIndexTable,
    pub density: DensityProfile,
    pub optics: Arc<DustOptics>,
}

/// Quadrature points over radius for the Mie average.
pub const MIE_RADII: usize = 600;

/// ∫ ρ(h) dh from the ground to `thickness_m`, m (fine trapezoid).
pub(crate) fn column_length_m(density: &DensityProfile, thickness_m: f64) -> f64 {
    let n = 20_000;
    (0..=n)
        .map(|i| {
            let w = if i == 0 || i == n { 0.5 } else { 1.0 };
            w * density.density(thickness_m * i as f64 / n as f64)
        })
        .sum::<f64>()
        * thickness_m
        / n as f64
}

impl DustOptics {
    /// Mie theory at the channel wavelengths and the reference wavelength;
    /// coefficients normalised so the column's optical depth at the
    /// reference wavelength is 1. Callers check that the refractive index
    /// covers all wavelengths.
    pub fn compute(
        wavelengths_nm: DVec3,
        reference_wavelength_nm: f64,
        dist: &SizeDistribution,
        index: &RefractiveIndexTable,
        density: &DensityProfile,
        thickness_m: f64,
    ) -> Self {
        let points = crate::physics::phase::TABULATED_PHASE_POINTS;
        let waves = [
            wavelengths_nm.x,
            wavelengths_nm.y,
            wavelengths_nm.z,
            reference_wavelength_nm,
        ];
        let ens: Vec<_> = waves
            .par_iter()
            .map(|&w| {
                mie_ensemble_cached(
                    dist,
                    w * 1e-9,
                    index.at(w).expect("index covers wavelength"),
                    MIE_RADII,
                    points,
                )
            })
            .collect();
        // Number density at density 1 giving τ = 1 at the reference.
        let n0 = 1.0 / (ens[3].c_ext_m2 * column_length_m(density, thickness_m));
        let ch = |f: &dyn Fn(usize) -> f64| DVec3::new(f(0), f(1), f(2));
        let angles_deg: Vec<f64> = phase_grid_u(points)
            .iter()
            .map(|u| (2.0 * u.asin()).to_degrees())
            .collect();
        let values: Vec<[f64; 3]> = (0..points)
            .map(|j| [ens[0].phase[j], ens[1].phase[j], ens[2].phase[j]].map(|v| v.max(1e-300)))
            .collect();
        DustOptics {
            extinction_per_m: ch(&|i| n0 * ens[i].c_ext_m2),
            scattering_per_m: ch(&|i| n0 * ens[i].c_sca_m2),
            single_scattering_albedo: ch(&|i| ens[i].single_scattering_albedo),
            asymmetry: ch(&|i| ens[i].g),
            q_ext: ch(&|i| ens[i].q_ext),
            phase: PhaseFunction::Tabulated(Arc::new(TabulatedPhase::new(angles_deg, values))),
        }
    }
}

impl DustComponent {
    /// Dust for an atmosphere with channel `wavelengths_nm` and a shell
    /// `thickness_m` thick (runs Mie theory). Inputs are validated when the
    /// atmosphere is (file rules: τ ≥ 0, r_eff > 0, index covering all
    /// wavelengths); this panics if the index does not cover them.
    pub fn new(
        optical_depth: f64,
        reference_wavelength_nm: f64,
        size_distribution: SizeDistribution,
        refractive_index: RefractiveIndexTable,
        density: DensityProfile,
        wavelengths_nm: DVec3,
        thickness_m: f64,
    ) -> Self {
        let optics = DustOptics::compute(
            wavelengths_nm,
            reference_wavelength_nm,
            &size_distribution,
            &refractive_index,
            &density,
            thickness_m,
        );
        DustComponent {
            optical_depth,
            reference_wavelength_nm,
            size_distribution,
            refractive_index,
            density,
            optics: Arc::new(optics),
        }
    }

    /// The aerosol component the tables are computed from.
    pub fn mie_component(&self) -> MieComponent {
        MieComponent {
            scattering_per_m: self.optics.scattering_per_m * self.optical_depth,
            extinction_per_m: self.optics.extinction_per_m * self.optical_depth,
            phase: self.optics.phase.clone(),
            density: self.density.clone(),
        }
    }
}
