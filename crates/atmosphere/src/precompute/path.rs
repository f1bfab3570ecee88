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

/// Optical depth (in the deepest channel) of a scattering integral's
/// first pieces. Its integrand carries the transmittance e^−τ from the ray
/// origin, which the 4-point rule integrates to 1e-7 over an optical depth
/// of 2, and 30 % too low over 28: a ray 2° up from the ground of a τ 5
/// storm holds that much below its first altitude cut.
pub const FIRST_PIECE_OPTICAL_DEPTH: f64 = 2.0;

/// Optical depth from the ray origin, in every channel, past which a
/// scattering integral stops: what lies behind is dimmed by e^−30 ≈ 1e-13,
/// below any contrast of sources along one ray (a twilight ray's sunlit end
/// against its shadowed start is ~1e6). It saves the storm's horizontal
/// rays their hundreds of km beyond.
pub const NEGLIGIBLE_OPTICAL_DEPTH: f64 = 30.0;

/// Most pieces of one interval (a safeguard: the ladder reaches an optical
/// depth of 2·2^k in k + 1 pieces).
pub const MAX_OPTICAL_PIECES: usize = 64;

/// The end of piece `k` of the interval `s` that starts at `t0`, entered
/// at optical depth `depth` of the interval's deepest channel, whose
/// optical depth over `s` is `tau` (taken as linear in t within `s`).
/// A ladder: a piece spans the optical depth it is entered at, at least
/// [`FIRST_PIECE_OPTICAL_DEPTH`] (0–2, 2–4, 4–8, …), and at most `max_len`
/// metres. The 4-point rule's error over a piece of optical depth D
/// entered at D (2e-5 at 4, 2e-3 at 8) is then dimmed by e^−D below 1e-6.
pub fn ladder_piece_end(t0: f64, s: Segment, k: usize, max_len: f64, tau: f64, depth: f64) -> f64 {
    let len = s.t1 - s.t0;
    let step = if tau > 0.0 {
        (depth.max(FIRST_PIECE_OPTICAL_DEPTH) / tau * len).min(max_len)
    } else {
        max_len
    };
    if k + 1 >= MAX_OPTICAL_PIECES || t0 + step >= s.t1 - 1e-9 * len {
        s.t1
    } else {
        t0 + step
    }
}

/// The extinction coefficients (m⁻¹ at density 1) the ladder of
/// [`scattering_segments`] reads, per component (Rayleigh scattering, Mie
/// extinction, absorption): the largest and the smallest over every channel
/// of every wavelength group of one chain, of the atmosphere itself (a δ-M
/// twin's Mie extinction is smaller by 1 − ω f, so its rays are cut a
/// little finer than it needs, and stop where its own optical depth is
/// about 20 rather than 30: e^−20 ≈ 2e-9). The wavelength groups of a CPU
/// chain share their nodes, and a GPU chain, one group at a time, cuts its
/// rays from the same envelope, so both cut alike.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExtinctionEnvelope {
    pub largest_per_m: DVec3,
    pub smallest_per_m: DVec3,
}

impl ExtinctionEnvelope {
    pub fn of(media: &[&AtmosphereParameters]) -> Self {
        let mut largest = DVec3::ZERO;
        let mut smallest = DVec3::splat(f64::INFINITY);
        for p in media {
            let c = [
                p.rayleigh_scattering_per_m(),
                p.mie.as_ref().map_or(DVec3::ZERO, |m| m.extinction_per_m),
                p.absorption
                    .as_ref()
                    .map_or(DVec3::ZERO, |a| a.extinction_per_m),
            ];
            largest = largest.max(DVec3::from_array(c.map(|v| v.max_element())));
            smallest = smallest.min(DVec3::from_array(c.map(|v| v.min_element())));
        }
        ExtinctionEnvelope {
            largest_per_m: largest,
            smallest_per_m: smallest.min(largest),
        }
    }
}

/// ∫ ρ dt over the piece `s` of (r, μ) for the Rayleigh, Mie and absorption
/// profiles, m (the optical depths of unit coefficients).
fn segment_density_integrals(
    params: &AtmosphereParameters,
    quad: &RayQuadrature,
    r: f64,
    mu: f64,
    s: Segment,
) -> DVec3 {
    let absorption = |h: f64| {
        params
            .absorption
            .as_ref()
            .map_or(0.0, |a| a.density.density(h))
    };
    quad.segment_nodes(s)
        .map(|(t, w)| {
            let h = radius_at(r, mu, t) - params.bottom_radius_m;
            DVec3::new(
                params.rayleigh_density(h),
                params.mie_density(h),
                absorption(h),
            ) * w
        })
        .sum()
}

/// The pieces of a scattering integral over [0, d] along (r, μ): the
/// intervals of [`RayQuadrature::intervals`] cut on the ladder of
/// [`ladder_piece_end`] (no piece longer than the geometric pieces of
/// [`RayQuadrature::segments`]) in the optical depth of the envelope's
/// largest coefficients, up to [`NEGLIGIBLE_OPTICAL_DEPTH`] in its
/// smallest. `params` gives the density profiles, which every medium of a
/// chain shares.
pub fn scattering_segments(
    envelope: &ExtinctionEnvelope,
    params: &AtmosphereParameters,
    quad: &RayQuadrature,
    r: f64,
    mu: f64,
    d: f64,
    out: &mut Vec<Segment>,
) {
    let mut intervals = Vec::new();
    quad.intervals(r, mu, d, &mut intervals);
    out.clear();
    let (mut deepest, mut shallowest) = (0.0, 0.0);
    for s in intervals {
        if shallowest >= NEGLIGIBLE_OPTICAL_DEPTH {
            break;
        }
        let integrals = segment_density_integrals(params, quad, r, mu, s);
        let tau = envelope.largest_per_m.dot(integrals);
        shallowest += envelope.smallest_per_m.dot(integrals);
        let max_len = (s.t1 - s.t0) / quad.geometric_pieces(s) as f64;
        let mut t0 = s.t0;
        for k in 0.. {
            let t1 = ladder_piece_end(t0, s, k, max_len, tau, deepest);
            out.push(Segment { t0, t1 });
            deepest += tau * (t1 - t0) / (s.t1 - s.t0);
            if t1 >= s.t1 {
                break;
            }
            t0 = t1;
        }
    }
}

/// Quadrature nodes along (r, μ) on the pieces `segs` (from
/// [`scattering_segments`]) with per-node transmittance.
pub fn trace_path(
    params: &AtmosphereParameters,
    quad: &RayQuadrature,
    r: f64,
    mu: f64,
    segs: &[Segment],
    out: &mut Vec<PathNode>,
) {
    out.clear();
    let mut depth_before = DVec3::ZERO;
    for &s in segs {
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
