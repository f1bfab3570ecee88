//! Evaluation from the tables: aerial perspective without a horizon seam,
//! smooth twilight, cameras in space, consistency between the functions.

mod common;

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use common::*;
use glam::DVec3;
use std::f64::consts::PI;

fn model(name: &str) -> &'static AtmosphereModel {
    preset_model(name, 4)
}

/// Largest step relative to the larger of its two neighbouring steps: a
/// seam is a step much larger than the variation on either side of it.
/// Steps below 0.3 % of the value (under 8-bit quantisation) and below the
/// mean step do not count.
fn worst_isolated_jump(values: &[f64]) -> f64 {
    let steps: Vec<f64> = values.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    let (lo, hi) = values
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    let mean_step = (hi - lo) / steps.len() as f64 + 1e-300;
    steps
        .windows(3)
        .enumerate()
        .map(|(i, w)| {
            w[1] / w[0]
                .max(w[2])
                .max(mean_step)
                .max(0.003 * values[i + 1].abs())
        })
        .fold(0.0, f64::max)
}

/// Largest jump between neighbours relative to the typical (median) step.
fn worst_jump_ratio(values: &[f64]) -> f64 {
    let steps: Vec<f64> = values.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    let mut sorted = steps.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2].max(1e-12 * values.iter().cloned().fold(0.0, f64::max));
    steps.iter().cloned().fold(0.0, f64::max) / median
}

#[test]
fn aerial_perspective_has_no_horizon_seam() {
    // Points at a fixed distance along a fan of rays that crosses the
    // horizon (Bruneton 2017 issue #26): radiance must vary smoothly.
    for name in ["earth", "mars-collienne"] {
        let m = model(name);
        let p = &m.params;
        for (h, dist) in [(2.0, 5_000.0), (2000.0, 30_000.0), (10_000.0, 80_000.0)] {
            let cam = camera_at(p, h);
            let mu_h = p.shell().mu_horizon(cam.length());
            let sun = direction(80.0, 30.0);
            let mut column = Vec::new();
            for i in 0..=200 {
                let mu = mu_h + 0.03 * (i as f64 / 100.0 - 1.0);
                let dir = DVec3::new((1.0 - mu * mu).sqrt(), 0.0, mu);
                column.push(
                    m.sky_radiance_to_point(cam, cam + dir * dist, sun)
                        .radiance
                        .y,
                );
            }
            let ratio = worst_isolated_jump(&column);
            println!("{name} h={h} m, d={dist} m: worst step / neighbouring steps = {ratio:.2}");
            assert!(
                ratio < 3.0,
                "{name}: seam at the horizon (ratio {ratio:.1})"
            );
        }
    }
}

#[test]
fn twilight_is_smooth_and_dims_monotonically() {
    for name in ["earth", "mars-collienne"] {
        let m = model(name);
        let cam = camera_at(&m.params, 0.0);
        for view in [
            direction(0.0, 0.0),
            direction(80.0, 0.0),
            direction(80.0, 180.0),
        ] {
            let values: Vec<f64> = (0..=300)
                .map(|i| {
                    let sz = 88.0 + 20.0 * i as f64 / 300.0;
                    m.sky_radiance(cam, view, direction(sz, 0.0)).radiance.y
                })
                .collect();
            for w in values.windows(2) {
                assert!(
                    w[1] <= w[0] * (1.0 + 1e-9),
                    "{name}: sky brightens as the sun sets"
                );
            }
            // Relative steps: twilight spans decades, look at log radiance.
            let logs: Vec<f64> = values.iter().map(|v| v.max(1e-30).ln()).collect();
            let ratio = worst_jump_ratio(&logs[..200]);
            assert!(ratio < 6.0, "{name}: blocky twilight (ratio {ratio:.1})");
        }
    }
}

#[test]
fn camera_in_space_sees_what_the_entry_point_sees() {
    let m = model("earth");
    let p = &m.params;
    let sun = direction(40.0, 20.0);
    for tilt in [150.0f64, 165.0, 175.0] {
        let cam = camera_at(p, 2.0e6);
        let view = direction(tilt, 0.0);
        let b = cam.dot(view);
        let disc = b * b - cam.length_squared() + p.top_radius_m.powi(2);
        let entry = cam + view * (-b - disc.sqrt());
        let a = m.sky_radiance(cam, view, sun);
        let e = m.sky_radiance(entry, view, sun);
        assert!(max_rel_err(a.radiance, e.radiance) < 1e-6);
        assert_eq!(a.transmittance, e.transmittance);
    }
    // A ray that misses the atmosphere: nothing scattered, nothing absorbed.
    let miss = m.sky_radiance(camera_at(p, 2.0e6), DVec3::Z, sun);
    assert_eq!(miss.radiance, DVec3::ZERO);
    assert_eq!(miss.transmittance, DVec3::ONE);
}

#[test]
fn radiance_to_a_point_on_the_boundary_equals_sky_radiance() {
    for name in ["earth", "mars-collienne"] {
        let m = model(name);
        let p = &m.params;
        let cam = camera_at(p, 500.0);
        let sun = direction(50.0, 60.0);
        for vz in [0.0f64, 30.0, 60.0, 80.0] {
            let view = direction(vz, 0.0);
            let d = exit_distance(cam, view, p.top_radius_m).unwrap();
            let to_point = m.sky_radiance_to_point(cam, cam + view * d, sun);
            let sky = m.sky_radiance(cam, view, sun);
            assert!(
                max_rel_err(to_point.radiance, sky.radiance) < 0.01,
                "{name} vz={vz}"
            );
            assert!(max_rel_err(to_point.transmittance, sky.transmittance) < 1e-3);
        }
    }
}

#[test]
fn aerial_perspective_is_additive_along_a_ray() {
    // L(a→c) = L(a→b) + T(a→b) L(b→c), for segments above the ground
    // sphere, rising and falling (lifted segments are tested separately).
    let m = model("mars-collienne");
    let p = &m.params;
    let sun = direction(60.0, 45.0);
    for (h, mu) in [(3000.0, -0.05), (200.0, 0.02), (8000.0, -0.2)] {
        let a = camera_at(p, h);
        let dir = DVec3::new((1.0f64 - mu * mu).sqrt(), 0.0, mu);
        let (b, c) = (a + dir * 15_000.0, a + dir * 30_000.0);
        let ac = m.sky_radiance_to_point(a, c, sun);
        let ab = m.sky_radiance_to_point(a, b, sun);
        let bc = m.sky_radiance_to_point(b, c, sun);
        let sum = ab.radiance + ab.transmittance * bc.radiance;
        assert!(
            max_rel_err(sum, ac.radiance) < 0.03,
            "h={h} mu={mu}: {sum:?} vs {:?}",
            ac.radiance
        );
        assert!(max_rel_err(ab.transmittance * bc.transmittance, ac.transmittance) < 1e-3);
        // And against the direct transmittance integral.
        let t_ref = exp3(-optical_depth(p, a, c, 20_000));
        assert!(max_rel_err(ac.transmittance, t_ref) < 2e-3);
    }
}

#[test]
fn sky_irradiance_is_the_hemisphere_integral_of_sky_radiance() {
    // The irradiance table of an N-order model holds orders 1…N−1 of the
    // sky's light: it must equal the cosine-weighted hemisphere integral of
    // the sky radiance of an (N−1)-order model.
    for name in ["earth", "mars-collienne"] {
        let p = preset(name).unwrap();
        let small = |orders| PrecomputeSettings {
            resolution: aresky_atmosphere::tables::TableResolution::small(),
            ..PrecomputeSettings::with_orders(orders)
        };
        let n4 = AtmosphereModel::new(p.clone(), precompute(&p, &small(4), &|_| {}).unwrap());
        let n3 = AtmosphereModel::new(p.clone(), precompute(&p, &small(3), &|_| {}).unwrap());
        let g = camera_at(&p, 0.0);
        for sz in [0.0f64, 45.0, 75.0, 88.0] {
            let sun = direction(sz, 0.0);
            let (_, table) = n4.sun_and_sky_irradiance(g, DVec3::Z, sun);
            let (n_t, n_p) = (64, 64);
            let mut integral = DVec3::ZERO;
            for k in 0..n_t {
                let (a, b) = (
                    PI / 2.0 * k as f64 / n_t as f64,
                    PI / 2.0 * (k + 1) as f64 / n_t as f64,
                );
                let th = 0.5 * (a + b);
                let w = 0.5 * (a.cos().powi(2) - b.cos().powi(2)) * 2.0 * PI / n_p as f64;
                for l in 0..n_p {
                    let phi = 2.0 * PI * (l as f64 + 0.5) / n_p as f64;
                    integral += n3
                        .sky_radiance(g, direction(th.to_degrees(), phi.to_degrees()), sun)
                        .radiance
                        * w;
                }
            }
            let e = max_rel_err(table, integral);
            println!(
                "{name} sun {sz}°: sky irradiance table vs integral {:.2}%",
                e * 100.0
            );
            // At a sun 2° up the two interpolate the small scattering
            // table's 16 μs texels differently (the table at the
            // irradiance grid's μs, the integral at the sun's) where the
            // sky changes fastest with μs: 3.1 % for Earth, the rest < 1 %.
            let bound = if sz > 85.0 { 0.04 } else { 0.015 };
            assert!(
                e < bound,
                "{name} sun {sz}°: table {table:?} vs integral {integral:?}"
            );
        }
    }
}

#[test]
fn terrain_below_the_datum_is_hazed_continuously() {
    // A valley floor below the ground sphere at a fixed distance: as its
    // depth grows from above to below the datum, haze changes smoothly and
    // keeps growing with distance (the paper's rough-terrain case).
    let m = model("mars-collienne");
    let p = &m.params;
    let cam = camera_at(p, 300.0);
    let sun = direction(50.0, 0.0);
    let horiz = DVec3::X;
    let mut prev = None;
    let values: Vec<f64> = (0..=80)
        .map(|i| {
            let depth = -200.0 + 5.0 * i as f64; // point altitude from +200 m to −200 m
            let target = DVec3::new(0.0, 0.0, p.bottom_radius_m - depth) + horiz * 20_000.0;
            m.sky_radiance_to_point(cam, target, sun).radiance.y
        })
        .collect();
    let ratio = worst_isolated_jump(&values);
    assert!(
        ratio < 3.0,
        "haze jumps as terrain crosses the datum ({ratio:.1})"
    );
    for dist in [5_000.0, 10_000.0, 20_000.0, 40_000.0] {
        let target = DVec3::new(0.0, 0.0, p.bottom_radius_m - 150.0) + horiz * dist;
        let l = m.sky_radiance_to_point(cam, target, sun).radiance.y;
        if let Some(prev) = prev {
            assert!(l > prev, "haze must grow with distance below the datum");
        }
        prev = Some(l);
    }
}

#[test]
fn sun_irradiance_is_attenuated_solar_irradiance() {
    let m = model("earth");
    let p = &m.params;
    let g = camera_at(p, 0.0);
    for sz in [0.0f64, 30.0, 70.0] {
        let sun = direction(sz, 0.0);
        let (e_sun, _) = m.sun_and_sky_irradiance(g, DVec3::Z, sun);
        let t = transmittance_to_top(p, g, sun, 20_000);
        let want = p.solar_irradiance * t * sz.to_radians().cos();
        assert!(max_rel_err(e_sun, want) < 1e-3, "sun {sz}°");
        // A surface facing away from the sun gets none.
        let (back, _) = m.sun_and_sky_irradiance(g, -sun, sun);
        assert_eq!(back, DVec3::ZERO);
    }
    let rad = m.solar_radiance();
    let disc = PI * p.sun_angular_radius_rad.powi(2);
    assert!(max_rel_err(rad * disc, p.solar_irradiance) < 1e-12);
}

#[test]
fn segments_through_the_planet_are_blocked() {
    let m = model("earth");
    let p = &m.params;
    let near = camera_at(p, 1000.0);
    let far = -near;
    assert_eq!(m.transmittance_between(near, far), DVec3::ZERO);
    // A point behind the horizon: only the air before the ground is seen.
    let sun = direction(30.0, 0.0);
    let behind = DVec3::new(2.0e6, 0.0, 0.0);
    let s = m.sky_radiance_to_point(near, behind, sun);
    let to_ground = m.sky_radiance(near, behind - near, sun);
    assert!(
        max_rel_err(s.radiance, to_ground.radiance) < 0.02,
        "{:?} vs {:?}",
        s.radiance,
        to_ground.radiance
    );
}

#[test]
fn camera_below_the_datum_sees_the_sky_of_the_datum() {
    // Gale crater's floor is ~4.5 km below Mars' datum.
    let m = model("mars-collienne");
    let p = &m.params;
    let sun = direction(40.0, 0.0);
    let below = camera_at(p, -4500.0);
    let on = camera_at(p, 0.0);
    for vz in [0.0, 45.0, 85.0] {
        let v = direction(vz, 90.0);
        let a = m.sky_radiance(below, v, sun);
        let b = m.sky_radiance(on, v, sun);
        assert!(max_rel_err(a.radiance, b.radiance) < 1e-9);
        assert!(a.radiance.min_element() > 0.0);
    }
}
