//! Transmittance to the top boundary (Bruneton 2017
//! `ComputeTransmittanceToTopAtmosphereBoundaryTexture`): T(r, μ) =
//! exp(−τ), τ = ∫ β_e dt from (r, μ) to the top.
//!
//! The table stores τ (per channel), not T: τ varies smoothly where T spans
//! orders of magnitude (rays near the horizon), so bilinear interpolation of τ
//! is about ten times more accurate there, and transmittance between two
//! points becomes exp of a difference instead of a ratio that underflows.

use super::path::optical_depth;
use super::quadrature::RayQuadrature;
use crate::params::AtmosphereParameters;
use crate::tables::parameterization::TransmittanceGrid;
use crate::tables::{Table2D, TableResolution};
use glam::DVec3;
use rayon::prelude::*;

/// Transmittance from (r, μ) to the top boundary by direct integration.
pub fn compute_transmittance_to_top_atmosphere_boundary(
    params: &AtmosphereParameters,
    quad: &RayQuadrature,
    r: f64,
    mu: f64,
) -> DVec3 {
    let d = params.shell().distance_to_top_boundary(r, mu);
    let tau = optical_depth(params, quad, r, mu, d);
    DVec3::new((-tau.x).exp(), (-tau.y).exp(), (-tau.z).exp())
}

/// The optical-depth table τ(r, μ) to the top boundary, [r][μ].
pub fn compute_optical_depth_table(
    params: &AtmosphereParameters,
    quad: &RayQuadrature,
    res: &TableResolution,
) -> Table2D {
    let grid = TransmittanceGrid {
        shell: params.shell(),
    };
    let (w, h) = (res.transmittance_mu, res.transmittance_r);
    let mut table = Table2D::new(w, h);
    table
        .data
        .par_chunks_mut(3 * w)
        .enumerate()
        .for_each(|(y, row)| {
            for x in 0..w {
                let (r, mu) =
                    grid.r_mu_from_unit(x as f64 / (w - 1) as f64, y as f64 / (h - 1) as f64);
                let d = params.shell().distance_to_top_boundary(r, mu);
                let tau = optical_depth(params, quad, r, mu, d);
                row[3 * x..3 * x + 3].copy_from_slice(&tau.as_vec3().to_array());
            }
        });
    table
}
