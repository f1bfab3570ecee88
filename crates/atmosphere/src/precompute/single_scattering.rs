//! Single scattering (Bruneton 2017 `ComputeSingleScattering`, paper eq. 8
//! with j restricted to direct sunlight):
//!
//! L₁(x, v) = E_sun β_s ∫₀ᵈ T(x, y) T_sun(y) ρ(h_y) dt
//!
//! stored without the phase function, Rayleigh and Mie separately, per
//! channel. Each (r, μ) row shares one set of ray nodes across its (μs, ν)
//! texels; only the sun transmittance is looked up per texel, with one set
//! of table weights for every wavelength group.

use super::medium::{compute_rows, CpuMedium};
use super::path::{trace_path, PathNode};
use crate::tables::lookup::{transmittance_to_sun_at, SunLookup};
use crate::tables::parameterization::{ScatteringGrid, TransmittanceGrid};
use crate::tables::Table4D;
use glam::DVec3;

/// Single Rayleigh and Mie scattering tables (no phase function).
pub struct SingleScattering {
    pub rayleigh: Table4D,
    pub mie: Table4D,
}

/// The single scattering of each wavelength group (media of one
/// atmosphere, see `medium::check_same_geometry`).
pub fn compute_single_scattering(
    media: &[CpuMedium],
    grid: &ScatteringGrid,
) -> Vec<SingleScattering> {
    let groups = media.len();
    let tgrid = TransmittanceGrid { shell: grid.shell };
    let [_, n_mu, n_mus, n_nu] = grid.dims;
    let row = 3 * n_mus * n_nu;
    let mu_s_values: Vec<f64> = (0..n_mus).map(|i| grid.texel_mu_s(i)).collect();
    let alpha = media[0].params.sun_angular_radius_rad;
    // Rows [Rayleigh of each group][Mie of each group].
    let mut tables = compute_rows(grid.dims, 2 * groups, |i, rows| {
        let (row_r, row_m) = rows.split_at_mut(groups * row);
        let r = grid.texel_r(i / n_mu);
        let (mu, ground) = grid.texel_mu(r, i % n_mu);
        let d = grid.shell.distance_to_nearest_boundary(r, mu, ground);
        let paths: Vec<Vec<PathNode>> = media
            .iter()
            .map(|m| {
                let mut nodes = Vec::new();
                trace_path(&m.params, &m.quad, r, mu, d, &mut nodes);
                nodes
            })
            .collect();
        let mut acc = vec![(DVec3::ZERO, DVec3::ZERO); groups];
        for (imus, &mu_s) in mu_s_values.iter().enumerate() {
            for inu in 0..n_nu {
                let nu = grid.texel_nu(inu, mu, mu_s);
                acc.fill((DVec3::ZERO, DVec3::ZERO));
                for (j, n) in paths[0].iter().enumerate() {
                    let mu_s_t = ((r * mu_s + n.t * nu) / n.r).clamp(-1.0, 1.0);
                    let sun = SunLookup::new(&media[0].optical_depth, &tgrid, alpha, n.r, mu_s_t);
                    for ((m, path), a) in media.iter().zip(&paths).zip(acc.iter_mut()) {
                        let n = &path[j];
                        let t_sun = transmittance_to_sun_at(&m.optical_depth, &sun);
                        let t = n.transmittance * t_sun * n.weight;
                        a.0 += t * n.rayleigh_density;
                        a.1 += t * n.mie_density;
                    }
                }
                let o = 3 * (imus * n_nu + inu);
                for (g, (m, a)) in media.iter().zip(&acc).enumerate() {
                    let p = &m.params;
                    let lr = a.0 * p.solar_irradiance * p.rayleigh_scattering_per_m();
                    let lm = a.1 * p.solar_irradiance * p.mie_scattering_per_m();
                    let o = g * row + o;
                    row_r[o..o + 3].copy_from_slice(&lr.as_vec3().to_array());
                    row_m[o..o + 3].copy_from_slice(&lm.as_vec3().to_array());
                }
            }
        }
    });
    let mie = tables.split_off(groups);
    tables
        .into_iter()
        .zip(mie)
        .map(|(rayleigh, mie)| SingleScattering { rayleigh, mie })
        .collect()
}
