//! Rayleigh scattering coefficient of a gas (paper eq. 1).

use std::f64::consts::PI;

/// Loschmidt-like number density the paper (and Riley et al. 2004) use for
/// Earth's sea level, in m⁻³.
pub const EARTH_SEA_LEVEL_NUMBER_DENSITY_PER_M3: f64 = 2.55e25;

/// Rayleigh scattering coefficient β_R in m⁻¹ at density ratio 1:
/// β_R = 8π³ (n² − 1)² / (3 N λ⁴).
///
/// The paper prints (n³ − 1)² in its eq. (1); the physical expression (from
/// the polarisability of a dilute gas, α ∝ (n² − 1)/N) has (n² − 1)². For
/// n − 1 ≪ 1 both are ≈ (2(n−1))² versus (3(n−1))², so the paper's form needs
/// a smaller n (1.000206102) to give the same coefficients as n = 1.0003092
/// does here; see [`rayleigh_scattering_coefficient_paper_printed`].
///
/// `n`: refractive index (dimensionless), `number_density_per_m3`: N in m⁻³,
/// `wavelength_m`: λ in metres. Returns m⁻¹.
pub fn rayleigh_scattering_coefficient(
    n: f64,
    number_density_per_m3: f64,
    wavelength_m: f64,
) -> f64 {
    let n2m1 = n * n - 1.0;
    8.0 * PI.powi(3) * n2m1 * n2m1 / (3.0 * number_density_per_m3 * wavelength_m.powi(4))
}

/// The paper's eq. (1) exactly as printed, with (n³ − 1)². Kept only to
/// document (and test) that the paper's n = 1.000206102 reproduces Riley's
/// Earth values with this form; use [`rayleigh_scattering_coefficient`].
pub fn rayleigh_scattering_coefficient_paper_printed(
    n: f64,
    number_density_per_m3: f64,
    wavelength_m: f64,
) -> f64 {
    let n3m1 = n * n * n - 1.0;
    8.0 * PI.powi(3) * n3m1 * n3m1 / (3.0 * number_density_per_m3 * wavelength_m.powi(4))
}

/// Rayleigh scattering coefficient in m⁻¹ from a scattering cross-section per
/// molecule σ (m²) and a number density N (m⁻³): β = N σ.
pub fn scattering_coefficient_from_cross_section(
    cross_section_m2: f64,
    number_density_per_m3: f64,
) -> f64 {
    cross_section_m2 * number_density_per_m3
}

/// Number density of an ideal gas at 288.15 K and 101 325 Pa, m⁻³: the
/// reference state of the refractive indices below (Bodhaine et al. 1999;
/// Sneep & Ubachs 2005).
pub const REFERENCE_NUMBER_DENSITY_PER_M3: f64 = 2.546_899e25;

/// Rayleigh cross-section per molecule, m² (Bodhaine et al. 1999, eq. 2;
/// Sneep & Ubachs 2005, eq. 2): σ = 24π³ (n² − 1)² / (λ⁴ N² (n² + 2)²) F_K,
/// for a gas of refractive index `n` at number density
/// `number_density_per_m3` (the state `n` is measured at), `wavelength_m`
/// in metres and King correction factor `king_factor` (depolarisation).
pub fn rayleigh_cross_section(
    n: f64,
    number_density_per_m3: f64,
    wavelength_m: f64,
    king_factor: f64,
) -> f64 {
    let r = (n * n - 1.0) / (n * n + 2.0);
    24.0 * PI.powi(3) * r * r * king_factor
        / (wavelength_m.powi(4) * number_density_per_m3 * number_density_per_m3)
}

/// Refractive index of standard dry air (288.15 K, 101 325 Pa, 300 ppm
/// CO₂) at `wavelength_m` (Peck & Reeder 1972, as in Bodhaine et al. 1999
/// eq. 4): (n − 1)·10⁸ = 8060.51 + 2 480 990 / (132.274 − σ²) +
/// 17 455.7 / (39.329 57 − σ²), σ = 1/λ in µm⁻¹.
pub fn air_refractive_index(wavelength_m: f64) -> f64 {
    let s2 = (1e-6 / wavelength_m).powi(2);
    1.0 + 1e-8 * (8060.51 + 2_480_990.0 / (132.274 - s2) + 17_455.7 / (39.329_57 - s2))
}

/// King factor of air (Bates 1984, as in Bodhaine et al. 1999 eqs. 5, 6, 23):
/// the N₂, O₂, Ar and CO₂ factors weighted by their volume fractions
/// (78.084 %, 20.946 %, 0.934 %, 0.03 %).
pub fn air_king_factor(wavelength_m: f64) -> f64 {
    let l2 = (wavelength_m * 1e6).powi(2);
    let n2 = 1.034 + 3.17e-4 / l2;
    let o2 = 1.096 + 1.385e-3 / l2 + 1.448e-4 / (l2 * l2);
    let (ar, co2) = (1.0, 1.15);
    (78.084 * n2 + 20.946 * o2 + 0.934 * ar + 0.03 * co2) / (78.084 + 20.946 + 0.934 + 0.03)
}

/// Refractive index of CO₂ at 288.15 K and 101 325 Pa (Bideau-Mehu et al.
/// 1973, as in Sneep & Ubachs 2005 eq. 13), ν = 1/λ in cm⁻¹:
/// n − 1 = 1.1427·10³ Σ aᵢ / (bᵢ² − ν²).
pub fn co2_refractive_index(wavelength_m: f64) -> f64 {
    const TERMS: [(f64, f64); 5] = [
        (5799.25, 128_908.9),
        (120.05, 89_223.8),
        (5.3334, 75_037.5),
        (4.3244, 67_837.7),
        (0.121_814_5e-4, 2418.136),
    ];
    let nu2 = (0.01 / wavelength_m).powi(2);
    1.0 + 1.1427e3 * TERMS.iter().map(|(a, b)| a / (b * b - nu2)).sum::<f64>()
}

/// King factor of CO₂ (Sneep & Ubachs 2005, eq. 14): 1.1364 + 25.3·10⁻¹² ν²,
/// ν = 1/λ in cm⁻¹.
pub fn co2_king_factor(wavelength_m: f64) -> f64 {
    1.1364 + 25.3e-12 * (0.01 / wavelength_m).powi(2)
}
