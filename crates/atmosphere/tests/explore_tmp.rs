mod common;
use aresky_atmosphere::{evaluate::AtmosphereModel, params::presets::preset, params::*, precompute::*, tables::TableResolution};
use common::*;
use glam::DVec3;
use std::f64::consts::PI;
fn white() -> AtmosphereParameters {
    AtmosphereParameters { name: "white".into(), ground_albedo: DVec3::ONE,
        rayleigh: Some(RayleighComponent { scattering_per_m: DVec3::new(4e-6, 8e-6, 16e-6), density: DensityProfile::new(vec![DensityLayer::exponential(8000.0)]) }),
        mie: None, absorption: None, ..preset("earth").unwrap() }
}
fn flux(m: &AtmosphereModel, mu_s: f64, nt: usize) -> (DVec3, DVec3, DVec3) {
    let p = &m.params;
    let cam = DVec3::new(0.0, 0.0, p.top_radius_m);
    let sun = DVec3::new((1.0 - mu_s * mu_s).sqrt(), 0.0, mu_s);
    let n_phi = 48;
    let (mut f_sky, mut f_sun, mut f_skyg) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
    for k in 0..nt {
        let (a, b) = (PI / 2.0 + PI / 2.0 * k as f64 / nt as f64, PI / 2.0 + PI / 2.0 * (k + 1) as f64 / nt as f64);
        let th = 0.5 * (a + b);
        let w_mu = 0.5 * (b.cos().powi(2) - a.cos().powi(2)).abs();
        for l in 0..n_phi {
            let phi = PI * (l as f64 + 0.5) / n_phi as f64;
            let dir = DVec3::new(th.sin() * phi.cos(), th.sin() * phi.sin(), th.cos());
            let w = w_mu * 2.0 * PI / n_phi as f64;
            f_sky += m.sky_radiance(cam, dir, sun).radiance * w;
            if let Some(dg) = ground_distance(cam, dir, p.bottom_radius_m) {
                let g = cam + dir * dg;
                let (e_sun, e_sky) = m.sun_and_sky_irradiance(g, g, sun);
                let t = m.transmittance_between(cam, g);
                f_sun += t * p.ground_albedo / PI * e_sun * w;
                f_skyg += t * p.ground_albedo / PI * e_sky * w;
            }
        }
    }
    (f_sky, f_sun, f_skyg)
}
#[test]
#[ignore]
fn explore_energy() {
    let p = white();
    for (res, orders) in [(TableResolution::small(), 4usize), (TableResolution::small(), 10), (TableResolution::small(), 16), (TableResolution::default(), 10)] {
        let m = AtmosphereModel::new(p.clone(), precompute(&p, &PrecomputeSettings { resolution: res, ..PrecomputeSettings::with_orders(orders) }, &|_| {}).unwrap());
        let (a, b, c) = flux(&m, 1.0, 96);
        let e = p.solar_irradiance.y;
        println!("res {} orders {orders}: sky {:.4} groundsun {:.4} groundsky {:.4} total {:.4}", res.scattering_r, a.y / e, b.y / e, c.y / e, (a + b + c).y / e);
        // direct check: sky irradiance at ground vs hemisphere integral of sky radiance at ground
        let g = DVec3::new(0.0, 0.0, p.bottom_radius_m);
        let sun = DVec3::Z;
        let (_, esky) = m.sun_and_sky_irradiance(g, g, sun);
        let mut integ = DVec3::ZERO;
        let nt = 64; let np = 64;
        for k in 0..nt { let (a, b) = (PI/2.0 * k as f64 / nt as f64, PI/2.0*(k+1) as f64/nt as f64); let th = 0.5*(a+b); let wmu = 0.5*(a.cos().powi(2)-b.cos().powi(2));
          for l in 0..np { let phi = 2.0*PI*(l as f64+0.5)/np as f64; let dir = DVec3::new(th.sin()*phi.cos(), th.sin()*phi.sin(), th.cos());
            integ += m.sky_radiance(g, dir, sun).radiance * wmu * 2.0*PI/np as f64; } }
        println!("   sky irradiance table {:.5} vs integral of sky radiance {:.5}", esky.y, integ.y);
    }
}
#[test]
#[ignore]
fn explore_global() {
    let p = white();
    let m = AtmosphereModel::new(p.clone(), precompute(&p, &PrecomputeSettings { resolution: TableResolution::small(), ..PrecomputeSettings::with_orders(10) }, &|_| {}).unwrap());
    let e = p.solar_irradiance;
    // ∫ F_up dμs by trapezoid, denser in twilight
    let mut grid: Vec<f64> = (0..=40).map(|i| -0.2 + 0.4 * i as f64 / 40.0).collect();
    grid.extend((1..=16).map(|i| 0.2 + 0.8 * i as f64 / 16.0));
    let vals: Vec<DVec3> = grid.iter().map(|&mu| { let (a, b, c) = flux(&m, mu, 64); a + b + c }).collect();
    let mut integral = DVec3::ZERO;
    for i in 1..grid.len() { integral += (vals[i] + vals[i - 1]) * 0.5 * (grid[i] - grid[i - 1]); }
    // direct beam through the limb
    let (r, rt) = (p.bottom_radius_m, p.top_radius_m);
    let n = 400; let mut direct = DVec3::ZERO;
    for i in 0..n { let b = r + (rt - r) * (i as f64 + 0.5) / n as f64; let half = (rt * rt - b * b).sqrt();
        let a = DVec3::new(b, 0.0, -half); let c = DVec3::new(b, 0.0, half);
        let t = exp3(-optical_depth(&p, a, c, 4000));
        direct += t * b * (rt - r) / n as f64; }
    let out = integral * 2.0 + direct * 2.0 / (rt * rt);
    println!("diffuse {:?} direct {:?} total {:?}", integral * 2.0 / e, direct * 2.0 / (rt * rt), out / e);
}
#[test]
#[ignore]
fn explore_ref() {
    let p = preset("earth").unwrap();
    let o1 = AtmosphereModel::new(p.clone(), precompute(&p, &PrecomputeSettings::with_orders(1), &|_| {}).unwrap());
    let cam = camera_at(&p, 1000.0);
    for (nv, nd) in [(120usize, 40usize), (400, 40), (120, 80), (800, 40)] {
        let r = double_scattering(&o1, cam, direction(89.0, 0.0), direction(88.0, 10.0), nv, nd, nd);
        println!("nv {nv} nd {nd}: {:.5e}", r.y);
    }
}
#[test]
#[ignore]
fn explore_model_l2() {
    let p = preset("earth").unwrap();
    let o1 = AtmosphereModel::new(p.clone(), precompute(&p, &PrecomputeSettings::with_orders(1), &|_| {}).unwrap());
    let o2 = AtmosphereModel::new(p.clone(), precompute(&p, &PrecomputeSettings::with_orders(2), &|_| {}).unwrap());
    let cam = camera_at(&p, 1000.0);
    let (v, s) = (direction(89.0, 0.0), direction(88.0, 10.0));
    let l = o2.sky_radiance(cam, v, s).radiance - o1.sky_radiance(cam, v, s).radiance;
    println!("model L2 {:?}", l);
    println!("ref {:?}", double_scattering(&o1, cam, v, s, 120, 40, 40));
}
