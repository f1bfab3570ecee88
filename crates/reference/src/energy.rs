//! Conservation of energy in the tables: with nothing absorbing in the
//! air, the sunlight that enters the atmosphere leaves it through the top
//! sphere, passes through the limb unscattered, or is absorbed by the
//! ground. Out / in is 1 for exact tables; how far it is from 1 measures
//! what the orders lose or invent (issue 9's target 0.995–1.005).
//!
//! The test atmosphere is Mars's dust with the imaginary part of its
//! refractive index set to 0 (no absorption, the Mie peak kept), no
//! Rayleigh component and a black ground, so that the whole balance is
//! the dust's. The direct beam through the limb is integrated here along
//! exact chords ([`Medium::optical_depth`]); everything scattered comes
//! from the tables.

use crate::medium::Medium;
use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::dust::{DustComponent, RefractiveIndexTable};
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::params::{AtmosphereParameters, DensityLayer, DensityProfile};
use aresky_atmosphere::physics::mie::SizeDistribution;
use glam::DVec3;
use std::f64::consts::PI;

/// `mars`'s dust of optical depth `tau` (at 550 nm) made non-absorbing,
/// alone over a black ground.
pub fn non_absorbing_dust(tau: f64) -> AtmosphereParameters {
    let mut p = preset("mars").expect("the mars preset");
    let mut index = RefractiveIndexTable::wolff_2009();
    index.k.iter_mut().for_each(|k| *k = 0.0);
    index.name = None;
    let d = DustComponent::new(
        tau,
        550.0,
        SizeDistribution::ModifiedGamma {
            r_eff_m: 1.5e-6,
            v_eff: 0.3,
        },
        index,
        DensityProfile::new(vec![DensityLayer::exponential(11_560.0)]),
        p.wavelengths_nm,
        p.top_radius_m - p.bottom_radius_m,
    );
    p.name = format!("non-absorbing dust, tau {tau}");
    p.mie = Some(d.mie_component());
    p.dust = Some(d);
    p.rayleigh = None;
    p.ground_albedo = DVec3::ZERO;
    p
}

/// Out / in per channel for a model without absorption in the air: (power
/// out through the top sphere + the direct beam through the limb + the
/// power the ground absorbs) / the power in, for a sun fixed in space
/// over the whole planet.
///
/// By symmetry, a point of the top sphere (or the ground) sees the sun at
/// a zenith cosine μs, and the sphere's area is spread uniformly in μs: the
/// fluxes are integrated over μs ∈ [−1, 1] (trapezoid, finer near the
/// terminator), the upward radiance at each μs over the outward hemisphere
/// (64 × 48 cells, mirror-symmetric in azimuth). Power in is E_sun π r_top².
pub fn global_energy_balance(m: &AtmosphereModel) -> DVec3 {
    let p = &m.params;
    let (r, rt) = (p.bottom_radius_m, p.top_radius_m);
    let medium = Medium::new(p.clone());
    let fluxes = |mu_s: f64| {
        let cam = DVec3::new(0.0, 0.0, rt);
        let sun = DVec3::new((1.0 - mu_s * mu_s).sqrt(), 0.0, mu_s);
        let mut up = DVec3::ZERO;
        for k in 0..64 {
            let a = PI / 2.0 * (1.0 + k as f64 / 64.0);
            let b = PI / 2.0 * (1.0 + (k + 1) as f64 / 64.0);
            let th = 0.5 * (a + b);
            // ∫ L |cos θ| dω over the cell, half the azimuths (× 2 below).
            let w = 0.5 * (b.cos().powi(2) - a.cos().powi(2)).abs() * 2.0 * PI / 48.0;
            for l in 0..48 {
                let phi = PI * (l as f64 + 0.5) / 48.0;
                let dir = DVec3::new(th.sin() * phi.cos(), th.sin() * phi.sin(), th.cos());
                let mut l_out = m.sky_radiance(cam, dir, sun).radiance;
                if let Some(dg) = medium.ground_distance(cam, dir) {
                    let g = cam + dir * dg;
                    let (e_sun, e_sky) = m.sun_and_sky_irradiance(g, g, sun);
                    l_out +=
                        m.transmittance_between(cam, g) * p.ground_albedo / PI * (e_sun + e_sky);
                }
                up += l_out * w;
            }
        }
        let g = DVec3::new(0.0, 0.0, r);
        let (e_sun, e_sky) = m.sun_and_sky_irradiance(g, g, sun);
        (up, (e_sun + e_sky) * (DVec3::ONE - p.ground_albedo))
    };
    let mut grid: Vec<f64> = (0..=40).map(|i| -0.2 + 0.4 * i as f64 / 40.0).collect();
    grid.extend((1..=16).map(|i| 0.2 + 0.8 * i as f64 / 16.0));
    let vals: Vec<(DVec3, DVec3)> = grid.iter().map(|&mu| fluxes(mu)).collect();
    let (mut up, mut absorbed) = (DVec3::ZERO, DVec3::ZERO);
    for i in 1..grid.len() {
        let w = 0.5 * (grid[i] - grid[i - 1]);
        up += (vals[i].0 + vals[i - 1].0) * w;
        absorbed += (vals[i].1 + vals[i - 1].1) * w;
    }
    // The beam that passes the planet unscattered: rings of impact
    // parameter b between the ground and the top, each a full chord.
    let direct: DVec3 = (0..400)
        .map(|i| {
            let b = r + (rt - r) * (i as f64 + 0.5) / 400.0;
            let half = (rt * rt - b * b).sqrt();
            let tau = medium.optical_depth(DVec3::new(b, 0.0, -half), DVec3::Z, 2.0 * half);
            (-tau).map(f64::exp) * (b * (rt - r) / 400.0)
        })
        .sum();
    // Out: 2π rt² ∫ F_up dμs through the top, 2π r² ∫ F_abs dμs into the
    // ground and 2π ∫ T b db past the planet, over E_sun π rt².
    let e = p.solar_irradiance;
    (up * 2.0 + absorbed * 2.0 * (r * r) / (rt * rt)) / e + direct * 2.0 / (rt * rt)
}
