//! Single scattering (Bruneton 2017 `ComputeSingleScattering`, paper eq. 8
//! with j restricted to direct sunlight):
//!
//! L₁(x, v) = E_sun β_s ∫₀ᵈ T(x, y) T_sun(y) ρ(h_y) dt
//!
//! stored without the phase function, Rayleigh and Mie separately, per
//! channel. Each (r, μ) row shares one set of ray nodes across its (μs, ν)
//! texels; only the sun transmittance is looked up per texel.

use super::path::{trace_path, PathNode};
use super::quadrature::RayQuadrature;
use crate::params::AtmosphereParameters;
use crate::tables::lookup::transmittance_to_sun;
use crate::tables::parameterization::{ScatteringGrid, TransmittanceGrid};
use crate::tables::{Table2D, Table4D};
use glam::DVec3;
use rayon::prelude::*;

/// Single Rayleigh and Mie scattering tables (no phase function).
pub struct SingleScattering {
    pub rayleigh: Table4D,
    pub mie: Table4D,
}

/// Runs `f(ir, imu, row_a, row_b)` over all (r, μ) rows of two 4D tables in
/// parallel.
pub(crate) fn for_each_row_pair(
    a: &mut Table4D,
    b: &mut Table4D,
    f: impl Fn(usize, usize, &mut [f32], &mut [f32]) + Sync,
) {
    let dims = a.dims;
    let row = 3 * dims[2] * dims[3];
    a.data
        .par_chunks_mut(row)
        .zip(b.data.par_chunks_mut(row))
        .enumerate()
        .for_each(|(i, (ra, rb))| f(i / dims[1], i % dims[1], ra, rb));
}

/// Integrates single scattering for one texel from its ray's nodes.
#[inline]
fn integrate_texel(
    params: &AtmosphereParameters,
    tgrid: &TransmittanceGrid,
    optical_depth: &Table2D,
    nodes: &[PathNode],
    r: f64,
    mu_s: f64,
    nu: f64,
) -> (DVec3, DVec3) {
    let mut ray = DVec3::ZERO;
    let mut mie = DVec3::ZERO;
    for n in nodes {
        let mu_s_t = ((r * mu_s + n.t * nu) / n.r).clamp(-1.0, 1.0);
        let t_sun = transmittance_to_sun(
            optical_depth,
            tgrid,
            params.sun_angular_radius_rad,
            n.r,
            mu_s_t,
        );
        let t = n.transmittance * t_sun * n.weight;
        ray += t * n.rayleigh_density;
        mie += t * n.mie_density;
    }
    (
        ray * params.solar_irradiance * params.rayleigh_scattering_per_m(),
        mie * params.solar_irradiance * params.mie_scattering_per_m(),
    )
}

pub fn compute_single_scattering(
    params: &AtmosphereParameters,
    quad: &RayQuadrature,
    grid: &ScatteringGrid,
    optical_depth: &Table2D,
) -> SingleScattering {
    let tgrid = TransmittanceGrid { shell: grid.shell };
    let mut rayleigh = Table4D::new(grid.dims);
    let mut mie = Table4D::new(grid.dims);
    let [_, _, n_mus, n_nu] = grid.dims;
    let mu_s_values: Vec<f64> = (0..n_mus).map(|i| grid.texel_mu_s(i)).collect();
    for_each_row_pair(&mut rayleigh, &mut mie, |ir, imu, row_r, row_m| {
        let r = grid.texel_r(ir);
        let (mu, ground) = grid.texel_mu(r, imu);
        let d = grid.shell.distance_to_nearest_boundary(r, mu, ground);
        let mut nodes = Vec::new();
        trace_path(params, quad, r, mu, d, &mut nodes);
        for (imus, &mu_s) in mu_s_values.iter().enumerate() {
            for inu in 0..n_nu {
                let nu = grid.texel_nu(inu, mu, mu_s);
                let (lr, lm) = integrate_texel(params, &tgrid, optical_depth, &nodes, r, mu_s, nu);
                let o = 3 * (imus * n_nu + inu);
                row_r[o..o + 3].copy_from_slice(&lr.as_vec3().to_array());
                row_m[o..o + 3].copy_from_slice(&lm.as_vec3().to_array());
            }
        }
    });
    SingleScattering { rayleigh, mie }
}
