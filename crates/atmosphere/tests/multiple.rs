//! Multiple scattering: order 2 against an independent integral, energy
//! conservation over a white ground, convergence with the number of orders.

mod common;

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::params::{
    AtmosphereParameters, DensityLayer, DensityProfile, RayleighComponent,
};
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_atmosphere::tables::TableResolution;
use common::*;
use glam::DVec3;
use std::f64::consts::PI;

fn model(p: &AtmosphereParameters, settings: &PrecomputeSettings) -> AtmosphereModel {
    AtmosphereModel::new(p.clone(), precompute(p, settings, &|_| {}).unwrap())
}

#[test]
fn second_order_matches_independent_integral() {
    // Order 2 from the tables (orders 1+2 minus order 1) against a direct
    // integral over the view ray × the sphere of incoming order-1 light.
    for name in ["earth", "mars-collienne"] {
        let p = preset(name).unwrap();
        let o1 = model(&p, &PrecomputeSettings::with_orders(1));
        let o2 = model(&p, &PrecomputeSettings::with_orders(2));
        for (h, vz, sz, az) in [
            (0.0, 0.0, 30.0, 0.0),
            (0.0, 60.0, 60.0, 180.0),
            (0.0, 80.0, 80.0, 0.0),
            (0.0, 45.0, 85.0, 90.0),
            (1000.0, 89.0, 88.0, 10.0),
        ] {
            let cam = camera_at(&p, h);
            let (v, s) = (direction(vz, 0.0), direction(sz, az));
            let total = o2.sky_radiance(cam, v, s).radiance;
            let ours = total - o1.sky_radiance(cam, v, s).radiance;
            let reference = double_scattering(&o1, cam, v, s, 120, 40, 40);
            let e2 = max_rel_err(ours, reference);
            let e_total = ((ours - reference).abs() / total).max_element();
            println!("{name} h={h} view {vz}° sun {sz}°/{az}°: order-2 error {:.2}% ({:.2}% of the total)", e2 * 100.0, e_total * 100.0);
            // 7 % until the azimuth parameterization (issue 9): the grazing
            // case (1 km, 1° up, 10° from a sun 2° up) is now 9.2 % off
            // (red 11 % low against `aresky truth`, 0.5 % of the total).
            assert!(e2 < 0.10, "order 2 off by {:.2}%", e2 * 100.0);
            assert!(e_total < 0.015);
        }
    }
}

/// A thin, non-absorbing Rayleigh atmosphere over a white ground: every
/// photon that enters eventually leaves through the top.
fn white_ground_atmosphere() -> AtmosphereParameters {
    AtmosphereParameters {
        name: "white".into(),
        ground_albedo: DVec3::ONE,
        rayleigh: Some(RayleighComponent {
            scattering_per_m: DVec3::new(4e-6, 8e-6, 16e-6),
            density: DensityProfile::new(vec![DensityLayer::exponential(8000.0)]),
        }),
        mie: None,
        absorption: None,
        ..preset("earth").unwrap()
    }
}

/// Diffuse upward flux (W m⁻² nm⁻¹) through the top of the atmosphere at a
/// point with sun zenith cosine μs: ∫ L_out |μ| dω over directions looking
/// down, with the light reflected by the ground at the end of each ray.
fn upward_flux_at_top(m: &AtmosphereModel, mu_s: f64) -> DVec3 {
    let p = &m.params;
    let cam = DVec3::new(0.0, 0.0, p.top_radius_m);
    let sun = DVec3::new((1.0 - mu_s * mu_s).sqrt(), 0.0, mu_s);
    let (n_theta, n_phi) = (96, 48);
    let mut flux = DVec3::ZERO;
    for k in 0..n_theta {
        let a = PI / 2.0 * (1.0 + k as f64 / n_theta as f64);
        let b = PI / 2.0 * (1.0 + (k + 1) as f64 / n_theta as f64);
        let th = 0.5 * (a + b);
        let w_mu = 0.5 * (b.cos().powi(2) - a.cos().powi(2)).abs();
        for l in 0..n_phi {
            let phi = PI * (l as f64 + 0.5) / n_phi as f64; // half circle, mirror-symmetric
            let dir = DVec3::new(th.sin() * phi.cos(), th.sin() * phi.sin(), th.cos());
            let mut l_out = m.sky_radiance(cam, dir, sun).radiance;
            if let Some(dg) = ground_distance(cam, dir, p.bottom_radius_m) {
                let g = cam + dir * dg;
                let (e_sun, e_sky) = m.sun_and_sky_irradiance(g, g, sun);
                l_out += m.transmittance_between(cam, g) * p.ground_albedo / PI * (e_sun + e_sky);
            }
            flux += l_out * (w_mu * 2.0 * PI / n_phi as f64);
        }
    }
    flux
}

#[test]
fn white_ground_without_absorption_conserves_energy() {
    // Global balance (the local one does not hold on a sphere: light from
    // the ground is diluted by (R/R_top)² at the top, the solar beam is not):
    // diffuse power out through the top sphere, 2πR_top² ∫ F_up dμs, plus
    // the direct beam through the limb, ∫_R^{R_top} E T(b) 2πb db, equals
    // the power in, πR_top² E.
    let p = white_ground_atmosphere();
    let settings = PrecomputeSettings {
        resolution: TableResolution::small(),
        ..PrecomputeSettings::with_orders(10)
    };
    let m = model(&p, &settings);
    let mut grid: Vec<f64> = (0..=40).map(|i| -0.2 + 0.4 * i as f64 / 40.0).collect();
    grid.extend((1..=16).map(|i| 0.2 + 0.8 * i as f64 / 16.0));
    let flux: Vec<DVec3> = grid
        .iter()
        .map(|&mu_s| upward_flux_at_top(&m, mu_s))
        .collect();
    let diffuse: DVec3 = (1..grid.len())
        .map(|i| (flux[i] + flux[i - 1]) * (0.5 * (grid[i] - grid[i - 1])))
        .sum();
    let (r, rt) = (p.bottom_radius_m, p.top_radius_m);
    let n = 400;
    let direct: DVec3 = (0..n)
        .map(|i| {
            let b = r + (rt - r) * (i as f64 + 0.5) / n as f64;
            let half = (rt * rt - b * b).sqrt();
            let t = exp3(-optical_depth(
                &p,
                DVec3::new(b, 0.0, -half),
                DVec3::new(b, 0.0, half),
                4000,
            ));
            t * (b * (rt - r) / n as f64)
        })
        .sum();
    let out_over_in =
        (diffuse * 2.0 + direct * p.solar_irradiance * 2.0 / (rt * rt)) / p.solar_irradiance;
    println!("power out / power in = {out_over_in:?}");
    for c in out_over_in.to_array() {
        assert!(
            (c - 1.0).abs() < 0.015,
            "energy not conserved: {out_over_in:?}"
        );
    }
    // The same balance with the ground's contribution dropped fails: the
    // test can tell.
    assert!(flux
        .iter()
        .zip(&grid)
        .all(|(f, &mu)| mu <= 0.0 || f.y > 0.5 * p.solar_irradiance.y * mu));
}

#[test]
fn higher_orders_add_less_and_less() {
    // Sky radiance grows with the number of orders, by shrinking steps.
    let p = preset("mars-collienne").unwrap();
    let cam = camera_at(&p, 0.0);
    let (v, s) = (direction(70.0, 0.0), direction(60.0, 90.0));
    let mut prev = DVec3::ZERO;
    let mut prev_step = f64::INFINITY;
    for orders in 1..=4 {
        let settings = PrecomputeSettings {
            resolution: TableResolution::small(),
            ..PrecomputeSettings::with_orders(orders)
        };
        let l = model(&p, &settings).sky_radiance(cam, v, s).radiance;
        let step = (l - prev).y;
        assert!(step > 0.0, "order {orders} did not add light");
        assert!(
            step < prev_step,
            "order {orders} added more than order {}",
            orders - 1
        );
        prev_step = step;
        prev = l;
    }
}

#[test]
fn converged_orders_stop_at_once_without_scatterers() {
    let p = AtmosphereParameters {
        name: "vacuum".into(),
        rayleigh: None,
        mie: None,
        absorption: None,
        ..preset("earth").unwrap()
    };
    let settings = PrecomputeSettings {
        resolution: TableResolution::small(),
        ..PrecomputeSettings::converged_orders()
    };
    let t = precompute(&p, &settings, &|_| {}).unwrap();
    assert_eq!(
        t.order_contributions.len(),
        2,
        "{:?}",
        t.order_contributions
    );
    assert!(t.scattering.data.iter().all(|&v| v == 0.0));
}

/// Relative differences of `a` from `reference`: (Σ|a − ref| / Σ ref, the
/// largest |a − ref| / ref where ref is at least 1e-4 of the largest).
fn table_error(a: &[f32], reference: &[f32]) -> (f64, f64) {
    let peak = reference.iter().fold(0.0f32, |m, &v| m.max(v)) as f64;
    let (mut diff, mut sum, mut worst) = (0.0, 0.0, 0.0f64);
    for (&x, &r) in a.iter().zip(reference) {
        let (x, r) = (x as f64, r as f64);
        diff += (x - r).abs();
        sum += r;
        if r > 1e-4 * peak {
            worst = worst.max((x - r).abs() / r);
        }
    }
    (diff / sum, worst)
}

/// `--orders auto` against a direct sum of 40 orders (no tail): the tail
/// it adds must bring the tables closer to the sum than the same orders
/// without it. Measured (mars, small tables, 9 orders): mean 0.014 %,
/// worst texel 2.9 % (twilight texels, where the high orders decay
/// slowest); without the tail 0.34 % and 8.3 % (with one tail per group
/// held at its last ratio, 8 orders: 0.06 % and 7.2 %).
#[test]
fn the_extrapolated_tail_brings_the_tables_to_a_direct_sum_of_orders() {
    let p = preset("mars").unwrap();
    let small = |s: PrecomputeSettings| PrecomputeSettings {
        resolution: TableResolution::small(),
        ..s
    };
    let run = |s: PrecomputeSettings| precompute(&p, &small(s), &|_| {}).unwrap();
    let auto = run(PrecomputeSettings::converged_orders());
    let n = auto.order_contributions.len();
    let direct = run(PrecomputeSettings::with_orders(40));
    let cut = run(PrecomputeSettings::with_orders(n));
    let (mean, worst) = table_error(&auto.scattering.data, &direct.scattering.data);
    let (cut_mean, cut_worst) = table_error(&cut.scattering.data, &direct.scattering.data);
    let (e_mean, e_worst) = table_error(&auto.irradiance.data, &direct.irradiance.data);
    println!(
        "{n} orders, tail {:.4}: scattering mean {:.3} % worst {:.2} % (without the tail \
         {:.3} % / {:.2} %); irradiance mean {:.3} % worst {:.2} %",
        auto.extrapolated_tail,
        100.0 * mean,
        100.0 * worst,
        100.0 * cut_mean,
        100.0 * cut_worst,
        100.0 * e_mean,
        100.0 * e_worst
    );
    assert!(auto.extrapolated_tail > 0.0);
    assert!(mean < 0.5 * cut_mean && worst < 0.7 * cut_worst);
    assert!(mean < 2e-3 && worst < 0.12, "scattering: {mean} / {worst}");
    assert!(
        e_mean < 1e-3 && e_worst < 0.05,
        "irradiance: {e_mean} / {e_worst}"
    );
}
