//! Single scattering integrated along each view ray at evaluation, not
//! read from a table (the paper's eq. 8 with J restricted to direct
//! sunlight, Bruneton 2017 `ComputeSingleScattering`, per query):
//!
//! L₁(x, v) = E_sun Σ_i β_s,i p_i(ν) ∫₀ᵈ T(x, y) T_sun(y) ρ_i(h_y) dt
//!
//! with the real phase functions (no δ-M truncation) and the exact edge of
//! the planet's shadow. The tables interpolate L₁ across the terminator,
//! where it falls faster than exponentially in μs, and across its
//! aureole in ν; here neither axis exists. The tables then carry only the
//! light scattered more than once ([`crate::tables::TableSet::multiple_scattering`]).

use super::AtmosphereModel;
use crate::math::exp_poly;
use crate::physics::phase::rayleigh_phase;
use crate::precompute::path::{scattering_segments, trace_path, PathNode};
use crate::precompute::quadrature::Segment;
use crate::tables::lookup::SunLookup;
use glam::DVec3;

/// Distances t ∈ (0, d) where the ray (r, μ) crosses the edge of the
/// planet's shadow (the cylinder of the bottom radius behind the planet
/// along −sun, a point sun): the roots of
/// |p(t)|² − (p(t)·s)² = R² with p(t)·s < 0, where |p|² = r² + 2rμt + t²
/// and p·s = r μs + t ν. At most two, ascending.
pub fn shadow_crossings(r: f64, mu: f64, mu_s: f64, nu: f64, bottom_m: f64, d: f64) -> [f64; 2] {
    let a = 1.0 - nu * nu;
    let b = r * mu - r * mu_s * nu;
    let c = r * r * (1.0 - mu_s * mu_s) - bottom_m * bottom_m;
    let mut out = [f64::NAN; 2];
    if a <= 1e-12 {
        return out;
    }
    let disc = b * b - a * c;
    if disc <= 0.0 {
        return out;
    }
    let s = disc.sqrt();
    // Stable roots of a t² + 2 b t + c.
    let q = -(b + b.signum() * s);
    let (t0, t1) = if q != 0.0 {
        let (x, y) = (q / a, c / q);
        (x.min(y), x.max(y))
    } else {
        (-s / a, s / a)
    };
    for (o, t) in out.iter_mut().zip([t0, t1]) {
        if t > 0.0 && t < d && r * mu_s + t * nu < 0.0 {
            *o = t;
        }
    }
    out
}

/// `segs` with every piece that contains one of `cuts` split there.
fn split_at(segs: &mut Vec<Segment>, cuts: [f64; 2]) {
    for t in cuts.into_iter().filter(|t| t.is_finite()) {
        if let Some(k) = segs.iter().position(|s| s.t0 < t && t < s.t1) {
            let s = segs[k];
            segs[k] = Segment { t0: s.t0, t1: t };
            segs.insert(k + 1, Segment { t0: t, t1: s.t1 });
        }
    }
}

impl AtmosphereModel {
    /// Single-scattered sunlight, W m⁻² sr⁻¹ nm⁻¹, along (r, μ) over
    /// [0, d] m with the sun at zenith cosine μs and view–sun cosine ν
    /// (the module's equation). The nodes are the tables' own
    /// (`path::scattering_segments`, Gauss–Legendre on each piece, the
    /// transmittance back to the ray origin a direct integral), with the
    /// pieces cut where the ray enters or leaves the planet's shadow.
    pub fn single_scattering(&self, r: f64, mu: f64, mu_s: f64, nu: f64, d: f64) -> DVec3 {
        if d <= 0.0 {
            return DVec3::ZERO;
        }
        let p = &self.params;
        let mut segs = Vec::new();
        scattering_segments(&self.envelope, p, &self.quad, r, mu, d, &mut segs);
        split_at(
            &mut segs,
            shadow_crossings(r, mu, mu_s, nu, p.bottom_radius_m, d),
        );
        let mut nodes: Vec<PathNode> = Vec::with_capacity(4 * segs.len());
        trace_path(p, &self.quad, r, mu, &segs, &mut nodes);
        let (mut rayleigh, mut mie) = (DVec3::ZERO, DVec3::ZERO);
        for n in &nodes {
            let mu_s_t = ((r * mu_s + n.t * nu) / n.r).clamp(-1.0, 1.0);
            let sun = SunLookup::new(
                &self.tables.optical_depth,
                &self.tgrid,
                p.sun_angular_radius_rad,
                n.r,
                mu_s_t,
            );
            let Some(visible) = sun.visible() else {
                continue;
            };
            let tau = n.optical_depth + self.tables.optical_depth.sample_at(sun.weights());
            let t = DVec3::new(exp_poly(-tau.x), exp_poly(-tau.y), exp_poly(-tau.z));
            let w = visible * n.weight;
            rayleigh += t * (w * n.rayleigh_density);
            mie += t * (w * n.mie_density);
        }
        p.solar_irradiance
            * (rayleigh * p.rayleigh_scattering_per_m() * rayleigh_phase(nu)
                + mie * p.mie_scattering_per_m() * p.mie_phase(nu))
    }
}

#[cfg(test)]
mod tests {
    use super::shadow_crossings;

    /// The crossings lie on the shadow's edge: distance R from the axis,
    /// behind the planet.
    #[test]
    fn shadow_crossings_lie_on_the_cylinder() {
        let (big_r, r) = (6.36e6, 6.37e6);
        let mut found = 0;
        for (mu, mu_s, nu) in [(0.1, -0.05, -0.3), (0.02, -0.1, -0.9), (0.5, -0.2, 0.1)] {
            for t in shadow_crossings(r, mu, mu_s, nu, big_r, 1e7) {
                if !t.is_finite() {
                    continue;
                }
                found += 1;
                let r2 = r * r + 2.0 * r * mu * t + t * t;
                let along = r * mu_s + t * nu;
                assert!(along < 0.0);
                let off_axis = (r2 - along * along).sqrt();
                assert!((off_axis / big_r - 1.0).abs() < 1e-9, "{off_axis}");
            }
        }
        assert!(found >= 2, "{found}");
    }
}
