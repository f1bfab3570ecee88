//! Single scattering (Bruneton 2017 `ComputeSingleScattering`, paper eq. 8
//! with j restricted to direct sunlight):
//!
//! L₁(x, v) = E_sun β_s ∫₀ᵈ T(x, y) T_sun(y) ρ(h_y) dt
//!
//! stored without the phase function, Rayleigh and Mie separately, per
//! channel. Each (r, μ) row shares one set of ray nodes across its (μs, ν)
//! texels; only the sun's optical depth is looked up per texel, with one
//! set of table weights for every wavelength group.

use super::medium::{compute_rows, CpuMedium};
use super::path::{trace_path, ExtinctionEnvelope, PathNode};
use crate::math::exp_poly;
use crate::tables::lookup::SunLookup;
use crate::tables::parameterization::{ScatteringGrid, TransmittanceGrid};
use crate::tables::Table4D;
use glam::DVec3;

/// Single Rayleigh and Mie scattering tables (no phase function).
#[derive(Clone)]
pub struct SingleScattering {
    pub rayleigh: Table4D,
    pub mie: Table4D,
}

/// The single scattering of each wavelength group (media of one
/// atmosphere, see `medium::check_same_geometry`; an atmosphere and its
/// δ-M-scaled twin share the geometry too, and go together).
///
/// Per texel and node, one sun lookup's weights serve every medium, and
/// the transmittance e^−(τ_view + τ_sun) of all media's channels is one
/// loop of [`exp_poly`] (it vectorises; the library exp is a call each).
/// Rays are cut by `envelope` (`path::scattering_segments`).
pub fn compute_single_scattering(
    media: &[&CpuMedium],
    grid: &ScatteringGrid,
    envelope: &ExtinctionEnvelope,
) -> Vec<SingleScattering> {
    let groups = media.len();
    let channels = 3 * groups;
    let tgrid = TransmittanceGrid { shell: grid.shell };
    let [_, n_mu, n_mus, n_nu] = grid.dims;
    let row = 3 * n_mus * n_nu;
    let mu_s_values: Vec<f64> = (0..n_mus).map(|i| grid.texel_mu_s(i)).collect();
    let alpha = media[0].params.sun_angular_radius_rad;
    // Each medium's E_sun β_s, Rayleigh and Mie.
    let factors: Vec<(DVec3, DVec3)> = media
        .iter()
        .map(|m| {
            let p = &m.params;
            (
                p.solar_irradiance * p.rayleigh_scattering_per_m(),
                p.solar_irradiance * p.mie_scattering_per_m(),
            )
        })
        .collect();
    // Every medium's optical depth side by side, [texel][group · 3 +
    // channel]: one sun lookup reads them all in one vectorising loop.
    let od = &media[0].optical_depth;
    let mut depths = vec![0.0f32; od.width * od.height * channels];
    for (g, m) in media.iter().enumerate() {
        for (d, v) in depths
            .chunks_exact_mut(channels)
            .zip(m.optical_depth.data.chunks_exact(3))
        {
            d[3 * g..3 * g + 3].copy_from_slice(v);
        }
    }
    // Rows [Rayleigh of each group][Mie of each group].
    let mut tables = compute_rows(grid.dims, 2 * groups, |i, rows| {
        let (row_r, row_m) = rows.split_at_mut(groups * row);
        let r = grid.texel_r(i / n_mu);
        let (mu, ground) = grid.texel_mu(r, i % n_mu);
        let d = grid.shell.distance_to_nearest_boundary(r, mu, ground);
        let mut path = Vec::new();
        let segs = media[0].scattering_segments(envelope, r, mu, d);
        let mut nodes: Vec<PathNode> = Vec::new();
        // Per node: the optical depth from the camera of every medium's
        // channels, [node][group · 3 + channel].
        let mut tau_view: Vec<f64> = Vec::new();
        for (g, m) in media.iter().enumerate() {
            trace_path(&m.params, &m.quad, r, mu, &segs, &mut path);
            if g == 0 {
                nodes = path.clone();
                tau_view = vec![0.0; nodes.len() * channels];
            }
            // (Every medium is traced on the same pieces.)
            debug_assert_eq!(path.len(), nodes.len());
            for (j, n) in path.iter().enumerate() {
                let o = j * channels + 3 * g;
                tau_view[o..o + 3].copy_from_slice(&n.optical_depth.to_array());
            }
        }
        let mut tau = vec![0.0; channels];
        let (mut acc_r, mut acc_m) = (vec![0.0; channels], vec![0.0; channels]);
        for (imus, &mu_s) in mu_s_values.iter().enumerate() {
            for inu in 0..n_nu {
                let nu = grid.texel_nu(inu, mu, mu_s);
                acc_r.fill(0.0);
                acc_m.fill(0.0);
                for (j, n) in nodes.iter().enumerate() {
                    let mu_s_t = ((r * mu_s + n.t * nu) / n.r).clamp(-1.0, 1.0);
                    let sun = SunLookup::new(&media[0].optical_depth, &tgrid, alpha, n.r, mu_s_t);
                    let Some(visible) = sun.visible() else {
                        continue;
                    };
                    // τ = τ_view + τ_sun, the latter bilinear in the
                    // optical-depth tables.
                    tau.copy_from_slice(&tau_view[j * channels..(j + 1) * channels]);
                    for (t, w) in sun.weights().taps(od.width) {
                        let d = &depths[t * channels..(t + 1) * channels];
                        for (tau, &d) in tau.iter_mut().zip(d) {
                            *tau += w * d as f64;
                        }
                    }
                    // Densities and weights are the same in every medium.
                    let w = visible * n.weight;
                    let (w_r, w_m) = (w * n.rayleigh_density, w * n.mie_density);
                    for ((a_r, a_m), &tau) in acc_r.iter_mut().zip(&mut acc_m).zip(&tau) {
                        let t = exp_poly(-tau);
                        *a_r += t * w_r;
                        *a_m += t * w_m;
                    }
                }
                let o = 3 * (imus * n_nu + inu);
                for (g, &(f_r, f_m)) in factors.iter().enumerate() {
                    let c = 3 * g..3 * g + 3;
                    let lr = DVec3::from_slice(&acc_r[c.clone()]) * f_r;
                    let lm = DVec3::from_slice(&acc_m[c]) * f_m;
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
