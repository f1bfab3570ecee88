//! The spectral Earth against what the clear sky and the sun are known to
//! look like: the extraterrestrial sun's colour temperature, the sun
//! reddening toward the horizon through the air, the zenith's
//! chromaticity against Preetham et al.'s clear-sky model and its
//! luminance against analytic single scattering. The figures are printed for the report
//! (`docs/earth-sky-colour.md`); the bands are the published ranges.

use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::physics::color::chromaticity;
use aresky_atmosphere::physics::phase::rayleigh_phase;
use aresky_atmosphere::precompute::PrecomputeSettings;
use aresky_atmosphere::spectral::{visible_wavelengths_nm, SpectralAtmosphere, SpectralModel};
use aresky_atmosphere::tables::TableResolution;
use glam::DVec3;

/// Correlated colour temperature, K, from CIE 1931 xy (McCamy 1992):
/// n = (x − 0.3320)/(0.1858 − y), CCT = 449n³ + 3525n² + 6823.3n + 5520.33.
fn cct_k(xy: [f64; 2]) -> f64 {
    let n = (xy[0] - 0.3320) / (0.1858 - xy[1]);
    449.0 * n.powi(3) + 3525.0 * n * n + 6823.3 * n + 5520.33
}

/// The clear-sky zenith chromaticity of Preetham, Shirley & Smits 1999
/// (appendix: x_z, y_z = [T² T 1] M [θs³ θs² θs 1]ᵀ), turbidity T, sun
/// zenith angle θs in radians.
fn preetham_zenith_xy(turbidity: f64, theta_s: f64) -> [f64; 2] {
    const MX: [[f64; 4]; 3] = [
        [0.00166, -0.00375, 0.00209, 0.0],
        [-0.02903, 0.06377, -0.03202, 0.00394],
        [0.11693, -0.21196, 0.06052, 0.25886],
    ];
    const MY: [[f64; 4]; 3] = [
        [0.00275, -0.00610, 0.00317, 0.0],
        [-0.04214, 0.08970, -0.04153, 0.00516],
        [0.15346, -0.26756, 0.06670, 0.26688],
    ];
    let t = [turbidity * turbidity, turbidity, 1.0];
    let th = [theta_s.powi(3), theta_s.powi(2), theta_s, 1.0];
    let f = |m: &[[f64; 4]; 3]| {
        (0..3)
            .map(|i| t[i] * (0..4).map(|j| m[i][j] * th[j]).sum::<f64>())
            .sum()
    };
    [f(&MX), f(&MY)]
}

/// Preetham et al.'s zenith luminance, cd m⁻² (their eq. A.2, after
/// Karayel et al. 1984): Y_z = (4.0453 T − 4.9710) tan χ − 0.2155 T +
/// 2.4192 kcd m⁻², χ = (4/9 − T/120)(π − 2θs).
fn preetham_zenith_luminance(turbidity: f64, theta_s: f64) -> f64 {
    let chi = (4.0 / 9.0 - turbidity / 120.0) * (std::f64::consts::PI - 2.0 * theta_s);
    1000.0 * ((4.0453 * turbidity - 4.9710) * chi.tan() - 0.2155 * turbidity + 2.4192)
}

fn model() -> SpectralModel {
    let earth = preset("earth").unwrap();
    let atm = SpectralAtmosphere::of(&earth, visible_wavelengths_nm(15)).unwrap();
    let settings = PrecomputeSettings {
        resolution: TableResolution::small(),
        ..PrecomputeSettings::with_orders(4)
    };
    SpectralModel::precompute(atm, &settings).unwrap()
}

#[test]
fn the_spectral_earth_has_a_white_sun_that_reddens_and_a_blue_zenith() {
    let m = model();
    let r = m.atmosphere.groups[0].bottom_radius_m;
    let camera = DVec3::new(0.0, 0.0, r + 2.0);
    let solar = m.solar_irradiance();
    // Above the atmosphere: the sun's colour temperature is ≈ 5800 K
    // (its xy near (0.32, 0.33)).
    let top = cct_k(chromaticity(m.xyz(&solar)));
    println!("extraterrestrial sun: {top:.0} K");
    assert!((5500.0..6300.0).contains(&top), "{top} K");
    let beta = m.atmosphere.spectrum(|g| {
        m.atmosphere.groups[g]
            .rayleigh
            .as_ref()
            .unwrap()
            .scattering_per_m
    });
    let e_sin = |deg: f64| deg.to_radians().sin();
    let mut previous = top;
    for elevation_deg in [60.0f64, 45.0, 30.0, 15.0, 5.0] {
        let e = elevation_deg.to_radians();
        let sun = DVec3::new(e.cos(), 0.0, e.sin());
        // Direct sunlight at the ground: E_sun × T toward the sun.
        let t = m.sky_radiance(camera, sun, sun).transmittance;
        let direct: Vec<f64> = solar.iter().zip(&t).map(|(s, t)| s * t).collect();
        let sun_k = cct_k(chromaticity(m.xyz(&direct)));
        // The zenith sky.
        let zenith = m.sky_radiance(camera, DVec3::Z, sun).radiance;
        let xyz = m.xyz(&zenith);
        let xy = chromaticity(xyz);
        let cd = xyz[1] * m.candela_per_unit();
        println!(
            "sun {elevation_deg}° up: direct sun {sun_k:.0} K; zenith xy ({:.3}, {:.3}), {cd:.0} cd/m²",
            xy[0], xy[1]
        );
        // The sun reddens (its temperature falls) as it sinks.
        assert!(sun_k < previous, "{sun_k} K at {elevation_deg}°");
        previous = sun_k;
        // A clear zenith is blue: well left of and below the white point.
        assert!(xy[0] < 0.30 && xy[1] < 0.31, "zenith xy {xy:?}");
        // The zenith against single Rayleigh scattering in a plane-parallel
        // exponential atmosphere (no ozone, aerosols or ground), analytic:
        // L₁ = E p_R(ν) (1 − e^(−τm)) / m, τ = β_R H, m = 1 + 1/μs. All
        // orders with the ground add to it; ozone takes a few per cent.
        let single: Vec<f64> = solar
            .iter()
            .zip(&beta)
            .map(|(e, b)| {
                let (tau, m) = (b * 8000.0, 1.0 + 1.0 / e_sin(elevation_deg));
                e * rayleigh_phase(e_sin(elevation_deg)) * (1.0 - (-tau * m).exp()) / m
            })
            .collect();
        let ratio = xyz[1] / m.xyz(&single)[1];
        // Preetham's analytic sky for comparison only: its clearest
        // turbidity, 2, has aerosols with Ångström α = 1.3 as thick as
        // the air; the preset's are grey and 20 times thinner (T ≈ 1.05).
        let theta_s = (90.0 - elevation_deg).to_radians();
        let p = preetham_zenith_xy(2.0, theta_s);
        println!(
            "  zenith / analytic single scattering: {ratio:.3}; Preetham T = 2: ({:.3}, {:.3}), {:.0} cd/m²",
            p[0],
            p[1],
            preetham_zenith_luminance(2.0, theta_s)
        );
        if elevation_deg >= 15.0 {
            assert!((1.0..1.6).contains(&ratio), "{ratio}");
        }
    }
    // Noon sunlight is near 5500–6000 K, a sun 5° up under 4500 K.
    let e = 60f64.to_radians();
    let t = m
        .sky_radiance(camera, DVec3::new(e.cos(), 0.0, e.sin()), DVec3::Z)
        .transmittance;
    let noon: Vec<f64> = solar.iter().zip(&t).map(|(s, t)| s * t).collect();
    let noon_k = cct_k(chromaticity(m.xyz(&noon)));
    assert!((5000.0..6200.0).contains(&noon_k), "{noon_k} K");
    assert!(previous < 4500.0, "{previous} K at 5°");
}
