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

/// Indirect irradiance of one order: E(r, μs) = ∫_{μ>0} L(r, μ, μs, ν) μ dω,
/// from the radiance of the previous order, by a midpoint rule on `polar`
/// cells in zenith angle × `azimuth` cells (mirror-symmetric about the sun's
/// vertical plane, so half are evaluated), with exact ∫μ dω cell weights.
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
                    let th0 = 0.5 * PI * k as f64 / polar as f64;
                    let th1 = 0.5 * PI * (k + 1) as f64 / polar as f64;
                    let th = 0.5 * (th0 + th1);
                    let (mu, sin_t) = (th.cos(), th.sin());
                    // ∫ μ dμ over the cell, times the azimuth width, both halves.
                    let w = 0.5 * (th0.cos().powi(2) - th1.cos().powi(2)) * dphi * 2.0;
                    for l in 0..half_az {
                        let phi = (l as f64 + 0.5) * dphi;
                        let nu = sin_t * phi.cos() * sin_s + mu * mu_s;
                        e += previous.radiance(params, grid, r, mu, mu_s, nu, false) * w;
                    }
                }
                row[3 * x..3 * x + 3].copy_from_slice(&e.as_vec3().to_array());
            }
        });
    table
}
