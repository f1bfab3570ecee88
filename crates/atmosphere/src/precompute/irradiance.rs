//! Ground-level and in-atmosphere irradiance on a horizontal surface
//! (Bruneton 2017 `ComputeDirectIrradiance`, `ComputeIndirectIrradiance`).

use super::radiance::PreviousOrder;
use crate::params::AtmosphereParameters;
use crate::tables::lookup::transmittance_to_top_atmosphere_boundary;
use crate::tables::parameterization::{IrradianceGrid, ScatteringGrid, TransmittanceGrid};
use crate::tables::Table2D;
use glam::DVec3;
use rayon::prelude::*;
use std::f64::consts::PI;

/// Direct sun irradiance (W m⁻² nm⁻¹) on a horizontal surface at radius r:
/// E_sun T(r, μs) ⟨cos⟩, with ⟨cos⟩ the cosine averaged over the part of the
/// sun disc above the horizon (Bruneton's approximation near μs = 0).
pub fn compute_direct_irradiance(
    params: &AtmosphereParameters,
    optical_depth: &Table2D,
    r: f64,
    mu_s: f64,
) -> DVec3 {
    let alpha = params.sun_angular_radius_rad;
    let average_cosine = if mu_s < -alpha {
        0.0
    } else if mu_s > alpha {
        mu_s
    } else {
        (mu_s + alpha).powi(2) / (4.0 * alpha)
    };
    let tgrid = TransmittanceGrid {
        shell: params.shell(),
    };
    params.solar_irradiance
        * transmittance_to_top_atmosphere_boundary(optical_depth, &tgrid, r, mu_s)
        * average_cosine
}

/// Zenith angles (radians) bounding polar cell k of `polar` over the
/// upper hemisphere.
fn polar_cell(k: usize, polar: usize) -> (f64, f64) {
    let th0 = 0.5 * PI * k as f64 / polar as f64;
    let th1 = 0.5 * PI * (k + 1) as f64 / polar as f64;
    (th0, th1)
}

/// Sub-cells per side when a cell's phase weight is integrated.
const PHASE_WEIGHT_SUBCELLS: usize = 8;

/// Indirect irradiance of one order: E(r, μs) = ∫_{μ>0} L(r, μ, μs, ν) μ dω,
/// from the radiance of the previous order, by a midpoint rule on `polar`
/// cells in zenith angle × `azimuth` cells (mirror-symmetric about the sun's
/// vertical plane, so half are evaluated), with exact ∫μ dω cell weights.
///
/// Order 1 is L = S_R p_R(ν) + S_M p_M(ν) with S smooth and p_M a dust
/// peak far narrower than a cell, so there each cell takes S at its centre
/// times ∫_cell p(ν) μ dω integrated on sub-cells: point-sampling p at the
/// cell centres, which never fall on the sun, loses most of the aureole
/// (4 % of the irradiance under τ = 0.5 dust).
#[allow(clippy::too_many_arguments)]
pub fn compute_indirect_irradiance(
    params: &AtmosphereParameters,
    grid: &ScatteringGrid,
    igrid: &IrradianceGrid,
    previous: &PreviousOrder,
    width: usize,
    height: usize,
    polar: usize,
    azimuth: usize,
) -> Table2D {
    let mut table = Table2D::new(width, height);
    let half_az = azimuth / 2;
    let dphi = 2.0 * PI / azimuth as f64;
    // Order 1: the phase weights of every (μs column, cell), as the GPU
    // reads them.
    let weights = match previous {
        PreviousOrder::Single { .. } => Some(order_one_phase_weights(
            params, igrid, width, polar, azimuth,
        )),
        PreviousOrder::Multiple(_) => None,
    };
    table
        .data
        .par_chunks_mut(3 * width)
        .enumerate()
        .for_each(|(y, row)| {
            for x in 0..width {
                let (r, mu_s) = igrid.r_mu_s_from_unit(
                    x as f64 / (width - 1) as f64,
                    y as f64 / (height - 1) as f64,
                );
                let sin_s = (1.0 - mu_s * mu_s).max(0.0).sqrt();
                let mut e = DVec3::ZERO;
                for k in 0..polar {
                    let (th0, th1) = polar_cell(k, polar);
                    let th = 0.5 * (th0 + th1);
                    let (mu, sin_t) = (th.cos(), th.sin());
                    // ∫ μ dμ over the cell, times the azimuth width, both halves.
                    let w = 0.5 * (th0.cos().powi(2) - th1.cos().powi(2)) * dphi * 2.0;
                    for l in 0..half_az {
                        let phi = (l as f64 + 0.5) * dphi;
                        let nu = sin_t * phi.cos() * sin_s + mu * mu_s;
                        e += match (previous, &weights) {
                            (PreviousOrder::Single { rayleigh, mie }, Some(wt)) => {
                                let rm = grid.r_mu_weights(r, mu, false);
                                let sn = grid.mu_s_nu_weights(mu, mu_s, nu);
                                let w = wt[(x * polar + k) * half_az + l].map(f64::from);
                                rayleigh.sample(&rm, &sn) * w[0]
                                    + mie.sample(&rm, &sn) * DVec3::new(w[1], w[2], w[3])
                            }
                            _ => previous.radiance(params, grid, r, mu, mu_s, nu, false) * w,
                        };
                    }
                }
                row[3 * x..3 * x + 3].copy_from_slice(&e.as_vec3().to_array());
            }
        });
    table
}

/// The order-1 phase weights of every (μs column, polar cell, azimuth
/// cell) of [`compute_indirect_irradiance`], as (Rayleigh, Mie rgb), in
/// that order (what the GPU uploads).
pub fn order_one_phase_weights(
    params: &AtmosphereParameters,
    igrid: &IrradianceGrid,
    width: usize,
    polar: usize,
    azimuth: usize,
) -> Vec<[f32; 4]> {
    let dphi = 2.0 * PI / azimuth as f64;
    (0..width)
        .into_par_iter()
        .flat_map_iter(|x| {
            let (_, mu_s) = igrid.r_mu_s_from_unit(x as f64 / (width - 1) as f64, 0.0);
            cell_phase_weights(params, mu_s, polar, azimuth / 2, dphi)
                .into_iter()
                .map(|(r, m)| [r as f32, m.x as f32, m.y as f32, m.z as f32])
        })
        .collect()
}

/// ∫_cell p(ν) μ dω for both mirror halves of each (polar k, azimuth l)
/// cell, on PHASE_WEIGHT_SUBCELLS² midpoint sub-cells: (Rayleigh, Mie).
fn cell_phase_weights(
    params: &AtmosphereParameters,
    mu_s: f64,
    polar: usize,
    half_az: usize,
    dphi: f64,
) -> Vec<(f64, DVec3)> {
    let n = PHASE_WEIGHT_SUBCELLS;
    let sin_s = (1.0 - mu_s * mu_s).max(0.0).sqrt();
    let mut out = Vec::with_capacity(polar * half_az);
    for k in 0..polar {
        let (th0, th1) = polar_cell(k, polar);
        for l in 0..half_az {
            let (mut w_r, mut w_m) = (0.0, DVec3::ZERO);
            for i in 0..n {
                let a = th0 + (th1 - th0) * i as f64 / n as f64;
                let b = th0 + (th1 - th0) * (i + 1) as f64 / n as f64;
                let th = 0.5 * (a + b);
                let (mu, sin_t) = (th.cos(), th.sin());
                let dw = 0.5 * (a.cos().powi(2) - b.cos().powi(2)) * dphi / n as f64 * 2.0;
                for j in 0..n {
                    let phi = (l as f64 + (j as f64 + 0.5) / n as f64) * dphi;
                    let nu = sin_t * phi.cos() * sin_s + mu * mu_s;
                    w_r += crate::physics::phase::rayleigh_phase(nu) * dw;
                    w_m += params.mie_phase(nu) * dw;
                }
            }
            out.push((w_r, w_m));
        }
    }
    out
}
