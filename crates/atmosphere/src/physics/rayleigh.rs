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
