//! Spectral rendering checked against itself at higher resolution and
//! against the colour standards: the CIE weights give the equal-energy
//! white its chromaticity; 15 wavelengths give the sky's colour and
//! luminance of 45; and Bruneton's precomputed luminance (the 15
//! wavelengths' tables folded into linear sRGB, transmittance and phase at
//! 680/550/440 nm) against full spectral integration over 45 wavelengths,
//! for Mars at two dust loads and Earth, at several sun angles: ΔE2000 and the
//! luminance error.

use aresky_atmosphere::physics::color::{
    apply, chromaticity, delta_e_2000, xyz_to_lab, LINEAR_SRGB_TO_XYZ,
};
use aresky_atmosphere::precompute::PrecomputeSettings;
use aresky_atmosphere::spectral::luminance::luminance_model;
use aresky_atmosphere::spectral::{visible_wavelengths_nm, SpectralAtmosphere, SpectralModel};
use aresky_atmosphere::tables::TableResolution;
use glam::DVec3;
use std::time::Instant;

fn settings() -> PrecomputeSettings {
    PrecomputeSettings {
        resolution: TableResolution::small(),
        ..PrecomputeSettings::with_orders(4)
    }
}

/// The atmospheres checked: Mars at two dust loads, and Earth.
#[derive(Debug, Clone, Copy)]
enum Planet {
    Mars { tau: f64 },
    Earth,
}

fn model(planet: Planet, n: usize) -> SpectralModel {
    let started = Instant::now();
    let w = visible_wavelengths_nm(n);
    let atm = match planet {
        Planet::Mars { tau } => SpectralAtmosphere::mars("mars", tau, w),
        Planet::Earth => SpectralAtmosphere::earth("earth", w),
    }
    .unwrap();
    let m = SpectralModel::precompute(atm, &settings()).unwrap();
    println!(
        "{planet:?}, {n} wavelengths: {:.1} s",
        started.elapsed().as_secs_f64()
    );
    m
}

/// Views from 2 m above the ground under suns at these zenith angles: the
/// zenith, 45° up toward and away from the sun, the horizon toward, across
/// and away from it.
fn views(sun_zenith_deg: f64) -> (DVec3, Vec<(String, DVec3)>) {
    let s = sun_zenith_deg.to_radians();
    let sun = DVec3::new(s.sin(), 0.0, s.cos());
    let dir = |el: f64, az: f64| {
        let (e, a) = (el.to_radians(), az.to_radians());
        DVec3::new(e.cos() * a.cos(), e.cos() * a.sin(), e.sin())
    };
    let v = vec![
        ("zenith".into(), DVec3::Z),
        ("45° up, sunward".into(), dir(45.0, 0.0)),
        ("45° up, anti-sunward".into(), dir(45.0, 180.0)),
        ("horizon, sunward".into(), dir(2.0, 0.0)),
        ("horizon, 90°".into(), dir(2.0, 90.0)),
        ("horizon, anti-sunward".into(), dir(2.0, 180.0)),
    ];
    (sun, v)
}

/// ΔE2000 between two XYZ (Lab relative to the reference's Y, D65 white)
/// and the luminance error, relative.
fn compare(reference: [f64; 3], test: [f64; 3]) -> (f64, f64) {
    let y = reference[1];
    let white = apply(&LINEAR_SRGB_TO_XYZ, [1.0; 3]).map(|v| v * y);
    let de = delta_e_2000(xyz_to_lab(reference, white), xyz_to_lab(test, white));
    (de, test[1] / y - 1.0)
}

#[test]
fn the_equal_energy_spectrum_has_the_white_point_of_illuminant_e() {
    let atm = SpectralAtmosphere::mars("mars", 0.5, visible_wavelengths_nm(15)).unwrap();
    for n in [15, 45] {
        let weights = aresky_atmosphere::physics::spectra::xyz_weights(&visible_wavelengths_nm(n));
        let xyz: [f64; 3] = std::array::from_fn(|c| weights.iter().map(|w| w[c]).sum());
        let [x, y] = chromaticity(xyz);
        println!("{n} bins: flat spectrum x {x:.4}, y {y:.4}");
        assert!((x - 1.0 / 3.0).abs() < 2e-3 && (y - 1.0 / 3.0).abs() < 2e-3);
    }
    // The groups cover each wavelength once, longest first in each.
    let seen = atm.spectrum(|g| atm.groups[g].wavelengths_nm);
    assert_eq!(seen.as_slice(), atm.wavelengths_nm.nm());
}

#[test]
fn fifteen_wavelengths_and_precomputed_luminance_match_full_spectral_integration() {
    let mut worst = [(0.0f64, 0.0f64); 2];
    for planet in [
        Planet::Mars { tau: 0.5 },
        Planet::Mars { tau: 2.0 },
        Planet::Earth,
    ] {
        let m15 = model(planet, 15);
        let m45 = model(planet, 45);
        let lum = luminance_model(&m15);
        for sun_zenith in [30.0, 60.0, 80.0] {
            let (sun, views) = views(sun_zenith);
            let camera = DVec3::new(0.0, 0.0, m15.atmosphere.groups[0].bottom_radius_m + 2.0);
            for (what, view) in views {
                let full = m45.xyz(&m45.sky_radiance(camera, view, sun).radiance);
                let fifteen = m15.xyz(&m15.sky_radiance(camera, view, sun).radiance);
                let rgb = lum.sky_radiance(camera, view, sun).radiance;
                let folded = apply(&LINEAR_SRGB_TO_XYZ, rgb.to_array());
                let a = compare(full, fifteen);
                let b = compare(full, folded);
                println!(
                    "{planet:?}, sun {sun_zenith}°, {what}: xy {:.4} {:.4}; 15 λ ΔE {:.2} ({:+.2} %), precomputed luminance ΔE {:.2} ({:+.2} %)",
                    chromaticity(full)[0],
                    chromaticity(full)[1],
                    a.0,
                    100.0 * a.1,
                    b.0,
                    100.0 * b.1
                );
                for (w, e) in worst.iter_mut().zip([a, b]) {
                    *w = (w.0.max(e.0), w.1.max(e.1.abs()));
                }
            }
        }
    }
    println!(
        "worst: 15 λ ΔE {:.2}, luminance {:.2} %; precomputed luminance ΔE {:.2}, luminance {:.2} %",
        worst[0].0,
        100.0 * worst[0].1,
        worst[1].0,
        100.0 * worst[1].1
    );
    assert!(
        worst[0].0 < 1.0 && worst[0].1 < 0.01,
        "15 wavelengths: {:?}",
        worst[0]
    );
    assert!(
        worst[1].0 <= 2.0 && worst[1].1 <= 0.02,
        "precomputed luminance: {:?}",
        worst[1]
    );
}

/// A spectral model's irradiance spectra are its groups' values, each
/// wavelength from its own group's channel (5 wavelengths: the last group
/// padded).
#[test]
fn irradiance_spectra_come_from_each_wavelengths_group() {
    let atm = SpectralAtmosphere::mars("mars", 0.5, visible_wavelengths_nm(5)).unwrap();
    // Two orders: the sky's irradiance starts at order 2.
    let two_orders = PrecomputeSettings {
        resolution: TableResolution::small(),
        ..PrecomputeSettings::with_orders(2)
    };
    let m = SpectralModel::precompute(atm, &two_orders).unwrap();
    let point = DVec3::new(0.0, 0.0, m.groups[0].params.bottom_radius_m + 2.0);
    let (normal, sun) = (DVec3::new(0.3, 0.0, 1.0), DVec3::new(0.5, 0.2, 0.6));
    let (e_sun, e_sky) = m.sun_and_sky_irradiance(point, normal, sun);
    assert_eq!(e_sun.len(), 5);
    let set = &m.atmosphere.wavelengths_nm;
    for (g, channels) in set.groups().iter().enumerate() {
        let (s, k) = m.groups[g].sun_and_sky_irradiance(point, normal, sun);
        for (c, &i) in channels.iter().enumerate() {
            assert_eq!((e_sun[i], e_sky[i]), (s[c], k[c]), "wavelength {i}");
        }
    }
    assert!(e_sky.iter().all(|&e| e > 0.0) && e_sun.iter().all(|&e| e > 0.0));
}
