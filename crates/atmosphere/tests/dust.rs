//! Mie theory, tabulated phase functions, dust atmospheres, δ-M scaling and
//! the physically based Mars.

mod common;

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::file::{parse_atmosphere_toml, to_toml_string};
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::physics::mie::{mie_ensemble, mie_sphere, SizeDistribution};
use aresky_atmosphere::physics::phase::{henyey_greenstein_phase, PhaseFunction, TabulatedPhase};
use aresky_atmosphere::precompute::delta_scaling::truncate_phase;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use common::*;
use glam::DVec3;
use num_complex::Complex64;
use std::f64::consts::PI;

#[test]
fn mie_rayleigh_limit_for_small_spheres() {
    let m = Complex64::new(1.5, 0.01);
    let x = 0.01;
    let s = mie_sphere(x, m);
    let k = (m * m - 1.0) / (m * m + 2.0);
    let q_sca = 8.0 / 3.0 * x.powi(4) * k.norm_sqr();
    let q_abs = 4.0 * x * k.im;
    assert!(
        (s.q_sca / q_sca - 1.0).abs() < 1e-3,
        "{} vs {q_sca}",
        s.q_sca
    );
    assert!(((s.q_ext - s.q_sca) / q_abs - 1.0).abs() < 1e-3);
    assert!(
        s.g.abs() < 1e-3,
        "small spheres scatter symmetrically: g = {}",
        s.g
    );
}

#[test]
fn mie_large_spheres_and_a_published_value() {
    // Extinction paradox: Q_ext → 2, with van de Hulst's edge term
    // ≈ 2 x^{−2/3} (2.031 at x = 500, 2.012 at x = 2000).
    for x in [500.0f64, 2000.0, 8000.0] {
        let q = mie_sphere(x, Complex64::new(1.5, 0.05)).q_ext;
        let edge = 2.0 * x.powf(-2.0 / 3.0);
        assert!((q - 2.0 - edge).abs() < 0.3 * edge, "x={x}: Q_ext {q}");
    }
    // Wiscombe (1979): m = 1.5, x = 10 → Q_ext = Q_sca = 2.881999.
    let s = mie_sphere(10.0, Complex64::new(1.5, 0.0));
    assert!((s.q_ext - 2.881999).abs() < 1e-5, "{}", s.q_ext);
    assert!(
        (s.q_sca - s.q_ext).abs() < 1e-9,
        "no absorption, Q_sca = Q_ext"
    );
}

#[test]
fn mie_phase_function_is_normalised_and_matches_g() {
    let m = Complex64::new(1.5, 0.0036);
    for x in [0.5, 5.0, 30.0] {
        let s = mie_sphere(x, m);
        // ∫ (|S1|²+|S2|²)/2 dΩ = x² Q_sca π (k = 1 units), by Gauss–Legendre in μ.
        let (nodes, weights) = aresky_atmosphere::precompute::quadrature::gauss_legendre(600);
        let (mut e, mut g) = (0.0, 0.0);
        for (mu, w) in nodes.iter().zip(&weights) {
            let i = s.intensity(*mu) / 2.0 * 2.0 * PI * w;
            e += i;
            g += i * mu;
        }
        assert!(
            (e / (PI * x * x * s.q_sca) - 1.0).abs() < 1e-6,
            "x={x}: energy"
        );
        assert!(
            (g / e - s.g).abs() < 1e-6,
            "x={x}: g from phase {} vs series {}",
            g / e,
            s.g
        );
    }
}

#[test]
fn mie_reproduces_the_martian_dust_check_values() {
    // Reference facts: gamma r_eff 1.5 µm, v_eff 0.3, Wolff 2009 index.
    let d = SizeDistribution::ModifiedGamma {
        r_eff_m: 1.5e-6,
        v_eff: 0.3,
    };
    for (l, n, k, ssa, g, q) in [
        (440.0, 1.499, 7.7e-3, 0.789, 0.805, 2.33),
        (550.0, 1.500, 3.6e-3, 0.898, 0.757, 2.39),
        (670.0, 1.497, 1.06e-3, 0.970, 0.723, 2.46),
    ] {
        let e = mie_ensemble(&d, l * 1e-9, Complex64::new(n, k), 600, 513);
        println!(
            "{l} nm: ω₀ {:.4} (ref {ssa}), g {:.4} (ref {g}), Q_ext {:.3} (ref {q})",
            e.single_scattering_albedo, e.g, e.q_ext
        );
        assert!((e.single_scattering_albedo - ssa).abs() < 0.005);
        assert!((e.g - g).abs() < 0.005);
        assert!((e.q_ext - q).abs() < 0.03);
        // The ensemble's phase function integrates to 1 (u = sin θ/2 grid).
        let n = e.phase.len();
        let integral: f64 = (0..n)
            .map(|i| {
                let u = i as f64 / (n - 1) as f64;
                let w = if i == 0 || i == n - 1 { 0.5 } else { 1.0 };
                w * e.phase[i] * 8.0 * PI * u / (n - 1) as f64
            })
            .sum();
        assert!((integral - 1.0).abs() < 2e-3, "{l} nm: ∫p = {integral}");
    }
    // A log-normal of the same r_eff and v_eff behaves alike.
    let ln = SizeDistribution::LogNormal {
        r_eff_m: 1.5e-6,
        v_eff: 0.3,
    };
    let e = mie_ensemble(&ln, 550e-9, Complex64::new(1.5, 3.6e-3), 600, 129);
    assert!((e.g - 0.757).abs() < 0.03 && (e.single_scattering_albedo - 0.898).abs() < 0.03);
}

#[test]
fn tabulated_phase_is_normalised_and_follows_its_table() {
    let angles: Vec<f64> = (0..=180).map(|a| a as f64).collect();
    let g = [0.3, 0.6, 0.85];
    // Scaled by 7 on purpose: tables need not be normalised.
    let values: Vec<[f64; 3]> = angles
        .iter()
        .map(|a| g.map(|gi| 7.0 * henyey_greenstein_phase(gi, a.to_radians().cos())))
        .collect();
    let t = TabulatedPhase::new(angles, values);
    for deg in [0.0f64, 0.5, 10.0, 45.0, 90.0, 170.0] {
        let nu = deg.to_radians().cos();
        let got = t.evaluate(nu);
        for (c, gi) in g.iter().enumerate() {
            let want = henyey_greenstein_phase(*gi, nu);
            assert!(
                (got[c] / want - 1.0).abs() < 0.02,
                "{deg}°, g={gi}: {} vs {want}",
                got[c]
            );
        }
    }
    let p = PhaseFunction::Tabulated(std::sync::Arc::new(t));
    assert!(!p.is_channel_independent());
}

const DUSTY: &str = r#"
name = "dusty"
bottom_radius = 3389500.0
top_radius = 3489500.0
wavelengths = [680.0, 550.0, 440.0]
solar_irradiance = [0.65, 0.8, 0.78]
sun_angular_radius = 0.003
max_sun_zenith_angle = 120.0
ground_albedo = [0.3, 0.2, 0.1]

[dust]
optical_depth = 0.5
reference_wavelength = 550.0
size_distribution = { model = "modified-gamma", r_eff = 1.5e-6, v_eff = 0.3 }
refractive_index = "wolff-2009"
density = [{ exp_term = 1.0, exp_scale = -8.65e-5 }]
"#;

fn err(text: &str) -> String {
    parse_atmosphere_toml(text, "d.toml")
        .unwrap_err()
        .to_string()
}

#[test]
fn dust_files_parse_round_trip_and_reject_bad_values() {
    let p = parse_atmosphere_toml(DUSTY, "d.toml").unwrap();
    assert_eq!(
        parse_atmosphere_toml(&to_toml_string(&p), "again").unwrap(),
        p
    );
    assert_eq!(p.mie.as_ref().unwrap().phase.model_name(), "tabulated");
    let table = DUSTY.replace(
        "refractive_index = \"wolff-2009\"",
        "refractive_index = { wavelengths = [400.0, 700.0], n = [1.5, 1.5], k = [0.005, 0.001] }",
    );
    assert_eq!(
        parse_atmosphere_toml(
            &to_toml_string(&parse_atmosphere_toml(&table, "t").unwrap()),
            "t"
        )
        .unwrap()
        .dust
        .unwrap()
        .refractive_index
        .name,
        None
    );
    for (text, needles) in [
        (DUSTY.replace("optical_depth = 0.5", "optical_depth = -1.0"), vec!["dust.optical_depth", "[0, 20]"]),
        (DUSTY.replace("optical_depth = 0.5", "optical_depth = 21.0"), vec!["dust.optical_depth", "[0, 20]"]),
        (table.replace("k = [0.005, 0.001]", "k = [0.005, 11.0]"), vec!["dust.refractive_index.k[1]", "[0, 10]"]),
        (table.replace("n = [1.5, 1.5]", "n = [1.5, 10.5]"), vec!["dust.refractive_index.n[1]", "(0, 10]"]),
        (DUSTY.replace("optical_depth = 0.5", "optical_depth = nan"), vec!["dust.optical_depth", "finite"]),
        (DUSTY.replace("r_eff = 1.5e-6", "r_eff = 0.0"), vec!["dust.size_distribution.r_eff"]),
        (DUSTY.replace("v_eff = 0.3", "v_eff = 0.7"), vec!["dust.size_distribution.v_eff"]),
        (DUSTY.replace("\"wolff-2009\"", "\"martian-fudge\""), vec!["dust.refractive_index", "wolff-2009"]),
        (table.replace("k = [0.005, 0.001]", "k = [-0.005, 0.001]"), vec!["dust.refractive_index.k[0]", "[0, 10]"]),
        (table.replace("n = [1.5, 1.5]", "n = [1.5, -1.5]"), vec!["dust.refractive_index.n[1]"]),
        (table.replace("wavelengths = [400.0, 700.0]", "wavelengths = [450.0, 700.0]"), vec!["does not cover 440 nm"]),
        (
            DUSTY.to_string() + "[mie]\nscattering = [1e-6, 1e-6, 1e-6]\nextinction = [1e-6, 1e-6, 1e-6]\nphase = { model = \"henyey-greenstein\", g = 0.7 }\ndensity = [{ exp_term = 1.0 }]\n",
            vec!["either [mie]"],
        ),
    ] {
        let e = err(&text);
        for n in needles {
            assert!(e.contains(n), "`{e}` lacks `{n}`");
        }
    }
}

#[test]
fn optical_depth_sets_the_dust_column() {
    let p = preset("mars").unwrap();
    let column = |p: &aresky_atmosphere::params::AtmosphereParameters| {
        let m = p.mie.as_ref().unwrap();
        let n = 20_000;
        let thick = p.top_radius_m - p.bottom_radius_m;
        (0..=n)
            .map(|i| {
                let w = if i == 0 || i == n { 0.5 } else { 1.0 };
                m.extinction_per_m
                    * m.density.density(thick * i as f64 / n as f64)
                    * (w * thick / n as f64)
            })
            .sum::<DVec3>()
    };
    // τ at 550 nm (the green channel) is the preset's 0.5.
    assert!((column(&p).y - 0.5).abs() < 1e-4, "{:?}", column(&p));
    let storm = p.with_dust_optical_depth(4.0);
    assert!((column(&storm).y - 4.0).abs() < 1e-3);
    assert_eq!(
        storm.dust.as_ref().unwrap().optics,
        p.dust.as_ref().unwrap().optics,
        "Mie theory is not rerun"
    );
    // Equal to building it from scratch.
    let fresh = parse_atmosphere_toml(&to_toml_string(&storm), "storm").unwrap();
    assert_eq!(fresh.mie, storm.mie);
}

#[test]
fn delta_m_truncation_keeps_smooth_phase_functions_and_cuts_the_dust_peak() {
    use aresky_atmosphere::precompute::delta_scaling::{delta_scaled, MIN_TRUNCATION};
    use aresky_atmosphere::precompute::scattering_density::{
        DensityQuadrature, THICK_COLUMN_TRUNCATION_RAD,
    };
    let theta_c = DVec3::splat(DensityQuadrature::default().truncation_angle(0.5));
    let iso = PhaseFunction::HenyeyGreenstein { g: DVec3::ZERO };
    let (_, f) = truncate_phase(&iso, theta_c);
    assert!(f.max_element() < 1e-4, "isotropic: f = {f:?}");
    let dust = preset("mars").unwrap().mie.unwrap().phase;
    let (flat, f) = truncate_phase(&dust, theta_c);
    // The peak is narrower in blue, so f grows from red to blue and with
    // the angle. At a thin column's 1.8° (0.2, 0.5 and 1.2 % at 680, 550
    // and 440 nm) only blue is worth truncating; at a thick column's 5.6°
    // every channel is.
    assert!(
        f.x < f.y && f.y < f.z && f.x < MIN_TRUNCATION && f.z > MIN_TRUNCATION,
        "dust at {:.2}°: f = {f:?}",
        theta_c.x.to_degrees()
    );
    let (_, f_thick) = truncate_phase(&dust, DVec3::splat(THICK_COLUMN_TRUNCATION_RAD));
    assert!(
        f_thick.cmpgt(f).all()
            && f_thick.min_element() > MIN_TRUNCATION
            && f_thick.max_element() < 0.4,
        "dust at 5.6°: f = {f_thick:?}"
    );
    let cap = dust.evaluate(theta_c.x.cos());
    let top = flat.evaluate(1.0);
    for c in 0..3 {
        // Flat top at the cap, renormalised by 1/(1 − f).
        assert!((top[c] * (1.0 - f[c]) / cap[c] - 1.0).abs() < 0.01);
    }
    // The smooth Cornette–Shanks aerosols keep their orders; dust does not.
    for (name, truncated) in [("earth", false), ("mars-collienne", false), ("mars", true)] {
        let p = preset(name).unwrap();
        assert_eq!(delta_scaled(&p, theta_c).is_some(), truncated, "{name}");
    }
    // Per channel: a channel cut at 0 keeps its phase and its coefficient,
    // the others are as when cut alone.
    let mars = preset("mars").unwrap();
    let only_blue = delta_scaled(&mars, DVec3::new(0.0, 0.0, theta_c.z)).unwrap();
    let all = delta_scaled(&mars, theta_c).unwrap();
    let (m, b, a) = (
        mars.mie_scattering_per_m(),
        only_blue.mie_scattering_per_m(),
        all.mie_scattering_per_m(),
    );
    assert_eq!((b.x, b.y), (m.x, m.y), "red and green untouched");
    assert!(
        (b.z / a.z - 1.0).abs() < 1e-12 && b.z < m.z,
        "blue cut alike"
    );
    let (pb, pm) = (only_blue.mie.unwrap().phase, dust);
    for nu in [1.0, 0.999, 0.99, 0.9, 0.0, -1.0] {
        let (x, y) = (pb.evaluate(nu), pm.evaluate(nu));
        assert!(
            (x.x / y.x - 1.0).abs() < 0.01,
            "red phase at ν {nu}: {x} vs {y}"
        );
    }
}

#[test]
fn mars_sky_colours_match_observations() {
    // Reference facts: butterscotch by day, reddening to the horizon; a blue
    // aureole around the setting sun, red-brown elsewhere. Radiances are
    // compared relative to the solar spectrum (channels 680, 550, 440 nm).
    let p = preset("mars").unwrap();
    let m = AtmosphereModel::new(
        p.clone(),
        precompute(&p, &PrecomputeSettings::converged_orders(), &|_| {}).unwrap(),
    );
    let cam = camera_at(&p, 2.0);
    let colour = |view: DVec3, sun: DVec3| {
        let l = m.sky_radiance(cam, view, sun).radiance / p.solar_irradiance;
        l.z / l.x // blue / red, relative to the sun
    };
    let noon = direction(20.0, 0.0);
    let zenith = colour(DVec3::Z, noon);
    let horizon = colour(direction(85.0, 180.0), noon);
    // Along the almucantar of a sun 5° above the horizon.
    let sunset = direction(85.0, 0.0);
    let near_sun = colour(direction(85.0, 3.0), sunset);
    let away = colour(direction(85.0, 150.0), sunset);
    println!("blue/red relative to the sun: noon zenith {zenith:.3}, noon horizon {horizon:.3}, sunset 3° from the sun {near_sun:.3}, sunset away {away:.3}");
    assert!(
        zenith < 1.0 && horizon < zenith,
        "day sky must be red and redden toward the horizon"
    );
    assert!(near_sun > 1.0, "blue aureole around the setting sun");
    assert!(away < 0.6, "sky away from the setting sun stays red-brown");
    // More dust: darker and browner zenith; τ → 0: bluish.
    let clear = preset("mars").unwrap().with_dust_optical_depth(0.001);
    let mc = AtmosphereModel::new(
        clear.clone(),
        precompute(&clear, &PrecomputeSettings::with_orders(4), &|_| {}).unwrap(),
    );
    let l = mc.sky_radiance(cam, DVec3::Z, noon).radiance / clear.solar_irradiance;
    assert!(l.z > l.x, "a dust-free Martian sky is bluish");
}

#[test]
fn phase_kernels_integrate_each_phase_function_to_one() {
    use aresky_atmosphere::precompute::scattering_density::{DensityQuadrature, PhaseKernels};
    for name in ["earth", "mars"] {
        let p = preset(name).unwrap();
        let views = aresky_atmosphere::tables::TableResolution::default().scattering_mu;
        let k = PhaseKernels::compute(&p, &DensityQuadrature::default(), views);
        for i in 0..k.shape().2 {
            for (c, e) in k.energy(i).iter().enumerate() {
                // Rayleigh and Cornette–Shanks to 0.2 %; Martian dust's
                // diffraction peak (untruncated here) to 2 %.
                let tol = if name == "mars" && c > 0 { 0.02 } else { 0.002 };
                assert!((e - 1.0).abs() < tol, "{name} view {i} channel {c}: {e}");
            }
        }
    }
}
