//! A phase function convolved with itself over the sphere, sr⁻¹:
//!
//! (p ⊛ p)(cos γ) = ∫ p(v·ω) p(ω·s) dω,  v·s = cos γ,
//!
//! the shape in the scattering angle of light scattered twice by the same
//! peaked scatterer: a dusty sky's order-2 density toward a low sun, whose
//! Mie part the scattering density's ν texels cannot follow, is within 2 %
//! when interpolated ÷ p ⊛ p (the resolution study's eighth round).
//!
//! By the addition theorem of Legendre polynomials the moments of p ⊛ p are
//! the squares of p's: with p(μ) = Σ (2l + 1)/(4π) χ_l P_l(μ) and
//! χ_l = 2π ∫ p(μ) P_l(μ) dμ (χ₀ = 1 for a normalised p),
//!
//! (p ⊛ p)(μ) = Σ (2l + 1)/(4π) χ_l² P_l(μ).
//!
//! Henyey–Greenstein's moments are g^l, so HG(g) ⊛ HG(g) = HG(g²): the
//! tests' analytic case.

use super::quadrature::gauss_legendre;
use crate::params::AtmosphereParameters;
use crate::physics::phase::PhaseArgument;
use glam::DVec3;
use std::f64::consts::PI;

/// Angles of [`PhaseConvolution::mie_shape`], 0.1° apart: a δ-M-truncated
/// peak is at least 1.25 density cells (3.5°) wide.
pub const MIE_SHAPE_POINTS: usize = 1801;

/// Legendre moments of [`PhaseConvolution::mie_shape`]: within 0.1 % of a
/// direct sphere integral for the truncated Martian dust (`density_study`
/// used 400).
const MIE_SHAPE_MOMENTS: usize = 400;

/// Legendre moments χ_l = 2π ∫₋₁¹ p(μ) P_l(μ) dμ, l < `count`, of a phase
/// function per channel (sr⁻¹), by Gauss–Legendre quadrature on `nodes`
/// points (they crowd toward μ = ±1, where a forward peak lives).
pub fn legendre_moments(phase: impl Fn(f64) -> DVec3, count: usize, nodes: usize) -> Vec<DVec3> {
    let (x, w) = gauss_legendre(nodes);
    let mut moments = vec![DVec3::ZERO; count];
    for (&mu, &wt) in x.iter().zip(&w) {
        let p = phase(mu) * (2.0 * PI * wt);
        // P_l by the three-term recurrence.
        let (mut prev, mut cur) = (0.0, 1.0);
        for (l, m) in moments.iter_mut().enumerate() {
            *m += p * cur;
            let next = ((2 * l + 1) as f64 * mu * cur - l as f64 * prev) / (l + 1) as f64;
            (prev, cur) = (cur, next);
        }
    }
    moments
}

/// p ⊛ p tabulated on scattering angles uniform in [0, π] and read
/// linearly in the angle.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseConvolution {
    /// (p ⊛ p)(cos θ_i), θ_i = π i / (n − 1), sr⁻¹ per channel.
    values: Vec<DVec3>,
}

impl PhaseConvolution {
    /// p ⊛ p of `phase` (normalised, sr⁻¹ per channel) from its first
    /// `moments` Legendre moments (`legendre_moments` on `nodes` points),
    /// on `points` angles. The series of χ_l² converges where p's own
    /// series would not: a δ-M-truncated dust phase needs a few hundred
    /// moments.
    pub fn new(phase: impl Fn(f64) -> DVec3, moments: usize, nodes: usize, points: usize) -> Self {
        let chi = legendre_moments(phase, moments, nodes);
        let values = (0..points.max(2))
            .map(|i| {
                let mu = (PI * i as f64 / (points.max(2) - 1) as f64).cos();
                let (mut prev, mut cur) = (0.0, 1.0);
                let mut sum = DVec3::ZERO;
                for (l, c) in chi.iter().enumerate() {
                    sum += *c * *c * ((2 * l + 1) as f64 / (4.0 * PI) * cur);
                    let next = ((2 * l + 1) as f64 * mu * cur - l as f64 * prev) / (l + 1) as f64;
                    (prev, cur) = (cur, next);
                }
                sum
            })
            .collect();
        PhaseConvolution { values }
    }

    /// The shape the order-2 density's Mie part is stored divided by
    /// (`scattering_density::ScatteringDensity::mie_shape`): p ⊛ p of the
    /// aerosol phase of `params` (interpolated linearly in its tables, as
    /// the density's kernels read it) on [`MIE_SHAPE_POINTS`] angles, held
    /// above a floor of 10⁻³ of the isotropic 1/(4π) (the truncated
    /// Legendre series may dip below 0 far from a peak). 1 everywhere
    /// where there is no aerosol: the division is then none.
    pub fn mie_shape(params: &AtmosphereParameters) -> Self {
        if params.mie.is_none() {
            return PhaseConvolution {
                values: vec![DVec3::ONE; 2],
            };
        }
        let mut shape = Self::new(
            |mu| params.mie_phase_linear_at(&PhaseArgument::new(mu)),
            MIE_SHAPE_MOMENTS,
            4096,
            MIE_SHAPE_POINTS,
        );
        let floor = 1e-3 / (4.0 * PI);
        // In f32, as the tables store it: a set read back is the set
        // written.
        for v in &mut shape.values {
            *v = v.max(DVec3::splat(floor)).as_vec3().as_dvec3();
        }
        shape
    }

    /// A tabulation read back ([`Self::values`]); None with fewer than
    /// two values.
    pub fn from_values(values: Vec<DVec3>) -> Option<Self> {
        (values.len() >= 2).then_some(PhaseConvolution { values })
    }

    /// The values on angles θ_i = π i / (n − 1), sr⁻¹ per channel (what
    /// the GPU uploads; its `mie_shape_at` reads them as [`Self::at`]).
    pub fn values(&self) -> &[DVec3] {
        &self.values
    }

    /// (p ⊛ p)(ν), sr⁻¹ per channel, ν the cosine of the angle between the
    /// two directions.
    pub fn at(&self, nu: f64) -> DVec3 {
        let n = self.values.len();
        let x = nu.clamp(-1.0, 1.0).acos() / PI * (n - 1) as f64;
        let i = (x.floor() as usize).min(n - 2);
        let f = x - i as f64;
        self.values[i] * (1.0 - f) + self.values[i + 1] * f
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::phase::{cornette_shanks_phase, henyey_greenstein_phase};

    /// HG(g) ⊛ HG(g) = HG(g²) (moments g^l squared), at every angle.
    #[test]
    fn henyey_greenstein_convolved_with_itself_is_henyey_greenstein_of_g_squared() {
        for g in [0.3, 0.6, 0.8] {
            let k = PhaseConvolution::new(
                |mu| DVec3::splat(henyey_greenstein_phase(g, mu)),
                200,
                2048,
                1801,
            );
            for deg in [0.0f64, 5.0, 20.0, 45.0, 90.0, 135.0, 180.0] {
                let nu = deg.to_radians().cos();
                let want = henyey_greenstein_phase(g * g, nu);
                let got = k.at(nu).x;
                assert!(
                    (got / want - 1.0).abs() < 1e-4,
                    "g {g}, {deg}°: {got} vs {want}"
                );
            }
        }
    }

    /// For a phase with no closed form (Cornette–Shanks), p ⊛ p against a
    /// direct quadrature of ∫ p(v·ω) p(ω·s) dω, and ∫ p ⊛ p dω = 1.
    #[test]
    fn a_phase_convolved_with_itself_matches_a_direct_sphere_integral() {
        let g = 0.7;
        let p = |mu: f64| cornette_shanks_phase(g, mu);
        let k = PhaseConvolution::new(|mu| DVec3::splat(p(mu)), 300, 2048, 3601);
        let (x, w) = gauss_legendre(400);
        let n_az = 720;
        for deg in [0.0f64, 30.0, 90.0, 160.0] {
            let gamma = deg.to_radians();
            let mut direct = 0.0;
            for (&mu, &wt) in x.iter().zip(&w) {
                let sin = (1.0 - mu * mu).sqrt();
                for j in 0..n_az {
                    let phi = (j as f64 + 0.5) * 2.0 * PI / n_az as f64;
                    let c = sin * phi.cos() * gamma.sin() + mu * gamma.cos();
                    direct += p(mu) * p(c) * wt * 2.0 * PI / n_az as f64;
                }
            }
            let got = k.at(gamma.cos()).x;
            assert!(
                (got / direct - 1.0).abs() < 1e-3,
                "{deg}°: {got} vs {direct}"
            );
        }
        let total: f64 = x
            .iter()
            .zip(&w)
            .map(|(&mu, &wt)| 2.0 * PI * wt * k.at(mu).x)
            .sum();
        assert!((total - 1.0).abs() < 1e-4, "∫ p ⊛ p dω = {total}");
    }
}
