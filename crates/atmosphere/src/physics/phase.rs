//! Phase functions, normalised so that ∫ p dω = 1 over the sphere (units sr⁻¹).
//! `nu` is the cosine of the scattering angle (1 = forward).

use glam::DVec3;
use std::f64::consts::PI;
use std::sync::Arc;

/// Rayleigh phase function (paper eq. 2): p(ν) = 3/(16π) (1 + ν²).
pub fn rayleigh_phase(nu: f64) -> f64 {
    3.0 / (16.0 * PI) * (1.0 + nu * nu)
}

/// Cornette–Shanks phase function (paper eq. 5):
/// p(ν) = 3/(8π) (1 − g²)(1 + ν²) / ((2 + g²)(1 + g² − 2gν)^{3/2}).
pub fn cornette_shanks_phase(g: f64, nu: f64) -> f64 {
    let k = 3.0 / (8.0 * PI) * (1.0 - g * g) / (2.0 + g * g);
    let denom = (1.0 + g * g - 2.0 * g * nu).max(1e-300);
    k * (1.0 + nu * nu) / (denom * denom.sqrt())
}

/// Henyey–Greenstein phase function: p(ν) = (1 − g²) / (4π (1 + g² − 2gν)^{3/2}).
pub fn henyey_greenstein_phase(g: f64, nu: f64) -> f64 {
    let denom = (1.0 + g * g - 2.0 * g * nu).max(1e-300);
    (1.0 - g * g) / (4.0 * PI * denom * denom.sqrt())
}

/// Two-term Henyey–Greenstein, sr⁻¹: p = α HG(g₁) + (1 − α) HG(g₂), a
/// forward lobe and (g₂ < 0) a backward one (the fits of Martian dust,
/// e.g. Tomasko et al. 1999 for Pathfinder). Normalised for α in [0, 1].
pub fn two_term_henyey_greenstein_phase(g1: f64, g2: f64, alpha: f64, nu: f64) -> f64 {
    alpha * henyey_greenstein_phase(g1, nu) + (1.0 - alpha) * henyey_greenstein_phase(g2, nu)
}

/// Points of the resampled tabulated phase function, uniform in
/// u = sin(θ/2) (Δθ ≈ 0.06° at the forward peak, 0.1° at 90°).
pub const TABULATED_PHASE_POINTS: usize = 2049;

/// A phase function given as a table, per channel: kept as given (for
/// files) and resampled on a grid uniform in u = sin(θ/2), as ln p, and
/// renormalised so that ∫ p dω = 1 exactly on that grid.
#[derive(Debug, Clone, PartialEq)]
pub struct TabulatedPhase {
    /// Scattering angles of the source table, degrees, increasing from 0 to 180.
    pub angles_deg: Vec<f64>,
    /// Source values per angle (one per channel), any positive scale.
    pub values: Vec<[f64; 3]>,
    ln_p: Vec<[f64; 3]>,
    /// exp(ln_p): the node values, for [`Self::evaluate_linear_at`].
    p: Vec<[f64; 3]>,
}

impl TabulatedPhase {
    /// Builds the table; `angles_deg` must increase from 0 to 180 and
    /// values be positive (checked by the file parser).
    pub fn new(angles_deg: Vec<f64>, values: Vec<[f64; 3]>) -> Self {
        let n = TABULATED_PHASE_POINTS;
        let theta: Vec<f64> = angles_deg.iter().map(|a| a.to_radians()).collect();
        let mut ln_p = vec![[0.0; 3]; n];
        for (i, out) in ln_p.iter_mut().enumerate() {
            let u = i as f64 / (n - 1) as f64;
            let th = 2.0 * u.clamp(0.0, 1.0).asin();
            let j = theta
                .partition_point(|&t| t <= th)
                .clamp(1, theta.len() - 1);
            let f = ((th - theta[j - 1]) / (theta[j] - theta[j - 1])).clamp(0.0, 1.0);
            for c in 0..3 {
                out[c] = values[j - 1][c].ln() * (1.0 - f) + values[j][c].ln() * f;
            }
        }
        // ∫ p dω = ∫₀¹ p(u) 8πu du (μ = 1 − 2u²), trapezoid on the grid.
        for c in 0..3 {
            let integral: f64 = (0..n)
                .map(|i| {
                    let u = i as f64 / (n - 1) as f64;
                    let w = if i == 0 || i == n - 1 { 0.5 } else { 1.0 };
                    w * ln_p[i][c].exp() * 8.0 * PI * u / (n - 1) as f64
                })
                .sum();
            let shift = integral.ln();
            ln_p.iter_mut().for_each(|v| v[c] -= shift);
        }
        let p = ln_p.iter().map(|v| v.map(f64::exp)).collect();
        TabulatedPhase {
            angles_deg,
            values,
            ln_p,
            p,
        }
    }

    /// The resampled table: ln p (sr⁻¹) per channel at u = sin(θ/2) =
    /// i / (n − 1) (what the GPU uploads).
    pub fn ln_values(&self) -> &[[f64; 3]] {
        &self.ln_p
    }

    /// Phase function per channel at scattering cosine ν, sr⁻¹.
    #[inline]
    pub fn evaluate(&self, nu: f64) -> DVec3 {
        self.evaluate_at(&PhaseArgument::new(nu))
    }

    /// The table interpolated linearly in p rather than in ln p: equal to
    /// [`Self::evaluate_at`] to second order in the node spacing (≤ 1e-5
    /// relative across Martian dust's diffraction peak), and consistent
    /// with the trapezoidal normalisation; no exponential, for the phase
    /// kernels' ~10⁸ evaluations.
    #[inline]
    pub fn evaluate_linear_at(&self, arg: &PhaseArgument) -> DVec3 {
        let (i, f) = (arg.index, arg.fraction);
        let a = DVec3::from_array(self.p[i]);
        a + (DVec3::from_array(self.p[i + 1]) - a) * f
    }

    /// [`Self::evaluate`] at a scattering angle whose table position is
    /// already known (shared by every table, which all have
    /// [`TABULATED_PHASE_POINTS`] points).
    #[inline]
    pub fn evaluate_at(&self, arg: &PhaseArgument) -> DVec3 {
        let (i, f) = (arg.index, arg.fraction);
        let (a, b) = (self.ln_p[i], self.ln_p[i + 1]);
        DVec3::new(
            (a[0] + (b[0] - a[0]) * f).exp(),
            (a[1] + (b[1] - a[1]) * f).exp(),
            (a[2] + (b[2] - a[2]) * f).exp(),
        )
    }
}

/// A scattering cosine ν with its position in the tabulated phase
/// functions' grid (uniform in u = sin(θ/2) = √((1 − ν)/2)), computed once
/// where several phase functions are evaluated at the same angle.
#[derive(Debug, Clone, Copy)]
pub struct PhaseArgument {
    pub nu: f64,
    index: usize,
    fraction: f64,
}

impl PhaseArgument {
    #[inline]
    pub fn new(nu: f64) -> Self {
        let n = TABULATED_PHASE_POINTS;
        let u = (0.5 * (1.0 - nu)).max(0.0).sqrt();
        let x = u.min(1.0) * (n - 1) as f64;
        let index = (x as usize).min(n - 2);
        PhaseArgument {
            nu,
            index,
            fraction: x - index as f64,
        }
    }
}

/// The aerosol ("Mie") phase function of an atmosphere, one per channel.
#[derive(Debug, Clone, PartialEq)]
pub enum PhaseFunction {
    /// Cornette–Shanks with an asymmetry parameter per channel.
    CornetteShanks { g: DVec3 },
    /// Henyey–Greenstein with an asymmetry parameter per channel.
    HenyeyGreenstein { g: DVec3 },
    /// Two-term Henyey–Greenstein ([`two_term_henyey_greenstein_phase`]),
    /// each parameter per channel.
    TwoTermHenyeyGreenstein { g1: DVec3, g2: DVec3, alpha: DVec3 },
    /// A table per channel (e.g. from Mie theory).
    Tabulated(Arc<TabulatedPhase>),
}

impl PhaseFunction {
    /// Phase function value per channel, sr⁻¹, at scattering cosine `nu`.
    pub fn evaluate(&self, nu: f64) -> DVec3 {
        match self {
            PhaseFunction::Tabulated(t) => t.evaluate(nu),
            _ => self.evaluate_at(&PhaseArgument::new(nu)),
        }
    }

    /// [`Self::evaluate`] at a precomputed argument.
    #[inline]
    pub fn evaluate_at(&self, arg: &PhaseArgument) -> DVec3 {
        let nu = arg.nu;
        match self {
            PhaseFunction::CornetteShanks { g } => DVec3::new(
                cornette_shanks_phase(g.x, nu),
                cornette_shanks_phase(g.y, nu),
                cornette_shanks_phase(g.z, nu),
            ),
            PhaseFunction::HenyeyGreenstein { g } => DVec3::new(
                henyey_greenstein_phase(g.x, nu),
                henyey_greenstein_phase(g.y, nu),
                henyey_greenstein_phase(g.z, nu),
            ),
            PhaseFunction::TwoTermHenyeyGreenstein { g1, g2, alpha } => {
                DVec3::from_array(std::array::from_fn(|c| {
                    two_term_henyey_greenstein_phase(g1[c], g2[c], alpha[c], nu)
                }))
            }
            PhaseFunction::Tabulated(t) => t.evaluate_at(arg),
        }
    }

    /// [`Self::evaluate_at`], tables interpolated linearly
    /// ([`TabulatedPhase::evaluate_linear_at`]).
    #[inline]
    pub fn evaluate_linear_at(&self, arg: &PhaseArgument) -> DVec3 {
        match self {
            PhaseFunction::Tabulated(t) => t.evaluate_linear_at(arg),
            _ => self.evaluate_at(arg),
        }
    }

    /// Whether all channels have the same phase function.
    pub fn is_channel_independent(&self) -> bool {
        match self {
            PhaseFunction::CornetteShanks { g } | PhaseFunction::HenyeyGreenstein { g } => {
                g.x == g.y && g.y == g.z
            }
            PhaseFunction::TwoTermHenyeyGreenstein { g1, g2, alpha } => {
                [g1, g2, alpha].iter().all(|v| v.x == v.y && v.y == v.z)
            }
            PhaseFunction::Tabulated(t) => t.ln_p.iter().all(|v| v[0] == v[1] && v[1] == v[2]),
        }
    }

    /// A short name of the model, as in the atmosphere file.
    pub fn model_name(&self) -> &'static str {
        match self {
            PhaseFunction::CornetteShanks { .. } => "cornette-shanks",
            PhaseFunction::HenyeyGreenstein { .. } => "henyey-greenstein",
            PhaseFunction::TwoTermHenyeyGreenstein { .. } => "two-term-henyey-greenstein",
            PhaseFunction::Tabulated(_) => "tabulated",
        }
    }
}
