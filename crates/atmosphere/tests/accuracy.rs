//! Tables against independent integrals (tests/common) and closed forms.

mod common;

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::params::{
    AtmosphereParameters, DensityLayer, DensityProfile, RayleighComponent,
};
use aresky_atmosphere::physics::phase::rayleigh_phase;
use aresky_atmosphere::precompute::path::optical_depth as library_optical_depth;
use aresky_atmosphere::precompute::quadrature::RayQuadrature;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use common::*;
use glam::DVec3;

fn single_model(name: &str) -> &'static AtmosphereModel {
    preset_model(name, 1)
}

#[test]
fn transmittance_table_matches_direct_integral() {
    for name in ["earth", "mars-collienne"] {
        let m = single_model(name);
        let p = &m.params;
        let shell = p.shell();
        let mut worst_far = 0.0f64;
        let mut worst_near = 0.0f64;
        for h in [0.0, 300.0, 2000.0, 10_000.0, 30_000.0, 55_000.0] {
            let r = p.bottom_radius_m + h;
            let mu_h = shell.mu_horizon(r);
            for k in 0..40 {
                let mu = mu_h + (1.0 - mu_h) * (k as f64 / 39.0).powi(2);
                if shell.ray_intersects_ground(r, mu) {
                    continue;
                }
                let dir = DVec3::new((1.0 - mu * mu).sqrt(), 0.0, mu);
                let reference = transmittance_to_top(p, DVec3::new(0.0, 0.0, r), dir, 20_000);
                if reference.min_element() < 1e-6 {
                    continue;
                }
                let e = max_rel_err(m.transmittance_to_top(r, mu), reference);
                // ≥ ~10° above the horizon, and nearer it.
                if mu - mu_h > 0.17 {
                    worst_far = worst_far.max(e);
                } else {
                    worst_near = worst_near.max(e);
                }
            }
        }
        println!(
            "{name}: transmittance error {:.4}% (μ−μh > 0.17), {:.4}% near the horizon",
            worst_far * 100.0,
            worst_near * 100.0
        );
        assert!(worst_far < 2e-4, "{name}: {worst_far}");
        assert!(worst_near < 1e-3, "{name}: {worst_near}");
    }
}

#[test]
fn rays_that_meet_the_ground_have_no_transmittance_to_top() {
    let m = single_model("earth");
    assert_eq!(
        m.transmittance_to_top(m.params.bottom_radius_m + 1000.0, -0.5),
        DVec3::ZERO
    );
}

#[test]
fn ray_quadrature_converges_where_uniform_sampling_does_not() {
    // A grazing slant ray from the top to the ground through a 1.2 km Mie
    // layer: the optical depth from the library's segmented Gauss–Legendre
    // rule against a 200 000-interval Simpson rule.
    let p = preset("earth").unwrap();
    let quad = RayQuadrature::new(&p, 4);
    let shell = p.shell();
    for (h, mu) in [
        (60_000.0, -0.14),
        (60_000.0, -0.2),
        (20_000.0, -0.06),
        (0.0, 0.001),
        (1000.0, -0.01),
    ] {
        let r = p.bottom_radius_m + h - 1.0;
        let ground = shell.ray_intersects_ground(r, mu);
        let d = shell.distance_to_nearest_boundary(r, mu, ground);
        let a = DVec3::new(0.0, 0.0, r);
        let dir = DVec3::new((1.0 - mu * mu).sqrt(), 0.0, mu);
        let reference = optical_depth(&p, a, a + dir * d, 200_000);
        let ours = library_optical_depth(&p, &quad, r, mu, d);
        let e = max_rel_err(ours, reference);
        assert!(e < 1e-5, "h={h} mu={mu}: {e}");
        // The paper's 50-sample trapezoid on the same ray.
        let trap: DVec3 = (0..=50)
            .map(|i| {
                let w = if i == 0 || i == 50 { 0.5 } else { 1.0 };
                let q = a + dir * (d * i as f64 / 50.0);
                p.extinction_at(q.length() - p.bottom_radius_m) * (w * d / 50.0)
            })
            .sum();
        let e_trap = max_rel_err(trap, reference);
        println!("h={h} mu={mu}: segmented GL {e:.1e}, 50-trapezoid {e_trap:.1e}");
        assert!(
            e_trap > 30.0 * e,
            "the uniform rule should be far worse here"
        );
    }
}

/// Cameras on the ground, low in the air and above the atmosphere (rays
/// entering at the top), with views and suns away from the horizon.
fn single_scattering_cases(p: &AtmosphereParameters) -> Vec<(DVec3, DVec3, DVec3)> {
    let mut cases = Vec::new();
    for h in [0.0, 1000.0] {
        for (vz, sz, az) in [
            (0.0, 0.0, 0.0),
            (0.0, 60.0, 0.0),
            (45.0, 30.0, 90.0),
            (80.0, 50.0, 180.0),
            (60.0, 70.0, 30.0),
            (85.0, 80.0, 0.0),
            (75.0, 20.0, 120.0),
        ] {
            cases.push((camera_at(p, h), direction(vz, 0.0), direction(sz, az)));
        }
    }
    // In space: 1000 km above the pole, looking down at the limb and the disc.
    let cam = camera_at(p, 1.0e6);
    for (tilt, sz, az) in [
        (170.0, 30.0, 0.0),
        (160.0, 60.0, 90.0),
        (150.0, 10.0, 180.0),
    ] {
        cases.push((cam, direction(tilt, 0.0), direction(sz, az)));
    }
    cases
}

#[test]
fn single_scattering_matches_direct_integral() {
    for name in ["earth", "mars-collienne"] {
        let m = single_model(name);
        let p = &m.params;
        let mut worst = 0.0f64;
        for (cam, view, sun) in single_scattering_cases(p) {
            let ours = m.sky_radiance(cam, view, sun).radiance;
            // The reference starts where the ray enters the atmosphere.
            let start = if cam.length() > p.top_radius_m {
                let b = cam.dot(view);
                let disc = b * b - cam.length_squared() + p.top_radius_m.powi(2);
                cam + view * (-b - disc.sqrt() + 1e-3)
            } else {
                cam
            };
            let reference = single_scattering(p, start, view, sun, 4000, 1500);
            let e = max_rel_err(ours, reference);
            worst = worst.max(e);
            assert!(
                e < 0.01,
                "{name} camera {cam:?} view {view:?} sun {sun:?}: {:.3}%",
                e * 100.0
            );
        }
        println!(
            "{name}: worst single-scattering error {:.3}%",
            worst * 100.0
        );
    }
}

/// A homogeneous, Rayleigh-only atmosphere (density 1 up to the top).
fn homogeneous(beta: f64) -> AtmosphereParameters {
    AtmosphereParameters {
        name: "homogeneous".into(),
        rayleigh: Some(RayleighComponent {
            scattering_per_m: DVec3::new(beta, 2.0 * beta, 4.0 * beta),
            density: DensityProfile::new(vec![DensityLayer::constant()]),
        }),
        mie: None,
        absorption: None,
        ..preset("earth").unwrap()
    }
}

#[test]
fn homogeneous_atmosphere_matches_closed_forms() {
    let p = homogeneous(1e-5);
    let beta = p.rayleigh.as_ref().unwrap().scattering_per_m;
    let m = AtmosphereModel::new(
        p.clone(),
        precompute(&p, &PrecomputeSettings::with_orders(1), &|_| {}).unwrap(),
    );
    let shell = p.shell();
    let exp = |v: DVec3| DVec3::new(v.x.exp(), v.y.exp(), v.z.exp());
    // Transmittance: exp(−β · chord length), at any geometry above the horizon.
    for h in [0.0, 5000.0, 30_000.0] {
        let r = p.bottom_radius_m + h;
        for mu in [1.0, 0.5, 0.1, 0.02] {
            let want = exp(-beta * shell.distance_to_top_boundary(r, mu));
            let e = max_rel_err(m.transmittance_to_top(r, mu), want);
            assert!(e < 1e-3, "h={h} mu={mu}: {e}");
        }
    }
    // Single scattering, sun and view at the zenith from the ground: every
    // photon path has length D, so L = E β p(1) D e^{−βD}.
    let d = p.top_radius_m - p.bottom_radius_m;
    let want = p.solar_irradiance * beta * rayleigh_phase(1.0) * d * exp(-beta * d);
    let got = m
        .sky_radiance(camera_at(&p, 0.0), DVec3::Z, DVec3::Z)
        .radiance;
    let e = max_rel_err(got, want);
    assert!(
        e < 1e-3,
        "zenith single scattering: {e} ({got:?} vs {want:?})"
    );
    // Sun at the zenith, view at the nadir from the top (no ground
    // reflection): L = E β p(−1) (1 − e^{−2βD}) / (2β).
    let cam = camera_at(&p, d);
    let want =
        p.solar_irradiance * rayleigh_phase(-1.0) * (DVec3::ONE - exp(-2.0 * beta * d)) * 0.5;
    let got = m.sky_radiance(cam, -DVec3::Z, DVec3::Z).radiance;
    let e = max_rel_err(got, want);
    assert!(e < 1e-3, "nadir single scattering: {e}");
}

#[test]
fn single_scattering_from_inside_the_atmosphere() {
    // Cameras at 5–40 km, between r samples: radiance of upward rays falls
    // about exponentially with altitude, and the evaluation interpolates it
    // geometrically in r (linear interpolation was 1.5 % off here).
    for name in ["earth", "mars-collienne"] {
        let m = single_model(name);
        let p = &m.params;
        let mut worst = 0.0f64;
        for h in [5000.0, 10_000.0, 20_000.0, 40_000.0] {
            for (vz, sz, az) in [
                (0.0, 0.0, 0.0),
                (0.0, 60.0, 0.0),
                (45.0, 30.0, 90.0),
                (80.0, 50.0, 180.0),
                (60.0, 70.0, 30.0),
            ] {
                let cam = camera_at(p, h);
                let reference =
                    single_scattering(p, cam, direction(vz, 0.0), direction(sz, az), 4000, 1500);
                let ours = m
                    .sky_radiance(cam, direction(vz, 0.0), direction(sz, az))
                    .radiance;
                worst = worst.max(max_rel_err(ours, reference));
            }
        }
        println!(
            "{name}: worst single-scattering error, cameras at 5–40 km: {:.3}%",
            worst * 100.0
        );
        // Earth 0.51 %, the paper's Mars 0.65 % with 24 radii (under 0.5 %
        // with 32: the radii went to the sun's azimuth, which decides
        // twilight; docs/validation/resolution-study.md).
        assert!(worst < 0.0075, "{name}: {worst}");
    }
}

#[test]
fn single_scattering_of_an_optically_thick_horizon() {
    // A τ 5 storm seen from 2–286 m (the first radius texel), 2–4° above
    // the horizon: the ray holds an optical depth of ~28 below its first
    // altitude cut, which one 4-point rule integrated 25–27 % too low
    // (path::scattering_segments now splits it by optical depth; 0.4–2.2 %
    // after). Suns up to 20° from the zenith: under a sun 45° away the
    // tables are another 4–6 % off at every height alike (suspected: the
    // sunlight's e^−7 across the μs texels, read linearly by day), which
    // this quadrature does not decide.
    let m = single_model("mars-dust-storm");
    let p = &m.params;
    let mut worst = 0.0f64;
    for h in [2.0, 50.0, 150.0, 286.0] {
        for (vz, sz, az) in [(88.0, 0.0, 0.0), (88.0, 20.0, 0.0), (86.0, 20.0, 180.0)] {
            let cam = camera_at(p, h);
            let reference =
                single_scattering(p, cam, direction(vz, 0.0), direction(sz, az), 8000, 1500);
            let ours = m
                .sky_radiance(cam, direction(vz, 0.0), direction(sz, az))
                .radiance;
            let e = max_rel_err(ours, reference);
            worst = worst.max(e);
            assert!(
                e < 0.03,
                "h={h} view {vz}° sun {sz}° az {az}°: {:.2}% ({ours:?} vs {reference:?})",
                e * 100.0
            );
        }
    }
    println!(
        "storm horizon: worst single-scattering error {:.3}%",
        worst * 100.0
    );
}
