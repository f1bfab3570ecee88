//! Mie theory for homogeneous spheres (Bohren & Huffman 1983, chapter 4)
//! and its average over a size distribution.
//!
//! Conventions: refractive index m = n + ik with k ≥ 0 absorbing; size
//! parameter x = 2πr/λ. The logarithmic derivative D_n(mx) comes from a
//! downward recurrence started well above n_max (stable for any |mx|), the
//! Riccati–Bessel functions ψ_n, χ_n from upward recurrences, which are
//! stable up to n_max = x + 4x^{1/3} + 2 (Wiscombe 1980): fine for size
//! parameters up to several thousand.

use num_complex::Complex64;

/// Efficiencies and angular data of one sphere.
#[derive(Debug, Clone)]
pub struct MieSphere {
    /// Extinction efficiency Q_ext = C_ext / (πr²).
    pub q_ext: f64,
    /// Scattering efficiency Q_sca.
    pub q_sca: f64,
    /// Asymmetry parameter g = ⟨cos θ⟩.
    pub g: f64,
    /// Coefficients a_n, b_n (n = 1 … n_max).
    pub a: Vec<Complex64>,
    pub b: Vec<Complex64>,
}

/// Number of terms of the series (Wiscombe's criterion).
pub fn series_length(x: f64) -> usize {
    (x + 4.0 * x.cbrt() + 2.0).ceil() as usize
}

/// Mie coefficients and efficiencies of a sphere of size parameter `x` and
/// refractive index `m` (B&H eqs. 4.88, 4.61, 4.62 and the asymmetry series).
pub fn mie_sphere(x: f64, m: Complex64) -> MieSphere {
    let n_max = series_length(x);
    let mx = m * x;
    // Downward recurrence D_{n−1} = n/mx − 1/(D_n + n/mx).
    let n_start = n_max.max(mx.norm().ceil() as usize) + 16;
    let mut d = vec![Complex64::new(0.0, 0.0); n_start + 1];
    for n in (1..=n_start).rev() {
        let nm = Complex64::new(n as f64, 0.0) / mx;
        d[n - 1] = nm - Complex64::new(1.0, 0.0) / (d[n] + nm);
    }
    let (mut psi0, mut psi1) = (x.cos(), x.sin());
    let (mut chi0, mut chi1) = (-x.sin(), x.cos());
    let mut xi1 = Complex64::new(psi1, -chi1);
    let mut a = Vec::with_capacity(n_max);
    let mut b = Vec::with_capacity(n_max);
    let (mut q_ext, mut q_sca, mut g_sum) = (0.0, 0.0, 0.0);
    let (mut a_prev, mut b_prev) = (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0));
    for (n, &dn) in d.iter().enumerate().take(n_max + 1).skip(1) {
        let nf = n as f64;
        let psi = (2.0 * nf - 1.0) * psi1 / x - psi0;
        let chi = (2.0 * nf - 1.0) * chi1 / x - chi0;
        let xi = Complex64::new(psi, -chi);
        let da = dn / m + nf / x;
        let db = dn * m + nf / x;
        let an = (da * psi - psi1) / (da * xi - xi1);
        let bn = (db * psi - psi1) / (db * xi - xi1);
        q_ext += (2.0 * nf + 1.0) * (an.re + bn.re);
        q_sca += (2.0 * nf + 1.0) * (an.norm_sqr() + bn.norm_sqr());
        g_sum += (2.0 * nf + 1.0) / (nf * (nf + 1.0)) * (an * bn.conj()).re;
        if n > 1 {
            let nm1 = nf - 1.0;
            g_sum += nm1 * (nm1 + 2.0) / (nm1 + 1.0) * (a_prev * an.conj() + b_prev * bn.conj()).re;
        }
        a.push(an);
        b.push(bn);
        a_prev = an;
        b_prev = bn;
        psi0 = psi1;
        psi1 = psi;
        chi0 = chi1;
        chi1 = chi;
        xi1 = Complex64::new(psi1, -chi1);
    }
    let x2 = x * x;
    let q_sca = 2.0 / x2 * q_sca;
    MieSphere {
        q_ext: 2.0 / x2 * q_ext,
        q_sca,
        g: if q_sca > 0.0 {
            4.0 / (x2 * q_sca) * g_sum
        } else {
            0.0
        },
        a,
        b,
    }
}

impl MieSphere {
    /// |S1|² + |S2|² at scattering cosine μ (B&H eq. 4.74 with the angular
    /// functions π_n, τ_n of eq. 4.47).
    pub fn intensity(&self, mu: f64) -> f64 {
        let (mut s1, mut s2) = (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0));
        let (mut pi0, mut pi1) = (0.0, 1.0);
        for (i, (an, bn)) in self.a.iter().zip(&self.b).enumerate() {
            let n = (i + 1) as f64;
            let tau = n * mu * pi1 - (n + 1.0) * pi0;
            let f = (2.0 * n + 1.0) / (n * (n + 1.0));
            s1 += (an * pi1 + bn * tau) * f;
            s2 += (an * tau + bn * pi1) * f;
            let pi2 = ((2.0 * n + 1.0) * mu * pi1 - (n + 1.0) * pi0) / n;
            pi0 = pi1;
            pi1 = pi2;
        }
        s1.norm_sqr() + s2.norm_sqr()
    }

    /// Adds `weight` × (|S1|² + |S2|²) at every scattering cosine of `mus`
    /// to `out` (the sum of [`MieSphere::intensity`], eq. 4.74): the same
    /// series with the angles in the inner loop, so that it vectorises, and
    /// the factors of each term computed once for all angles.
    pub fn add_intensities(&self, mus: &[f64], weight: f64, out: &mut [f64]) {
        let m = mus.len();
        assert_eq!(out.len(), m, "one output per angle");
        // π_{n−1}, π_n and the real and imaginary parts of S1 and S2.
        let mut pi0 = vec![0.0; m];
        let mut pi1 = vec![1.0; m];
        let (mut s1r, mut s1i) = (vec![0.0; m], vec![0.0; m]);
        let (mut s2r, mut s2i) = (vec![0.0; m], vec![0.0; m]);
        for (i, (an, bn)) in self.a.iter().zip(&self.b).enumerate() {
            let n = (i + 1) as f64;
            let f = (2.0 * n + 1.0) / (n * (n + 1.0));
            let (ar, ai, br, bi) = (an.re * f, an.im * f, bn.re * f, bn.im * f);
            let (c_mu, c_prev) = ((2.0 * n + 1.0) / n, (n + 1.0) / n);
            for j in 0..m {
                let (mu, p0, p1) = (mus[j], pi0[j], pi1[j]);
                let tau = n * mu * p1 - (n + 1.0) * p0;
                s1r[j] += ar * p1 + br * tau;
                s1i[j] += ai * p1 + bi * tau;
                s2r[j] += ar * tau + br * p1;
                s2i[j] += ai * tau + bi * p1;
                pi0[j] = p1;
                pi1[j] = c_mu * mu * p1 - c_prev * p0;
            }
        }
        for j in 0..m {
            out[j] +=
                weight * (s1r[j] * s1r[j] + s1i[j] * s1i[j] + s2r[j] * s2r[j] + s2i[j] * s2i[j]);
        }
    }
}

/// Particle size distributions (number per unit radius, unnormalised).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SizeDistribution {
    /// Hansen & Travis (1974) gamma: n(r) ∝ r^{(1−3b)/b} e^{−r/(ab)}, a = r_eff,
    /// b = v_eff (< 0.5).
    ModifiedGamma { r_eff_m: f64, v_eff: f64 },
    /// Log-normal with the same effective radius and variance:
    /// ln²σ_g = ln(1 + v_eff), r_g = r_eff (1 + v_eff)^{−5/2}.
    LogNormal { r_eff_m: f64, v_eff: f64 },
}

impl SizeDistribution {
    pub fn r_eff_m(&self) -> f64 {
        match *self {
            SizeDistribution::ModifiedGamma { r_eff_m, .. }
            | SizeDistribution::LogNormal { r_eff_m, .. } => r_eff_m,
        }
    }

    pub fn v_eff(&self) -> f64 {
        match *self {
            SizeDistribution::ModifiedGamma { v_eff, .. }
            | SizeDistribution::LogNormal { v_eff, .. } => v_eff,
        }
    }

    /// ln n(r), unnormalised.
    pub fn ln_density(&self, r: f64) -> f64 {
        match *self {
            SizeDistribution::ModifiedGamma {
                r_eff_m: a,
                v_eff: b,
            } => (1.0 - 3.0 * b) / b * r.ln() - r / (a * b),
            SizeDistribution::LogNormal { r_eff_m, v_eff } => {
                let s2 = (1.0 + v_eff).ln();
                let rg = r_eff_m * (1.0 + v_eff).powf(-2.5);
                -r.ln() - (r / rg).ln().powi(2) / (2.0 * s2)
            }
        }
    }
}

/// Optical properties of a size distribution at one wavelength.
#[derive(Debug, Clone)]
pub struct MieEnsemble {
    /// Mean extinction cross-section per particle, m².
    pub c_ext_m2: f64,
    /// Mean scattering cross-section per particle, m².
    pub c_sca_m2: f64,
    /// Q_ext = ⟨C_ext⟩ / ⟨πr²⟩.
    pub q_ext: f64,
    /// Single-scattering albedo ⟨C_sca⟩ / ⟨C_ext⟩.
    pub single_scattering_albedo: f64,
    /// Asymmetry parameter ⟨g C_sca⟩ / ⟨C_sca⟩.
    pub g: f64,
    /// Phase function (sr⁻¹, ∫ p dω = 1) at `PHASE_GRID` points.
    pub phase: Vec<f64>,
}

/// Scattering angles (u = sin(θ/2), uniform in u) of the tabulated phase:
/// dense near the forward peak, where it matters (θ ≈ 2u).
pub fn phase_grid_u(n: usize) -> Vec<f64> {
    (0..n).map(|i| i as f64 / (n - 1) as f64).collect()
}

/// [`mie_ensemble`], remembered for the process: the spectral presets ask
/// for the same wavelengths again (each group's reference wavelength, the
/// representative triple, a changed dust optical depth's rebuild).
pub fn mie_ensemble_cached(
    dist: &SizeDistribution,
    wavelength_m: f64,
    m: Complex64,
    radii: usize,
    phase_points: usize,
) -> std::sync::Arc<MieEnsemble> {
    use std::collections::HashMap;
    use std::sync::{Arc, Mutex, OnceLock};
    type Key = (String, u64, u64, u64, usize, usize);
    static CACHE: OnceLock<Mutex<HashMap<Key, Arc<MieEnsemble>>>> = OnceLock::new();
    let key = (
        format!("{dist:?}"),
        wavelength_m.to_bits(),
        m.re.to_bits(),
        m.im.to_bits(),
        radii,
        phase_points,
    );
    let cache = CACHE.get_or_init(Default::default);
    if let Some(e) = cache.lock().expect("Mie cache lock").get(&key) {
        return e.clone();
    }
    // Computed outside the lock: two threads may both compute a key once.
    let e = Arc::new(mie_ensemble(dist, wavelength_m, m, radii, phase_points));
    let mut map = cache.lock().expect("Mie cache lock");
    if map.len() > 256 {
        map.clear();
    }
    map.insert(key, e.clone());
    e
}

/// Averages Mie theory over `dist` at wavelength `wavelength_m` for index
/// `m`, with `radii` quadrature points in ln r and the phase function on
/// `phase_points` values of u = sin(θ/2).
pub fn mie_ensemble(
    dist: &SizeDistribution,
    wavelength_m: f64,
    m: Complex64,
    radii: usize,
    phase_points: usize,
) -> MieEnsemble {
    let k = 2.0 * std::f64::consts::PI / wavelength_m;
    // Radius range: where the area-weighted distribution exceeds 1e-9 of
    // its peak, found on a wide logarithmic scan.
    let r_eff = dist.r_eff_m();
    let scan: Vec<(f64, f64)> = (0..=2000)
        .map(|i| {
            let r = r_eff * 10f64.powf(-3.0 + 5.0 * i as f64 / 2000.0);
            (r, dist.ln_density(r) + 2.0 * r.ln())
        })
        .collect();
    let peak = scan.iter().map(|s| s.1).fold(f64::MIN, f64::max);
    let inside: Vec<f64> = scan
        .iter()
        .filter(|s| s.1 > peak - 9.0 * std::f64::consts::LN_10)
        .map(|s| s.0)
        .collect();
    let (r_lo, r_hi) = (inside[0], *inside.last().unwrap());
    let (l_lo, l_hi) = (r_lo.ln(), r_hi.ln());
    let mus: Vec<f64> = phase_grid_u(phase_points)
        .iter()
        .map(|u| 1.0 - 2.0 * u * u)
        .collect();
    let (mut norm, mut g_area, mut c_ext, mut c_sca, mut gc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let mut num = vec![0.0; phase_points];
    let ln_peak_n = scan
        .iter()
        .map(|s| dist.ln_density(s.0))
        .fold(f64::MIN, f64::max);
    for i in 0..radii {
        // Midpoint rule in ln r.
        let lr = l_lo + (l_hi - l_lo) * (i as f64 + 0.5) / radii as f64;
        let r = lr.exp();
        let w = (dist.ln_density(r) - ln_peak_n).exp() * r * (l_hi - l_lo) / radii as f64;
        let s = mie_sphere(k * r, m);
        let area = std::f64::consts::PI * r * r;
        norm += w; // ∫ n dr over the same rule: the number normalisation
        g_area += w * area;
        c_ext += w * s.q_ext * area;
        c_sca += w * s.q_sca * area;
        gc += w * s.q_sca * area * s.g;
        s.add_intensities(&mus, w / (2.0 * k * k), &mut num);
    }
    let phase = num.iter().map(|v| v / c_sca).collect();
    MieEnsemble {
        c_ext_m2: c_ext / norm,
        c_sca_m2: c_sca / norm,
        q_ext: c_ext / g_area,
        single_scattering_albedo: c_sca / c_ext,
        g: gc / c_sca,
        phase,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vectorised_intensities_equal_the_series_at_each_angle() {
        let mus: Vec<f64> = (0..=64)
            .map(|i| 1.0 - 2.0 * (i as f64 / 64.0).powi(2))
            .collect();
        for (x, m) in [
            (0.3, Complex64::new(1.33, 0.0)),
            (12.0, Complex64::new(1.52, 0.003)),
            (150.0, Complex64::new(1.5, 0.01)),
        ] {
            let s = mie_sphere(x, m);
            let mut out = vec![1.0; mus.len()];
            s.add_intensities(&mus, 0.5, &mut out);
            for (mu, v) in mus.iter().zip(&out) {
                let want = 1.0 + 0.5 * s.intensity(*mu);
                assert!(
                    (v - want).abs() <= 1e-12 * want,
                    "x {x}, μ {mu}: {v} against {want}"
                );
            }
        }
    }
}
