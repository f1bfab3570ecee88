//! Built-in atmospheres, usable by name wherever a file is accepted. Each is
//! also shipped as a TOML file under `atmospheres/` (a test holds them equal).

use super::dust::{DustComponent, RefractiveIndexTable};
use super::file::load_atmosphere_file;
use super::{
    AbsorptionComponent, AtmosphereParameters, DensityLayer, DensityProfile, MieComponent,
    RayleighComponent,
};
use crate::error::{Error, Result};
use crate::physics::mie::SizeDistribution;
use crate::physics::phase::PhaseFunction;
use glam::DVec3;
use std::path::Path;

/// Names accepted by [`preset`].
pub const PRESET_NAMES: &[&str] = &[
    "earth",
    "earth-rgb",
    "mars-collienne",
    "mars",
    "mars-clear",
    "mars-dusty",
    "mars-dust-storm",
];

/// Boltzmann constant, J K⁻¹.
const BOLTZMANN_J_PER_K: f64 = 1.380_649e-23;

/// Mean Sun–Mars distance, astronomical units (semi-major axis).
pub const MARS_MEAN_DISTANCE_AU: f64 = 1.523_679;

/// Ozone's peak number density, m⁻³: 300 Dobson units (2.687e20
/// molecules m⁻² each) spread over the tent profile's equivalent width of
/// 15 km.
pub const EARTH_OZONE_PEAK_NUMBER_DENSITY_PER_M3: f64 = 300.0 * 2.687e20 / 15000.0;

/// Earth as in Bruneton's 2017 demo (reference facts): Rayleigh
/// 1.24062e-6 λ[µm]⁻⁴ m⁻¹ with H = 8 km, Mie extinction 4.44e-6 m⁻¹
/// (scattering 0.9 of it) with H = 1.2 km and Cornette–Shanks g = 0.8, and a
/// 300 DU ozone layer (tent profile 10–25–40 km). Constant solar spectrum
/// 1.5 W m⁻² nm⁻¹ (the demo's option).
pub fn earth() -> AtmosphereParameters {
    let wavelengths = DVec3::new(680.0, 550.0, 440.0);
    let rayleigh = DVec3::new(5.802e-6, 13.558e-6, 33.1e-6);
    let mie_extinction = 5.328e-3 / 1200.0;
    let ozone_peak_number_density = EARTH_OZONE_PEAK_NUMBER_DENSITY_PER_M3;
    let ozone_cross_section_m2 = DVec3::new(1.209e-25, 3.5e-25, 1.582e-26);
    AtmosphereParameters {
        name: "earth".into(),
        bottom_radius_m: 6_360_000.0,
        top_radius_m: 6_420_000.0,
        wavelengths_nm: wavelengths,
        solar_irradiance: DVec3::splat(1.5),
        sun_angular_radius_rad: 0.00935 / 2.0,
        max_sun_zenith_angle_deg: 120.0,
        ground_albedo: DVec3::splat(0.1),
        rayleigh: Some(RayleighComponent {
            scattering_per_m: rayleigh,
            density: DensityProfile::new(vec![DensityLayer::exponential(8000.0)]),
        }),
        mie: Some(MieComponent {
            scattering_per_m: DVec3::splat(0.9 * mie_extinction),
            extinction_per_m: DVec3::splat(mie_extinction),
            phase: PhaseFunction::CornetteShanks {
                g: DVec3::splat(0.8),
            },
            density: DensityProfile::new(vec![DensityLayer::exponential(1200.0)]),
        }),
        absorption: Some(AbsorptionComponent {
            extinction_per_m: ozone_cross_section_m2 * ozone_peak_number_density,
            density: DensityProfile::new(vec![
                DensityLayer {
                    width_m: 25_000.0,
                    linear_term_per_m: 1.0 / 15_000.0,
                    constant_term: -2.0 / 3.0,
                    ..Default::default()
                },
                DensityLayer {
                    linear_term_per_m: -1.0 / 15_000.0,
                    constant_term: 8.0 / 3.0,
                    ..Default::default()
                },
            ]),
        }),
        dust: None,
    }
}

/// The paper's Mars (Collienne et al., section 6.2): the "inverted Rayleigh"
/// of eq. (11), (19.918, 13.57, 5.75)e-3 km⁻¹ at (680, 510, 440) nm with
/// H = 11 km, on a 3389.5 km sphere with the top 80 km above. Aerosols as
/// DLR's CosmoScout VR recreates the paper: Cornette–Shanks g = 0.76,
/// β = 3e-6 m⁻¹ (non-absorbing: extinction = scattering), H = 3.2 km. No
/// absorption layer; ground albedo 0.25. Sun irradiance and angular radius
/// are Earth's scaled to Mars' mean distance (1/r² and 1/r).
pub fn mars_collienne() -> AtmosphereParameters {
    let d = MARS_MEAN_DISTANCE_AU;
    AtmosphereParameters {
        name: "mars-collienne".into(),
        bottom_radius_m: 3_389_500.0,
        top_radius_m: 3_469_500.0,
        wavelengths_nm: DVec3::new(680.0, 510.0, 440.0),
        solar_irradiance: DVec3::splat(1.5 / (d * d)),
        sun_angular_radius_rad: 0.00935 / 2.0 / d,
        max_sun_zenith_angle_deg: 120.0,
        ground_albedo: DVec3::splat(0.25),
        rayleigh: Some(RayleighComponent {
            scattering_per_m: DVec3::new(19.918e-6, 13.57e-6, 5.75e-6),
            density: DensityProfile::new(vec![DensityLayer::exponential(11_000.0)]),
        }),
        mie: Some(MieComponent {
            scattering_per_m: DVec3::splat(3e-6),
            extinction_per_m: DVec3::splat(3e-6),
            phase: PhaseFunction::CornetteShanks {
                g: DVec3::splat(0.76),
            },
            density: DensityProfile::new(vec![DensityLayer::exponential(3_200.0)]),
        }),
        absorption: None,
        dust: None,
    }
}

/// A physically based Mars (reference facts): CO₂ Rayleigh scattering from
/// the cross-sections (Sneep & Ubachs 2005) and the number density of a
/// 610 Pa, 210 K surface, scale height 11.1 km; dust from Mie theory with the
/// Wolff et al. 2009 refractive index, a modified gamma size distribution
/// (r_eff 1.5 µm, v_eff 0.3), well mixed with scale height 11.56 km (Lemmon
/// 2004), and `optical_depth` at 550 nm. Top of the atmosphere 100 km up.
/// Sun as seen from the mean distance: approximate 1 AU solar spectral
/// irradiance (1.51, 1.87, 1.80 W m⁻² nm⁻¹ at 680/550/440 nm, smoothed over
/// Fraunhofer lines) over 1.5237². Ground albedo of bright dusty terrain,
/// approx. (0.30, 0.20, 0.10).
pub fn mars_with_dust(name: &str, optical_depth: f64) -> AtmosphereParameters {
    let d2 = MARS_MEAN_DISTANCE_AU * MARS_MEAN_DISTANCE_AU;
    mars_at(
        name,
        optical_depth,
        DVec3::new(680.0, 550.0, 440.0),
        DVec3::new(4.84e-31, 1.15e-30, 2.89e-30),
        DVec3::new(1.51, 1.87, 1.80) / d2,
        DVec3::new(0.30, 0.20, 0.10),
    )
}

/// [`mars_with_dust`]'s atmosphere at three wavelengths `wavelengths_nm`,
/// with the CO₂ Rayleigh cross-sections (m²), the solar irradiance at Mars
/// (W m⁻² nm⁻¹) and the ground albedo there; Mie theory for the dust runs
/// at those wavelengths.
pub fn mars_at(
    name: &str,
    optical_depth: f64,
    wavelengths_nm: DVec3,
    co2_cross_section_m2: DVec3,
    solar_irradiance: DVec3,
    ground_albedo: DVec3,
) -> AtmosphereParameters {
    let number_density = 610.0 / (BOLTZMANN_J_PER_K * 210.0);
    let bottom = 3_389_500.0;
    let top = bottom + 100_000.0;
    let dust = DustComponent::new(
        optical_depth,
        550.0,
        SizeDistribution::ModifiedGamma {
            r_eff_m: 1.5e-6,
            v_eff: 0.3,
        },
        RefractiveIndexTable::wolff_2009(),
        DensityProfile::new(vec![DensityLayer::exponential(11_560.0)]),
        wavelengths_nm,
        top - bottom,
    );
    AtmosphereParameters {
        name: name.into(),
        bottom_radius_m: bottom,
        top_radius_m: top,
        wavelengths_nm,
        solar_irradiance,
        sun_angular_radius_rad: 0.00935 / 2.0 / MARS_MEAN_DISTANCE_AU,
        max_sun_zenith_angle_deg: 120.0,
        ground_albedo,
        rayleigh: Some(RayleighComponent {
            scattering_per_m: co2_cross_section_m2 * number_density,
            density: DensityProfile::new(vec![DensityLayer::exponential(11_100.0)]),
        }),
        mie: Some(dust.mie_component()),
        absorption: None,
        dust: Some(dust),
    }
}

/// A preset by name.
pub fn preset(name: &str) -> Option<AtmosphereParameters> {
    match name {
        "earth" => Some(earth()),
        // The same three-wavelength Earth under a name without a spectral
        // form, for comparisons with Bruneton's demo values.
        "earth-rgb" => Some(AtmosphereParameters {
            name: "earth-rgb".into(),
            ..earth()
        }),
        "mars-collienne" => Some(mars_collienne()),
        // Typical season (τ 0.5), clear season (0.3), MER-like dusty (0.9),
        // and a global dust storm (5; the 2018 storm peaked at 8.5 at Gale).
        "mars" => Some(mars_with_dust("mars", 0.5)),
        "mars-clear" => Some(mars_with_dust("mars-clear", 0.3)),
        "mars-dusty" => Some(mars_with_dust("mars-dusty", 0.9)),
        "mars-dust-storm" => Some(mars_with_dust("mars-dust-storm", 5.0)),
        _ => None,
    }
}

/// Resolves a command-line atmosphere argument: a preset name, or else a
/// path to a TOML file. The error for neither lists the presets.
pub fn preset_or_file(arg: &str) -> Result<AtmosphereParameters> {
    if let Some(p) = preset(arg) {
        return Ok(p);
    }
    let path = Path::new(arg);
    if path.exists() {
        return load_atmosphere_file(path);
    }
    Err(Error::invalid(
        "atmosphere",
        format!(
            "`{arg}` is neither a preset ({}) nor an existing file",
            PRESET_NAMES.join(", ")
        ),
    ))
}
