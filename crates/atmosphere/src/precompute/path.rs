//! Quadrature nodes along one ray with everything that depends only on the
//! ray: position, transmittance back to the ray origin (a direct integral,
//! not a table ratio) and the scatterers' densities. Shared by all (μs, ν)
//! texels of a (r, μ) row, which makes the 4D integrals cheap.

use super::quadrature::{RayQuadrature, Segment};
use crate::params::AtmosphereParameters;
use glam::DVec3;

#[derive(Debug, Clone, Copy)]
pub struct PathNode {
    /// Distance from the ray origin, m.
    pub t: f64,
    /// Quadrature weight, m.
    pub weight: f64,
    /// Radius of the node, m.
    pub r: f64,
    /// Zenith cosine of the ray direction at the node.
    pub mu: f64,
    /// Optical depth from the ray origin to the node (per channel).
    pub optical_depth: DVec3,
    pub rayleigh_density: f64,
    pub mie_density: f64,
}

impl PathNode {
    /// Transmittance from the ray origin to the node, e^−optical_depth.
    #[inline]
    pub fn transmittance(&self) -> DVec3 {
        let tau = self.optical_depth;
        DVec3::new((-tau.x).exp(), (-tau.y).exp(), (-tau.z).exp())
    }
}

#[inline]
fn radius_at(r: f64, mu: f64, t: f64) -> f64 {
    (t * t + 2.0 * r * mu * t + r * r).max(0.0).sqrt()
}

/// Extinction coefficient (m⁻¹) at distance t along (r, μ).
#[inline]
fn extinction_along(params: &AtmosphereParameters, r: f64, mu: f64, t: f64) -> DVec3 {
    params.extinction_at(radius_at(r, mu, t) - params.bottom_radius_m)
}

fn segment_optical_depth(
    params: &AtmosphereParameters,
    quad: &RayQuadrature,
    r: f64,
    mu: f64,
    s: Segment,
) -> DVec3 {
    quad.segment_nodes(s)
        .map(|(t, w)| extinction_along(params, r, mu, t) * w)
        .sum()
}

/// Optical depth ∫₀ᵈ β_e(h(t)) dt along (r, μ) (Bruneton 2017
/// `ComputeOpticalLengthToTopAtmosphereBoundary`, all components summed with
/// their extinction coefficients), dimensionless per channel.
pub fn optical_depth(
    params: &AtmosphereParameters,
    quad: &RayQuadrature,
    r: f64,
    mu: f64,
    d: f64,
) -> DVec3 {
    let mut segs = Vec::new();
    quad.segments(r, mu, d, &mut segs);
    segs.iter()
        .map(|&s| segment_optical_depth(params, quad, r, mu, s))
        .sum()
}

/// Quadrature nodes over [0, d] along (r, μ) with per-node transmittance.
pub fn trace_path(
    params: &AtmosphereParameters,
    quad: &RayQuadrature,
    r: f64,
    mu: f64,
    d: f64,
    out: &mut Vec<PathNode>,
) {
    out.clear();
    let mut segs = Vec::new();
    quad.segments(r, mu, d, &mut segs);
    let mut depth_before = DVec3::ZERO;
    for s in segs {
        for (t, weight) in quad.segment_nodes(s) {
            let partial = segment_optical_depth(params, quad, r, mu, Segment { t0: s.t0, t1: t });
            let r_t = radius_at(r, mu, t);
            let h = r_t - params.bottom_radius_m;
            let tau = depth_before + partial;
            out.push(PathNode {
                t,
                weight,
                r: params.shell().clamp_radius(r_t),
                mu: if r_t > 0.0 {
                    ((r * mu + t) / r_t).clamp(-1.0, 1.0)
                } else {
                    1.0
                },
                optical_depth: tau,
                rayleigh_density: params.rayleigh_density(h),
                mie_density: params.mie_density(h),
            });
        }
        depth_before += segment_optical_depth(params, quad, r, mu, s);
    }
}
