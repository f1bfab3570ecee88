//! Multiple scattering of order n (Bruneton 2017
//! `ComputeMultipleScattering`, paper eq. 8):
//!
//! L_n(x, v) = ∫₀ᵈ T(x, y) J_n(y, v) dt,  J_n = β_R ρ_R F_R + β_M ρ_M ⊙ F_M,
//!
//! with ν constant along the ray and μs varying. Nodes, transmittance,
//! densities and the (r, μ) interpolation are per ray: at each node the
//! density is interpolated in (r, μ) once, into a (μs, ν) slice that every
//! texel of the row reads with its own (μs, ν) weights, and one lookup
//! reads every wavelength group's density (they lie side by side).

use super::medium::{compute_rows, CpuMedium};
use super::path::{trace_path, PathNode};
use super::scattering_density::ScatteringDensity;
use crate::tables::grid::RMuWeights;
use crate::tables::parameterization::ScatteringGrid;
use crate::tables::Table4D;

struct Node {
    t: f64,
    r: f64,
    mu: f64,
    rm: RMuWeights,
}

/// Radiance of order n on the scattering grid for each wavelength group,
/// W m⁻² sr⁻¹ nm⁻¹.
pub fn compute_multiple_scattering(
    media: &[CpuMedium],
    grid: &ScatteringGrid,
    density: &ScatteringDensity,
) -> Vec<Table4D> {
    let groups = media.len();
    let [_, n_mu, n_mus, n_nu] = grid.dims;
    let row = 3 * n_mus * n_nu;
    let mu_s_values: Vec<f64> = (0..n_mus).map(|i| grid.texel_mu_s(i)).collect();
    compute_rows(grid.dims, groups, |i, rows| {
        let r = grid.texel_r(i / n_mu);
        let (mu, ground) = grid.texel_mu(r, i % n_mu);
        let d = grid.shell.distance_to_nearest_boundary(r, mu, ground);
        let mut path: Vec<PathNode> = Vec::new();
        // Per node and group: T(x, y) w β_R ρ_R and T(x, y) w β_M ρ_M.
        let mut coefficients: Vec<[f32; 6]> = Vec::new();
        let mut nodes: Vec<Node> = Vec::new();
        for (g, m) in media.iter().enumerate() {
            trace_path(&m.params, &m.quad, r, mu, d, &mut path);
            if g == 0 {
                nodes = path
                    .iter()
                    .map(|n| Node {
                        t: n.t,
                        r: n.r,
                        mu: n.mu,
                        rm: grid.r_mu_weights(n.r, n.mu, ground),
                    })
                    .collect();
                coefficients = vec![[0.0; 6]; nodes.len() * groups];
            }
            let beta_r = m.params.rayleigh_scattering_per_m();
            let beta_m = m.params.mie_scattering_per_m();
            for (j, n) in path.iter().enumerate() {
                let w = n.transmittance * n.weight;
                let a = (w * beta_r * n.rayleigh_density).as_vec3();
                let b = (w * beta_m * n.mie_density).as_vec3();
                coefficients[j * groups + g] = [a.x, a.y, a.z, b.x, b.y, b.z];
            }
        }
        // Node by node: the density's (r, μ) slice at the node, then
        // every (μs, ν) texel's lookup in it (a quarter of the taps of
        // a 4D lookup per texel).
        let nu_values: Vec<f64> = mu_s_values
            .iter()
            .flat_map(|&mu_s| (0..n_nu).map(move |inu| grid.texel_nu(inu, mu, mu_s)))
            .collect();
        let mut slice = vec![0.0f32; n_mus * n_nu * 6 * groups];
        let mut f = vec![0.0f32; 6 * groups];
        let mut l = vec![0.0f32; n_mus * n_nu * 3 * groups];
        for (j, n) in nodes.iter().enumerate() {
            density.table.r_mu_slice_into(&n.rm, &mut slice);
            let c = &coefficients[j * groups..(j + 1) * groups];
            for (texel, (l, &nu)) in l.chunks_exact_mut(3 * groups).zip(&nu_values).enumerate() {
                let mu_s = mu_s_values[texel / n_nu];
                let mu_s_t = ((r * mu_s + n.t * nu) / n.r).clamp(-1.0, 1.0);
                let sn = grid.mu_s_nu_weights(n.mu, mu_s_t, nu);
                density.table.sample_slice_into(&slice, &sn, &mut f);
                for ((l, f), c) in l.chunks_exact_mut(3).zip(f.chunks_exact(6)).zip(c) {
                    for ch in 0..3 {
                        l[ch] += c[ch] * f[ch] + c[ch + 3] * f[ch + 3];
                    }
                }
            }
        }
        // [texel][group][channel] → rows [group][texel][channel]
        for (texel, l) in l.chunks_exact(3 * groups).enumerate() {
            for (g, l) in l.chunks_exact(3).enumerate() {
                let o = g * row + 3 * texel;
                rows[o..o + 3].copy_from_slice(l);
            }
        }
    })
}
