//! Multiple scattering of order n (Bruneton 2017
//! `ComputeMultipleScattering`, paper eq. 8):
//!
//! L_n(x, v) = ∫₀ᵈ T(x, y) J_n(y, v) dt,  J_n = β_R ρ_R F_R + β_M ρ_M ⊙ F_M,
//!
//! with ν constant along the ray and μs varying. Nodes, transmittance,
//! densities and the (r, μ) interpolation weights are per ray; only the
//! (μs, ν) weights are per texel.

use super::path::trace_path;
use super::quadrature::RayQuadrature;
use super::scattering_density::ScatteringDensity;
use crate::params::AtmosphereParameters;
use crate::tables::grid::RMuWeights;
use crate::tables::parameterization::ScatteringGrid;
use crate::tables::Table4D;
use rayon::prelude::*;

struct Node {
    t: f64,
    r: f64,
    mu: f64,
    rm: RMuWeights,
    /// T(x, y) w β_R ρ_R and T(x, y) w β_M ρ_M at the node.
    coefficients: [f32; 6],
}

/// Radiance of order n on the scattering grid, W m⁻² sr⁻¹ nm⁻¹.
pub fn compute_multiple_scattering(
    params: &AtmosphereParameters,
    quad: &RayQuadrature,
    grid: &ScatteringGrid,
    density: &ScatteringDensity,
) -> Table4D {
    let [_, _, n_mus, n_nu] = grid.dims;
    let beta_r = params.rayleigh_scattering_per_m();
    let beta_m = params.mie_scattering_per_m();
    let mut out = Table4D::new(grid.dims);
    let mu_s_values: Vec<f64> = (0..n_mus).map(|i| grid.texel_mu_s(i)).collect();
    let n_mu = grid.dims[1];
    out.data
        .par_chunks_mut(3 * n_mus * n_nu)
        .enumerate()
        .for_each(|(i, row)| {
            let (ir, imu) = (i / n_mu, i % n_mu);
            let r = grid.texel_r(ir);
            let (mu, ground) = grid.texel_mu(r, imu);
            let d = grid.shell.distance_to_nearest_boundary(r, mu, ground);
            let mut path = Vec::new();
            trace_path(params, quad, r, mu, d, &mut path);
            let nodes: Vec<Node> = path
                .iter()
                .map(|n| {
                    let w = n.transmittance * n.weight;
                    Node {
                        t: n.t,
                        r: n.r,
                        mu: n.mu,
                        rm: grid.r_mu_weights(n.r, n.mu, ground),
                        coefficients: {
                            let a = (w * beta_r * n.rayleigh_density).as_vec3();
                            let b = (w * beta_m * n.mie_density).as_vec3();
                            [a.x, a.y, a.z, b.x, b.y, b.z]
                        },
                    }
                })
                .collect();
            for (imus, &mu_s) in mu_s_values.iter().enumerate() {
                for inu in 0..n_nu {
                    let nu = grid.texel_nu(inu, mu, mu_s);
                    let mut l = [0.0f32; 3];
                    for n in &nodes {
                        let mu_s_t = ((r * mu_s + n.t * nu) / n.r).clamp(-1.0, 1.0);
                        let sn = grid.mu_s_nu_weights(n.mu, mu_s_t, nu);
                        let f = density.table.sample(&n.rm, &sn);
                        let c = &n.coefficients;
                        for ch in 0..3 {
                            l[ch] += c[ch] * f[ch] + c[ch + 3] * f[ch + 3];
                        }
                    }
                    let o = 3 * (imus * n_nu + inu);
                    row[o..o + 3].copy_from_slice(&l);
                }
            }
        });
    out
}
