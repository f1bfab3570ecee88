//! One path of the estimator: from the camera (or a surface point) back
//! toward the light, with next-event estimation to the point sun at every
//! scattering or ground event, and the radiance counted per order.
//!
//! The path carries a per-channel weight β. A free flight multiplies it by
//! T(t) / pdf(t) (spectral MIS, see [`crate::medium::Segment::sample`]); a
//! scattering event by σ_s p(ν) / q(ω), q the direction density; a ground
//! bounce (Lambertian, cosine-sampled) by the albedo. At each event the sun
//! adds β · f · E_sun · T_sun, f the event's σ_s p or ρ/π · cos.

use crate::medium::{Flight, Medium};
use crate::sampling::{around, cosine_hemisphere, BinnedPhase, Rng};
use aresky_atmosphere::physics::phase::rayleigh_phase;
use glam::{BVec3, DVec3};
use std::f64::consts::PI;

/// Orders reported separately (1 … this).
pub const REPORTED_ORDERS: usize = 10;
/// Paths are cut at this many events.
pub const MAX_EVENTS: usize = 60;
/// Share of scattering directions drawn uniformly over the sphere (bounds
/// the weights where the binned phase is small).
const UNIFORM_SHARE: f64 = 0.1;
/// Events after which Russian roulette may end a path.
const ROULETTE_AFTER: usize = 6;

/// The radiance one path estimates, per channel, in total and per order.
#[derive(Debug, Clone, Copy)]
pub struct PathSample {
    pub total: DVec3,
    pub orders: [DVec3; REPORTED_ORDERS],
    /// Orders ≥ 2 of light that was only ever scattered inside the forward
    /// peak: every deflection, the last toward the sun included, within the
    /// channel's peak angle ([`Tracer::peak_cos`]), and no ground. δ-M
    /// counts this light as the unscattered beam.
    pub peak: DVec3,
}

impl PathSample {
    pub fn zero() -> Self {
        PathSample {
            total: DVec3::ZERO,
            orders: [DVec3::ZERO; REPORTED_ORDERS],
            peak: DVec3::ZERO,
        }
    }

    pub fn scale(&mut self, k: f64) {
        self.total *= k;
        self.orders.iter_mut().for_each(|o| *o *= k);
        self.peak *= k;
    }

    /// Adds an event's light `v`; `peak` marks the channels where it
    /// counts as peak-only light.
    fn add(&mut self, order: usize, v: DVec3, peak: BVec3) {
        if !v.is_finite() {
            return;
        }
        self.total += v;
        if (1..=REPORTED_ORDERS).contains(&order) {
            self.orders[order - 1] += v;
        }
        if order >= 2 {
            self.peak += DVec3::select(peak, v, DVec3::ZERO);
        }
    }
}

/// Samplers shared by all paths of an atmosphere.
pub struct Tracer {
    pub medium: Medium,
    rayleigh: BinnedPhase,
    mie: Option<BinnedPhase>,
    /// cos θ_c per channel: a deflection by less than θ_c is inside the
    /// forward peak (1: nothing is; see [`PathSample::peak`]).
    pub peak_cos: DVec3,
}

/// How the first flight of a path is sampled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// In-scattering along a view segment only: a collision is forced on
    /// it, and its end (ground or point) adds nothing.
    ViewSegment { length_m: f64 },
    /// Light arriving at a surface point from this direction, all of it:
    /// sky, and the ground where the ray meets it.
    Incoming,
}

impl Tracer {
    pub fn new(medium: Medium) -> Self {
        let mie = medium.params.mie.as_ref().map(|_| {
            let p = &medium.params;
            BinnedPhase::new(|mu| p.mie_phase(mu).element_sum() / 3.0)
        });
        Tracer {
            rayleigh: BinnedPhase::new(rayleigh_phase),
            mie,
            medium,
            peak_cos: DVec3::ONE,
        }
    }

    /// Density q(ω') of the direction sampler at a point with channel-mean
    /// scattering shares (w_R, w_M), for scattering cosine `mu`.
    fn direction_pdf(&self, w_mie: f64, mu: f64) -> f64 {
        let binned = match &self.mie {
            Some(m) => (1.0 - w_mie) * self.rayleigh.pdf(mu) + w_mie * m.pdf(mu),
            None => self.rayleigh.pdf(mu),
        };
        (1.0 - UNIFORM_SHARE) * binned + UNIFORM_SHARE / (4.0 * PI)
    }

    fn sample_direction(&self, rng: &mut Rng, dir: DVec3, w_mie: f64) -> DVec3 {
        let u = rng.uniform();
        let mu = if u < UNIFORM_SHARE {
            2.0 * rng.uniform() - 1.0
        } else {
            let phase = match &self.mie {
                Some(m) if rng.uniform() < w_mie => m,
                _ => &self.rayleigh,
            };
            phase.sample_mu(rng.uniform(), rng.uniform())
        };
        around(dir, mu, 2.0 * PI * rng.uniform())
    }

    /// One path from `origin` (inside the atmosphere) along unit `dir`.
    pub fn trace(
        &self,
        rng: &mut Rng,
        origin: DVec3,
        dir: DVec3,
        sun: DVec3,
        start: Start,
    ) -> PathSample {
        let m = &self.medium;
        let p = &m.params;
        let e_sun = p.solar_irradiance;
        let albedo = p.ground_albedo;
        let mut out = PathSample::zero();
        let (mut x, mut d) = (origin, dir);
        let mut beta = DVec3::ONE;
        let mut first = true;
        // The cosine of the largest deflection so far (−1 once grounded).
        let mut widest = 1.0f64;
        let none = BVec3::FALSE;
        for event in 1..=MAX_EVENTS {
            let (t_end, ground) = match (first, start) {
                (true, Start::ViewSegment { length_m }) => {
                    let (t, g) = m.exit(x, d);
                    (t.min(length_m), g && t <= length_m)
                }
                _ => m.exit(x, d),
            };
            if t_end <= 0.0 && !ground {
                break;
            }
            let forced = first && matches!(start, Start::ViewSegment { .. });
            let seg = m.segment(x, d, t_end);
            match seg.sample(rng.uniform(), rng.uniform(), forced) {
                Flight::Empty => break,
                Flight::Collision { t, weight } => {
                    beta *= weight;
                    x += d * t;
                    let c = m.at(x.length());
                    // Next event: the sun.
                    let t_sun = m.sun_transmittance(x, sun);
                    if t_sun.max_element() > 0.0 {
                        let nu = d.dot(sun);
                        let f = m.scattering_phase(&c, nu);
                        let peak = DVec3::splat(widest.min(nu)).cmpgt(self.peak_cos);
                        out.add(event, beta * f * e_sun * t_sun, peak);
                    }
                    // Continue.
                    let (sr, sm) = (
                        c.rayleigh_scattering.element_sum(),
                        c.mie_scattering.element_sum(),
                    );
                    if sr + sm <= 0.0 {
                        break;
                    }
                    let w_mie = sm / (sr + sm);
                    let next = self.sample_direction(rng, d, w_mie);
                    let mu = d.dot(next);
                    beta *= m.scattering_phase(&c, mu) / self.direction_pdf(w_mie, mu);
                    widest = widest.min(mu);
                    d = next;
                }
                Flight::Through { weight } => {
                    if !ground || albedo.max_element() <= 0.0 {
                        break;
                    }
                    beta *= weight;
                    // On the ground sphere exactly.
                    let g = x + d * t_end;
                    x = g * (m.bottom_m / g.length());
                    let n = x / m.bottom_m;
                    let cos_sun = n.dot(sun);
                    if cos_sun > 0.0 {
                        let t_sun = m.sun_transmittance(x, sun);
                        out.add(event, beta * albedo / PI * cos_sun * e_sun * t_sun, none);
                    }
                    widest = -1.0;
                    // Lambertian bounce: ρ/π · cos / (cos/π) = ρ.
                    beta *= albedo;
                    d = cosine_hemisphere(rng, n);
                }
            }
            first = false;
            if event >= ROULETTE_AFTER {
                let survive = beta.max_element().min(1.0);
                if survive <= 0.0 || rng.uniform() >= survive {
                    break;
                }
                beta /= survive;
            }
        }
        out
    }
}
