//! The atmosphere as a participating medium for path tracing: coefficients
//! and phase functions at a point (from the shared physics), and rays cut
//! into pieces on which the optical depth is integrated accurately and
//! from which free-flight distances are sampled.
//!
//! Nothing here touches the precomputed tables or their quadrature: the
//! pieces, the Gauss–Legendre rule and the sampling are this crate's own.

use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::physics::phase::rayleigh_phase;
use glam::DVec3;

/// Gauss–Legendre nodes and weights on [−1, 1], 4 points (exact for
/// polynomials of degree 7). A piece spans at most a factor 1.6 in altitude
/// above the first level, so the density changes by a few e-folds at most
/// on it: < 1e-7 relative error in optical depth (the validation tests
/// compare against 4000-interval Simpson integrals).
const GL_X: [f64; 4] = [
    -0.861_136_311_594_052_6,
    -0.339_981_043_584_856_3,
    0.339_981_043_584_856_3,
    0.861_136_311_594_052_6,
];
const GL_W: [f64; 4] = [
    0.347_854_845_137_453_9,
    0.652_145_154_862_546_1,
    0.652_145_154_862_546_1,
    0.347_854_845_137_453_9,
];

/// Scattering and extinction at a point, m⁻¹ per channel.
#[derive(Debug, Clone, Copy)]
pub struct Coefficients {
    pub rayleigh_scattering: DVec3,
    pub mie_scattering: DVec3,
    pub extinction: DVec3,
}

/// The medium of one atmosphere.
pub struct Medium {
    pub params: AtmosphereParameters,
    pub bottom_m: f64,
    pub top_m: f64,
    /// Radii (m) where rays are cut, ascending: density kinks and a
    /// geometric ladder of altitudes from a quarter of the smallest scale
    /// height.
    cut_radii_m: Vec<f64>,
}

impl Medium {
    pub fn new(params: AtmosphereParameters) -> Self {
        let (bottom, top) = (params.bottom_radius_m, params.top_radius_m);
        let thickness = top - bottom;
        let mut levels: Vec<f64> = params
            .profiles()
            .flat_map(|p| p.kink_altitudes_m())
            .collect();
        let h_min = params
            .profiles()
            .filter_map(|p| p.min_scale_height_m())
            .fold(thickness, f64::min);
        let mut h = (h_min / 4.0).min(thickness / 16.0);
        while h < thickness {
            levels.push(h);
            h *= 1.6;
        }
        let mut cut_radii_m: Vec<f64> = levels
            .into_iter()
            .filter(|&l| l > 0.0 && l < thickness)
            .map(|l| bottom + l)
            .collect();
        cut_radii_m.sort_by(f64::total_cmp);
        cut_radii_m.dedup_by(|a, b| (*a - *b).abs() < 1e-9 * thickness);
        Medium {
            params,
            bottom_m: bottom,
            top_m: top,
            cut_radii_m,
        }
    }

    /// Coefficients at radius `r_m`.
    pub fn at(&self, r_m: f64) -> Coefficients {
        let h = r_m - self.bottom_m;
        Coefficients {
            rayleigh_scattering: self.params.rayleigh_scattering_at(h),
            mie_scattering: self.params.mie_scattering_at(h),
            extinction: self.params.extinction_at(h),
        }
    }

    /// σ_s p: the scattering coefficient times the phase function, per
    /// channel, m⁻¹ sr⁻¹, for scattering cosine `nu`.
    pub fn scattering_phase(&self, c: &Coefficients, nu: f64) -> DVec3 {
        c.rayleigh_scattering * rayleigh_phase(nu) + c.mie_scattering * self.params.mie_phase(nu)
    }

    /// The cuts of the ray `origin + t·dir` over [0, `t_max`]: its ends, its
    /// lowest point and where it crosses the cut radii, ascending, into
    /// `cuts` (cleared first).
    fn cuts(&self, origin: DVec3, dir: DVec3, t_max: f64, cuts: &mut Vec<f64>) {
        cuts.clear();
        cuts.extend([0.0, t_max]);
        let b = origin.dot(dir);
        // Squared distance of closest approach, without cancellation.
        let perp2 = origin.cross(dir).length_squared();
        if -b > 0.0 && -b < t_max {
            cuts.push(-b);
        }
        for &rl in &self.cut_radii_m {
            let disc = rl * rl - perp2;
            if disc < 0.0 {
                continue;
            }
            let s = disc.sqrt();
            for t in [-b - s, -b + s] {
                if t > 0.0 && t < t_max {
                    cuts.push(t);
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        cuts.dedup_by(|a, b| *a - *b <= 1e-9 * t_max.max(1.0));
    }

    /// The ray `origin + t·dir`, t ∈ [0, `t_max`], cut into pieces with their
    /// optical depths.
    pub fn segment(&self, origin: DVec3, dir: DVec3, t_max: f64) -> Segment<'_> {
        let mut cuts = Vec::with_capacity(2 * self.cut_radii_m.len() + 3);
        self.cuts(origin, dir, t_max, &mut cuts);
        let mut cumulative = vec![DVec3::ZERO; cuts.len()];
        for k in 1..cuts.len() {
            cumulative[k] = cumulative[k - 1] + self.integrate(origin, dir, cuts[k - 1], cuts[k]);
        }
        Segment {
            medium: self,
            origin,
            dir,
            cuts,
            cumulative,
        }
    }

    /// Optical depth of the ray over [0, `t_max`] (a segment's total,
    /// without keeping its pieces).
    pub fn optical_depth(&self, origin: DVec3, dir: DVec3, t_max: f64) -> DVec3 {
        thread_local! {
            static CUTS: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
        }
        CUTS.with(|c| {
            let mut cuts = c.borrow_mut();
            self.cuts(origin, dir, t_max, &mut cuts);
            cuts.windows(2)
                .map(|w| self.integrate(origin, dir, w[0], w[1]))
                .sum()
        })
    }

    /// ∫ σ_t dt over [a, b] along the ray (Gauss–Legendre).
    fn integrate(&self, origin: DVec3, dir: DVec3, a: f64, b: f64) -> DVec3 {
        let (half, mid) = (0.5 * (b - a), 0.5 * (b + a));
        let mut sum = DVec3::ZERO;
        for (x, w) in GL_X.iter().zip(GL_W) {
            let p = origin + dir * (mid + half * x);
            sum += self.params.extinction_at(p.length() - self.bottom_m) * w;
        }
        sum * half
    }

    /// Distance along `dir` from `origin` (inside the top sphere) to the
    /// ground sphere, if the ray meets it ahead.
    pub fn ground_distance(&self, origin: DVec3, dir: DVec3) -> Option<f64> {
        let b = origin.dot(dir);
        if b >= 0.0 {
            return None;
        }
        let disc = self.bottom_m * self.bottom_m - origin.cross(dir).length_squared();
        if disc < 0.0 {
            return None;
        }
        let t = -b - disc.sqrt();
        (t > 0.0).then_some(t)
    }

    /// Distance along `dir` from `origin` (inside the top sphere) to where
    /// the ray leaves the atmosphere.
    pub fn top_distance(&self, origin: DVec3, dir: DVec3) -> f64 {
        let b = origin.dot(dir);
        let disc = (self.top_m * self.top_m - origin.cross(dir).length_squared()).max(0.0);
        (-b + disc.sqrt()).max(0.0)
    }

    /// Where the ray ends inside the atmosphere: (distance, meets the ground).
    pub fn exit(&self, origin: DVec3, dir: DVec3) -> (f64, bool) {
        match self.ground_distance(origin, dir) {
            Some(t) => (t, true),
            None => (self.top_distance(origin, dir), false),
        }
    }

    /// Moves a point outside the atmosphere along `dir` to where it enters;
    /// `None` if the ray misses the atmosphere. Returns (point, distance moved).
    pub fn enter(&self, origin: DVec3, dir: DVec3) -> Option<(DVec3, f64)> {
        let r = origin.length();
        if r <= self.top_m {
            return Some((origin, 0.0));
        }
        let b = origin.dot(dir);
        let disc = self.top_m * self.top_m - origin.cross(dir).length_squared();
        if b >= 0.0 || disc < 0.0 {
            return None;
        }
        let t = -b - disc.sqrt();
        let p = origin + dir * t;
        // On the top sphere exactly, against rounding.
        Some((p * (self.top_m / p.length()), t))
    }

    /// Transmittance from `origin` along unit `dir` over `length_m` (may
    /// be infinite), for any origin: the part outside the atmosphere is
    /// clear, and 0 where the ground sphere is in the way.
    pub fn ray_transmittance(&self, origin: DVec3, dir: DVec3, length_m: f64) -> DVec3 {
        if self
            .ground_distance(origin, dir)
            .is_some_and(|t| t < length_m)
        {
            return DVec3::ZERO;
        }
        let Some((p, moved)) = self.enter(origin, dir) else {
            return DVec3::ONE;
        };
        let length = (length_m - moved).min(self.top_distance(p, dir));
        if length <= 0.0 {
            return DVec3::ONE;
        }
        (-self.optical_depth(p, dir, length)).exp()
    }

    /// Transmittance of sunlight to `point`: 0 where the planet hides the
    /// (point) sun.
    pub fn sun_transmittance(&self, point: DVec3, sun: DVec3) -> DVec3 {
        self.ray_transmittance(point, sun, f64::INFINITY)
    }
}

/// A ray cut into pieces, with the optical depth at each cut.
pub struct Segment<'a> {
    medium: &'a Medium,
    origin: DVec3,
    dir: DVec3,
    cuts: Vec<f64>,
    /// Optical depth from 0 to each cut, per channel.
    cumulative: Vec<DVec3>,
}

/// A free-flight sample along a segment.
pub enum Flight {
    /// A collision at distance `t` with per-channel weight T(t) / pdf(t), m.
    Collision { t: f64, weight: DVec3 },
    /// No collision before the end; weight T(end) / P(no collision).
    Through { weight: DVec3 },
    /// Nothing can scatter on this segment (forced sampling only).
    Empty,
}

impl Segment<'_> {
    /// Optical depth of the whole segment, per channel.
    pub fn total(&self) -> DVec3 {
        *self.cumulative.last().expect("at least two cuts")
    }

    pub fn length(&self) -> f64 {
        *self.cuts.last().expect("at least two cuts")
    }

    /// Exact optical depth from 0 to `t`.
    pub fn optical_depth(&self, t: f64) -> DVec3 {
        let k = self.piece_of(t);
        self.cumulative[k]
            + self
                .medium
                .integrate(self.origin, self.dir, self.cuts[k], t)
    }

    /// The piece k with cuts[k] ≤ t < cuts[k + 1].
    fn piece_of(&self, t: f64) -> usize {
        let n = self.cuts.len() - 1;
        self.cuts.partition_point(|&c| c <= t).clamp(1, n) - 1
    }

    /// Channel `j`'s sampling density σ̃ e^{−τ̃(t)} (σ̃ constant per piece,
    /// so that τ̃ = τ at every cut) — known exactly, which keeps the
    /// estimator unbiased whatever the density looks like inside a piece.
    fn density(&self, j: usize, t: f64) -> f64 {
        let k = self.piece_of(t);
        let dt = self.cuts[k + 1] - self.cuts[k];
        let (c0, c1) = (self.cumulative[k][j], self.cumulative[k + 1][j]);
        let sigma = if dt > 0.0 { (c1 - c0) / dt } else { 0.0 };
        sigma * (-(c0 + sigma * (t - self.cuts[k]))).exp()
    }

    /// Inverts τ̃_j(t) = `tau`; `None` past the end.
    fn invert(&self, j: usize, tau: f64) -> Option<f64> {
        if tau >= self.total()[j] {
            return None;
        }
        let k = self
            .cumulative
            .partition_point(|c| c[j] <= tau)
            .clamp(1, self.cuts.len() - 1)
            - 1;
        let (c0, c1) = (self.cumulative[k][j], self.cumulative[k + 1][j]);
        let dt = self.cuts[k + 1] - self.cuts[k];
        let f = if c1 > c0 { (tau - c0) / (c1 - c0) } else { 0.0 };
        Some(self.cuts[k] + f.clamp(0.0, 1.0) * dt)
    }

    /// Samples a free flight by spectral MIS: a channel chosen uniformly
    /// among those that can collide, its distance density, and the weight
    /// against the mixture of all of them (Wilkie et al. 2014, one-sample
    /// balance heuristic). With `forced`, a collision is sampled on the
    /// segment (for the view ray, whose end point is not wanted).
    pub fn sample(&self, u_channel: f64, u_distance: f64, forced: bool) -> Flight {
        let total = self.total();
        let p_collide: [f64; 3] = std::array::from_fn(|j| 1.0 - (-total[j]).exp());
        // The channels that can collide, without allocating (a hot path).
        let mut channels = [0usize; 3];
        let mut count = 0;
        for (j, &p) in p_collide.iter().enumerate() {
            if !forced || p > 0.0 {
                channels[count] = j;
                count += 1;
            }
        }
        let active = &channels[..count];
        if active.is_empty() {
            return Flight::Empty;
        }
        let j = active[((u_channel * active.len() as f64) as usize).min(active.len() - 1)];
        let n = active.len() as f64;
        let tau = if forced {
            -(-u_distance * p_collide[j]).ln_1p()
        } else {
            -(-u_distance).ln_1p()
        };
        match self.invert(j, tau) {
            Some(t) => {
                let pdf: f64 = active
                    .iter()
                    .map(|&i| {
                        let d = self.density(i, t);
                        if forced {
                            d / p_collide[i]
                        } else {
                            d
                        }
                    })
                    .sum::<f64>()
                    / n;
                if pdf <= 0.0 || !pdf.is_finite() {
                    return Flight::Empty;
                }
                Flight::Collision {
                    t,
                    weight: (-self.optical_depth(t)).exp() / pdf,
                }
            }
            None if forced => Flight::Empty,
            None => {
                let p_through = active.iter().map(|&i| (-total[i]).exp()).sum::<f64>() / n;
                Flight::Through {
                    weight: (-total).exp() / p_through,
                }
            }
        }
    }
}
