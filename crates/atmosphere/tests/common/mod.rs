//! Independent reference integrals for the tests: straight 3D rays, uniform
//! composite Simpson rules with many samples, no tables and none of the
//! library's quadrature or parameterisation code.
#![allow(dead_code)]

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::physics::phase::rayleigh_phase;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use glam::DVec3;
use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

/// A preset's model at the default resolution with `orders` orders,
/// computed once per test binary.
pub fn preset_model(name: &str, orders: usize) -> &'static AtmosphereModel {
    static MODELS: OnceLock<Mutex<HashMap<(String, usize), &'static AtmosphereModel>>> =
        OnceLock::new();
    let mut models = MODELS.get_or_init(Default::default).lock().unwrap();
    models.entry((name.to_string(), orders)).or_insert_with(|| {
        let p = preset(name).unwrap();
        let t = precompute(&p, &PrecomputeSettings::with_orders(orders), &|_| {}).unwrap();
        Box::leak(Box::new(AtmosphereModel::new(p, t)))
    })
}

/// Composite Simpson weights for n (even) intervals over length `len`.
pub fn simpson_weight(i: usize, n: usize, len: f64) -> f64 {
    let h = len / n as f64;
    let c = if i == 0 || i == n {
        1.0
    } else if i % 2 == 1 {
        4.0
    } else {
        2.0
    };
    c * h / 3.0
}

/// Distance from `p` along unit `dir` to the sphere of radius `radius`
/// (far root), or None if the line misses it.
pub fn exit_distance(p: DVec3, dir: DVec3, radius: f64) -> Option<f64> {
    let b = p.dot(dir);
    let c = p.length_squared() - radius * radius;
    let disc = b * b - c;
    (disc >= 0.0).then(|| -b + disc.sqrt())
}

/// Distance to the first hit of the ground sphere, if any ahead.
pub fn ground_distance(p: DVec3, dir: DVec3, radius: f64) -> Option<f64> {
    let b = p.dot(dir);
    let c = p.length_squared() - radius * radius;
    let disc = b * b - c;
    if disc < 0.0 {
        return None;
    }
    let t = -b - disc.sqrt();
    // A camera on the ground looking down (b < 0) meets it at once.
    (t > 0.0 || (t > -1e-6 && b < 0.0)).then_some(t.max(0.0))
}

/// Optical depth between a and b by Simpson's rule with n intervals.
pub fn optical_depth(params: &AtmosphereParameters, a: DVec3, b: DVec3, n: usize) -> DVec3 {
    let len = (b - a).length();
    (0..=n)
        .map(|i| {
            let p = a + (b - a) * (i as f64 / n as f64);
            params.extinction_at(p.length() - params.bottom_radius_m) * simpson_weight(i, n, len)
        })
        .sum()
}

pub fn exp3(v: DVec3) -> DVec3 {
    DVec3::new(v.x.exp(), v.y.exp(), v.z.exp())
}

/// Transmittance from p along dir to the top of the atmosphere (ignoring the ground).
pub fn transmittance_to_top(
    params: &AtmosphereParameters,
    p: DVec3,
    dir: DVec3,
    n: usize,
) -> DVec3 {
    let d = exit_distance(p, dir, params.top_radius_m)
        .unwrap_or(0.0)
        .max(0.0);
    exp3(-optical_depth(params, p, p + dir * d, n))
}

/// Single-scattered radiance along a ray from a camera inside the
/// atmosphere, point sun, by nested Simpson rules (n_view × n_sun).
pub fn single_scattering(
    params: &AtmosphereParameters,
    camera: DVec3,
    view: DVec3,
    sun: DVec3,
    n_view: usize,
    n_sun: usize,
) -> DVec3 {
    let view = view.normalize();
    let sun = sun.normalize();
    let d = ground_distance(camera, view, params.bottom_radius_m)
        .unwrap_or_else(|| exit_distance(camera, view, params.top_radius_m).unwrap());
    let nu = view.dot(sun);
    let pr = rayleigh_phase(nu);
    let pm = params.mie_phase(nu);
    let h = d / n_view as f64;
    let mut tau = DVec3::ZERO;
    let mut prev_ext = DVec3::ZERO;
    let mut sum = DVec3::ZERO;
    for i in 0..=n_view {
        let t = i as f64 * h;
        let y = camera + view * t;
        let alt = y.length() - params.bottom_radius_m;
        let ext = params.extinction_at(alt);
        if i > 0 {
            // Cumulative optical depth from the camera by Simpson on the
            // half-interval midpoint plus end points.
            let mid = camera + view * (t - 0.5 * h);
            let em = params.extinction_at(mid.length() - params.bottom_radius_m);
            tau += (prev_ext + em * 4.0 + ext) * (h / 6.0);
        }
        prev_ext = ext;
        let t_sun = if ground_distance(y, sun, params.bottom_radius_m).is_some() {
            DVec3::ZERO
        } else {
            transmittance_to_top(params, y, sun, n_sun)
        };
        let s = params.rayleigh_scattering_at(alt) * pr + params.mie_scattering_at(alt) * pm;
        sum += exp3(-tau) * t_sun * s * simpson_weight(i, n_view, d);
    }
    sum * params.solar_irradiance
}

/// Relative error per channel, max over channels.
pub fn max_rel_err(a: DVec3, b: DVec3) -> f64 {
    ((a - b).abs() / b.abs().max(DVec3::splat(1e-300))).max_element()
}

/// A camera at altitude `h` above the north pole and a direction from zenith
/// angle and azimuth (degrees) in the local frame (x east-ish, z up).
pub fn camera_at(params: &AtmosphereParameters, h: f64) -> DVec3 {
    DVec3::new(0.0, 0.0, params.bottom_radius_m + h)
}

pub fn direction(zenith_deg: f64, azimuth_deg: f64) -> DVec3 {
    let (z, a) = (zenith_deg.to_radians(), azimuth_deg.to_radians());
    DVec3::new(z.sin() * a.cos(), z.sin() * a.sin(), z.cos())
}

/// Second-order scattering along a ray, from an order-1 model (whose tables
/// are trusted, being checked against `single_scattering`): a fine quadrature
/// along the view ray × a sphere grid aligned with the view direction
/// (dense near the forward peak), including ground-reflected direct light.
pub fn double_scattering(
    order1: &aresky_atmosphere::evaluate::AtmosphereModel,
    camera: DVec3,
    view: DVec3,
    sun: DVec3,
    n_view: usize,
    n_theta: usize,
    n_phi: usize,
) -> DVec3 {
    let p = &order1.params;
    let view = view.normalize();
    let sun = sun.normalize();
    let d = ground_distance(camera, view, p.bottom_radius_m)
        .unwrap_or_else(|| exit_distance(camera, view, p.top_radius_m).unwrap());
    // Frame around the view direction.
    let a = if view.x.abs() < 0.9 {
        DVec3::X
    } else {
        DVec3::Y
    };
    let e1 = view.cross(a).normalize();
    let e2 = view.cross(e1);
    let mut sum = DVec3::ZERO;
    // t = d u²: nodes dense near the camera, where the density is highest
    // for the upward and level rays of the tests.
    for i in 0..=n_view {
        let u = i as f64 / n_view as f64;
        let t = d * u * u;
        let jacobian = 2.0 * d * u;
        let y = camera + view * t;
        let alt = y.length() - p.bottom_radius_m;
        let t_view = exp3(-optical_depth(p, camera, y, 400));
        let beta_r = p.rayleigh_scattering_at(alt);
        let beta_m = p.mie_scattering_at(alt);
        let mut acc = DVec3::ZERO;
        // θ' from the view direction with θ' = π u², dense near 0.
        for k in 0..n_theta {
            let u0 = k as f64 / n_theta as f64;
            let u1 = (k + 1) as f64 / n_theta as f64;
            let (th0, th1) = (
                std::f64::consts::PI * u0 * u0,
                std::f64::consts::PI * u1 * u1,
            );
            let th = 0.5 * (th0 + th1);
            let dmu = th0.cos() - th1.cos();
            let nu_scatter = th.cos();
            let phase = beta_r * rayleigh_phase(nu_scatter) + beta_m * p.mie_phase(nu_scatter);
            for l in 0..n_phi {
                let ph = 2.0 * std::f64::consts::PI * (l as f64 + 0.5) / n_phi as f64;
                let w = dmu * 2.0 * std::f64::consts::PI / n_phi as f64;
                // Incoming light travels along -omega; omega is the direction looked at from y.
                let omega = view * th.cos() + (e1 * ph.cos() + e2 * ph.sin()) * th.sin();
                let mut li = order1.sky_radiance(y, omega, sun).radiance;
                if let Some(dg) = ground_distance(y, omega, p.bottom_radius_m) {
                    let g = y + omega * dg;
                    let t_g = exp3(-optical_depth(p, y, g, 200));
                    let (e_sun, _) = order1.sun_and_sky_irradiance(g, g, sun);
                    li += t_g * p.ground_albedo / std::f64::consts::PI * e_sun;
                }
                acc += li * phase * w;
            }
        }
        sum += t_view * acc * (simpson_weight(i, n_view, 1.0) * jacobian);
    }
    sum
}
