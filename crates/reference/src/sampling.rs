//! Random numbers and direction sampling.
//!
//! Scattering directions are drawn from a binned version of each phase
//! function (bins uniform in sin(θ/2), fine at the forward peak), mixed
//! with a uniform share. The density of that mixture is known exactly, and
//! the true phase function enters the weight, so the estimator stays
//! unbiased however coarse the bins are.

use glam::DVec3;
use std::f64::consts::PI;

/// xoshiro256++ seeded by splitmix64: reproducible per (seed, query, path).
pub struct Rng([u64; 4]);

impl Rng {
    pub fn new(seed: u64, stream: u64, index: u64) -> Self {
        let mut x = seed ^ stream.rotate_left(21) ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15);
        let mut split = || {
            x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = x;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        };
        Rng([split(), split(), split(), split()])
    }

    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.0;
        let out = (s[0].wrapping_add(s[3])).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        out
    }

    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// An orthonormal basis (e1, e2) perpendicular to unit `n`.
pub fn basis(n: DVec3) -> (DVec3, DVec3) {
    let e1 = n.any_orthonormal_vector();
    (e1, n.cross(e1))
}

/// The direction at cosine `mu` from unit `axis`, azimuth `phi`.
pub fn around(axis: DVec3, mu: f64, phi: f64) -> DVec3 {
    let (e1, e2) = basis(axis);
    let s = (1.0 - mu * mu).max(0.0).sqrt();
    (axis * mu + (e1 * phi.cos() + e2 * phi.sin()) * s).normalize()
}

/// A cosine-weighted direction about unit `n` (density cos θ / π).
pub fn cosine_hemisphere(rng: &mut Rng, n: DVec3) -> DVec3 {
    let mu = rng.uniform().sqrt();
    around(n, mu.max(1e-12), 2.0 * PI * rng.uniform())
}

/// A phase function binned in u = sin(θ/2) for sampling.
pub struct BinnedPhase {
    /// Cumulative bin probabilities, `cdf[i]` up to bin i (last = 1).
    cdf: Vec<f64>,
    /// Sampling density (sr⁻¹) inside each bin.
    density: Vec<f64>,
}

/// Bins of a [`BinnedPhase`].
const BINS: usize = 4096;

impl BinnedPhase {
    /// Bins `phase(cos θ)` (any non-negative function).
    pub fn new(phase: impl Fn(f64) -> f64) -> Self {
        let mu_of = |i: usize| {
            let u = i as f64 / BINS as f64;
            1.0 - 2.0 * u * u
        };
        let mut mass = Vec::with_capacity(BINS);
        for i in 0..BINS {
            let (hi, lo) = (mu_of(i), mu_of(i + 1));
            // Midpoint rule in μ with 8 sub-points: any positive mass works.
            let m: f64 = (0..8)
                .map(|k| phase(lo + (hi - lo) * (k as f64 + 0.5) / 8.0))
                .sum::<f64>()
                / 8.0
                * (hi - lo)
                * 2.0
                * PI;
            mass.push(m.max(0.0) + 1e-12 * (hi - lo));
        }
        let total: f64 = mass.iter().sum();
        let mut cdf = Vec::with_capacity(BINS);
        let mut density = Vec::with_capacity(BINS);
        let mut acc = 0.0;
        for (i, m) in mass.iter().enumerate() {
            acc += m / total;
            cdf.push(acc);
            density.push(m / total / (2.0 * PI * (mu_of(i) - mu_of(i + 1))));
        }
        *cdf.last_mut().expect("bins") = 1.0;
        BinnedPhase { cdf, density }
    }

    fn bin_of_mu(mu: f64) -> usize {
        let u = ((1.0 - mu.clamp(-1.0, 1.0)) / 2.0).sqrt();
        ((u * BINS as f64) as usize).min(BINS - 1)
    }

    /// The sampling density (sr⁻¹) at scattering cosine `mu`.
    pub fn pdf(&self, mu: f64) -> f64 {
        self.density[Self::bin_of_mu(mu)]
    }

    /// A scattering cosine from the bins (uniform in μ inside a bin).
    pub fn sample_mu(&self, u_bin: f64, u_in: f64) -> f64 {
        let i = self.cdf.partition_point(|&c| c <= u_bin).min(BINS - 1);
        let (a, b) = (i as f64 / BINS as f64, (i + 1) as f64 / BINS as f64);
        let (hi, lo) = (1.0 - 2.0 * a * a, 1.0 - 2.0 * b * b);
        lo + (hi - lo) * u_in
    }
}
