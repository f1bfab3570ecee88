//! Quadrature along rays through a stratified atmosphere.
//!
//! Densities fall off exponentially with altitude (scale heights down to
//! ~1 km) and may have kinks at layer boundaries (ozone), while rays run for
//! up to thousands of km. A uniform rule (the paper's 50-sample trapezoid)
//! puts one or two samples in the bottom kilometre of a slant ray. Here a ray
//! is cut where it crosses a set of altitude levels — every density kink
//! (layer boundaries, clamps of linear layers)
//! and a geometric ladder h₀·2^k anchored at a quarter of the smallest scale
//! height — and at its lowest point (tangent point), and each piece gets a
//! Gauss–Legendre rule. Pieces longer than `max_segment_m` (twice the
//! thickness, at least an eighth of the horizon length) are split so that
//! factors that vary along the ray (sunlight transmittance) are resolved too.
//! The scattering integrals cut these intervals further where their optical
//! depth is large (`path::scattering_segments`).
//! The convergence is tested against brute-force integrals in `tests/`.

use crate::params::AtmosphereParameters;
use crate::physics::geometry::{safe_sqrt, Shell};

/// Gauss–Legendre nodes and weights on [−1, 1] (Newton iteration on P_n).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 1 { z } else { p1 };
            let pnm1 = if n == 1 { 1.0 } else { p0 };
            dp = n as f64 * (z * pn - pnm1) / (z * z - 1.0);
            let dz = pn / dp;
            z -= dz;
            if dz.abs() < 1e-15 {
                break;
            }
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    if n == 1 {
        return (vec![0.0], vec![2.0]);
    }
    (x, w)
}

/// A piece [t0, t1] of a ray with its quadrature nodes.
#[derive(Debug, Clone, Copy)]
pub struct Segment {
    pub t0: f64,
    pub t1: f64,
}

/// Builds quadrature nodes along rays of one atmosphere.
#[derive(Debug, Clone)]
pub struct RayQuadrature {
    shell: Shell,
    /// Altitudes (m above the ground) where rays are cut, ascending.
    levels_m: Vec<f64>,
    gl_x: Vec<f64>,
    gl_w: Vec<f64>,
    max_segment_m: f64,
}

impl RayQuadrature {
    /// `order`: Gauss–Legendre points per piece.
    pub fn new(params: &AtmosphereParameters, order: usize) -> Self {
        let shell = params.shell();
        let thickness = shell.top_radius_m - shell.bottom_radius_m;
        let mut levels: Vec<f64> = params
            .profiles()
            .flat_map(|p| p.kink_altitudes_m())
            .collect();
        let h_min = params
            .profiles()
            .filter_map(|p| p.min_scale_height_m())
            .reduce(f64::min)
            .unwrap_or(thickness / 8.0)
            .min(thickness / 8.0);
        let mut h = h_min / 4.0;
        while h < thickness {
            levels.push(h);
            h *= 2.0;
        }
        levels.retain(|&l| l > 0.0 && l < thickness);
        levels.sort_by(f64::total_cmp);
        levels.dedup_by(|a, b| (*a - *b).abs() < 1e-6 * thickness);
        let (gl_x, gl_w) = gauss_legendre(order.max(1));
        RayQuadrature {
            shell,
            levels_m: levels,
            gl_x,
            gl_w,
            // Twice the thickness, or an eighth of the horizon length in a
            // thin shell, so that no ray has more than ~16 pieces: the cost
            // does not grow as the atmosphere thins (a 1 m shell has 2.6 km
            // long horizontal rays).
            max_segment_m: (thickness * 2.0).max(shell.horizon_length_m() / 8.0),
        }
    }

    pub fn order(&self) -> usize {
        self.gl_x.len()
    }

    /// Altitudes (m above the ground) where rays are cut, ascending.
    pub fn levels_m(&self) -> &[f64] {
        &self.levels_m
    }

    /// Gauss–Legendre nodes on [−1, 1] and their weights.
    pub fn rule(&self) -> (&[f64], &[f64]) {
        (&self.gl_x, &self.gl_w)
    }

    /// Longest piece of a ray given one rule, m.
    pub fn max_segment_m(&self) -> f64 {
        self.max_segment_m
    }

    /// The pieces of the ray (r, μ) over [0, d]: each interval between two
    /// cuts in [`RayQuadrature::geometric_pieces`] equal pieces.
    pub fn segments(&self, r: f64, mu: f64, d: f64, out: &mut Vec<Segment>) {
        let mut intervals = Vec::new();
        self.intervals(r, mu, d, &mut intervals);
        out.clear();
        for s in intervals {
            let n = self.geometric_pieces(s);
            let step = (s.t1 - s.t0) / n as f64;
            out.extend((0..n).map(|k| Segment {
                t0: s.t0 + k as f64 * step,
                t1: if k + 1 == n {
                    s.t1
                } else {
                    s.t0 + (k + 1) as f64 * step
                },
            }));
        }
    }

    /// Pieces an interval is split into so that none is longer than
    /// `max_segment_m`.
    pub fn geometric_pieces(&self, s: Segment) -> usize {
        ((s.t1 - s.t0) / self.max_segment_m).ceil().max(1.0) as usize
    }

    /// The intervals of the ray (r, μ) over [0, d] between its cuts (the
    /// tangent point and the levels), in order, none shorter than 1e-9 d.
    pub fn intervals(&self, r: f64, mu: f64, d: f64, out: &mut Vec<Segment>) {
        out.clear();
        if d <= 0.0 {
            return;
        }
        let mut cuts: Vec<f64> = Vec::with_capacity(2 * self.levels_m.len() + 4);
        cuts.push(0.0);
        cuts.push(d);
        let r_mu = r * mu;
        let tangent = -r_mu;
        if tangent > 0.0 && tangent < d {
            cuts.push(tangent);
        }
        for &l in &self.levels_m {
            let rl = self.shell.bottom_radius_m + l;
            let disc = r_mu * r_mu - r * r + rl * rl;
            if disc < 0.0 {
                continue;
            }
            let s = safe_sqrt(disc);
            for t in [-r_mu - s, -r_mu + s] {
                if t > 0.0 && t < d {
                    cuts.push(t);
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        out.extend(
            cuts.windows(2)
                .filter(|w| w[1] - w[0] > 1e-9 * d)
                .map(|w| Segment { t0: w[0], t1: w[1] }),
        );
    }

    /// Gauss–Legendre nodes (t, weight) of one piece.
    #[inline]
    pub fn segment_nodes(&self, s: Segment) -> impl Iterator<Item = (f64, f64)> + '_ {
        let half = 0.5 * (s.t1 - s.t0);
        let mid = 0.5 * (s.t1 + s.t0);
        self.gl_x
            .iter()
            .zip(&self.gl_w)
            .map(move |(&x, &w)| (mid + half * x, half * w))
    }

    /// All nodes (t, weight) covering [0, d] along (r, μ).
    pub fn nodes(&self, r: f64, mu: f64, d: f64, out: &mut Vec<(f64, f64)>) {
        let mut segs = Vec::new();
        self.segments(r, mu, d, &mut segs);
        out.clear();
        for s in segs {
            out.extend(self.segment_nodes(s));
        }
    }
}
