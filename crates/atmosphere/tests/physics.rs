//! Physics helpers against published values and analytic properties.

use aresky_atmosphere::physics::phase::*;
use aresky_atmosphere::physics::rayleigh::*;
use aresky_atmosphere::precompute::quadrature::gauss_legendre;
use std::f64::consts::PI;

const RILEY_EARTH: [(f64, f64); 3] = [(680e-9, 5.8e-6), (550e-9, 13.5e-6), (440e-9, 33.1e-6)];

#[test]
fn rayleigh_coefficient_reproduces_riley_with_physical_form() {
    for (lambda, beta) in RILEY_EARTH {
        let b = rayleigh_scattering_coefficient(
            1.0003092,
            EARTH_SEA_LEVEL_NUMBER_DENSITY_PER_M3,
            lambda,
        );
        assert!((b / beta - 1.0).abs() < 0.01, "λ={lambda}: {b} vs {beta}");
    }
}

#[test]
fn paper_printed_form_needs_the_papers_refractive_index() {
    for (lambda, beta) in RILEY_EARTH {
        let printed = rayleigh_scattering_coefficient_paper_printed(
            1.000206102,
            EARTH_SEA_LEVEL_NUMBER_DENSITY_PER_M3,
            lambda,
        );
        assert!(
            (printed / beta - 1.0).abs() < 0.01,
            "λ={lambda}: {printed} vs {beta}"
        );
        // The same n in the physical form gives a much smaller coefficient.
        let physical = rayleigh_scattering_coefficient(
            1.000206102,
            EARTH_SEA_LEVEL_NUMBER_DENSITY_PER_M3,
            lambda,
        );
        assert!(physical < 0.5 * beta);
    }
    // Dry air at 15 °C (reference facts): 4.62e-6 m⁻¹ at 680 nm.
    let dry =
        rayleigh_scattering_coefficient(1.000276, EARTH_SEA_LEVEL_NUMBER_DENSITY_PER_M3, 680e-9);
    assert!((dry / 4.62e-6 - 1.0).abs() < 0.01, "{dry}");
}

#[test]
fn mars_co2_rayleigh_from_cross_sections() {
    // Reference facts: σ(440 nm) = 2.89e-30 m², N = 2.10e23 m⁻³ → 6.08e-7 m⁻¹.
    let b = scattering_coefficient_from_cross_section(2.89e-30, 2.10e23);
    assert!((b / 6.08e-7 - 1.0).abs() < 0.005, "{b}");
}

/// ∫ p dω and ∫ p ν dω by Gauss–Legendre in ν with many points.
fn moments(p: impl Fn(f64) -> f64) -> (f64, f64) {
    let (x, w) = gauss_legendre(2000);
    let mut m0 = 0.0;
    let mut m1 = 0.0;
    for (nu, wi) in x.iter().zip(&w) {
        let v = p(*nu) * 2.0 * PI * wi;
        m0 += v;
        m1 += v * nu;
    }
    (m0, m1)
}

#[test]
fn phase_functions_are_normalised_over_the_sphere() {
    let (m0, m1) = moments(rayleigh_phase);
    assert!((m0 - 1.0).abs() < 1e-10 && m1.abs() < 1e-10);
    for g in [-0.5, 0.0, 0.3, 0.76, 0.8, 0.9] {
        let (m0, _) = moments(|nu| cornette_shanks_phase(g, nu));
        assert!((m0 - 1.0).abs() < 1e-6, "Cornette–Shanks g={g}: {m0}");
        let (m0, m1) = moments(|nu| henyey_greenstein_phase(g, nu));
        assert!((m0 - 1.0).abs() < 1e-6, "Henyey–Greenstein g={g}: {m0}");
        // Henyey–Greenstein's mean cosine is g by construction.
        assert!((m1 - g).abs() < 1e-5, "HG ⟨cos⟩ for g={g}: {m1}");
    }
}

#[test]
fn cornette_shanks_with_zero_g_is_rayleigh() {
    for nu in [-1.0, -0.3, 0.0, 0.5, 1.0] {
        assert!((cornette_shanks_phase(0.0, nu) - rayleigh_phase(nu)).abs() < 1e-15);
    }
}

#[test]
fn per_channel_phase_function_keeps_channels_apart() {
    let p = PhaseFunction::CornetteShanks {
        g: glam::DVec3::new(0.6, 0.7, 0.8),
    };
    let v = p.evaluate(1.0);
    assert!(v.x < v.y && v.y < v.z, "forward peak grows with g: {v:?}");
    assert!(!p.is_channel_independent());
}

#[test]
fn gauss_legendre_is_exact_for_degree_2n_minus_1() {
    for n in 1..12 {
        let (x, w) = gauss_legendre(n);
        for k in 0..2 * n {
            let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(k as i32)).sum();
            let exact = if k % 2 == 1 {
                0.0
            } else {
                2.0 / (k as f64 + 1.0)
            };
            assert!((q - exact).abs() < 1e-12, "n={n} k={k}: {q} vs {exact}");
        }
    }
}

#[test]
fn co2_cross_sections_from_the_refractive_index_match_the_published_values() {
    // Reference facts (Vardavas & Carver 1984 / Sneep & Ubachs 2005).
    for (nm, want) in [(440.0, 2.89e-30), (550.0, 1.15e-30), (680.0, 4.84e-31)] {
        let l = nm * 1e-9;
        let s = rayleigh_cross_section(
            co2_refractive_index(l),
            REFERENCE_NUMBER_DENSITY_PER_M3,
            l,
            co2_king_factor(l),
        );
        assert!(
            (s / want - 1.0).abs() < 0.02,
            "{nm} nm: {s:e} m², published {want:e}"
        );
    }
}

#[test]
fn air_refractive_index_and_optical_depth_match_the_published_values() {
    // Reference facts: dry air at 15 °C has n = 1.000276 at 680 nm.
    assert!((air_refractive_index(680e-9) - 1.000276).abs() < 2e-7);
    // Bodhaine et al. 1999: the Rayleigh optical depth of the standard
    // atmosphere (1013.25 hPa) at 550 nm is 0.097; the column is p / (m g)
    // with the mean molecular mass of dry air (28.965 g/mol).
    let l = 550e-9;
    let s = rayleigh_cross_section(
        air_refractive_index(l),
        REFERENCE_NUMBER_DENSITY_PER_M3,
        l,
        air_king_factor(l),
    );
    let column = 101_325.0 / (28.965e-3 / 6.022_140_76e23 * 9.806_65);
    let tau = s * column;
    assert!(
        (tau - 0.097).abs() < 0.002,
        "τ(550 nm) = {tau}, σ = {s:e} m²"
    );
    // The λ⁻⁴ law, steepened by the dispersion: between 440 and 680 nm the
    // exponent is a little above 4 (about 4.08).
    let sigma = |nm: f64| {
        let l = nm * 1e-9;
        rayleigh_cross_section(
            air_refractive_index(l),
            REFERENCE_NUMBER_DENSITY_PER_M3,
            l,
            air_king_factor(l),
        )
    };
    let exponent = (sigma(440.0) / sigma(680.0)).ln() / (680.0f64 / 440.0).ln();
    assert!((4.0..4.2).contains(&exponent), "exponent {exponent}");
}

/// Two-term Henyey–Greenstein: normalised, its mean cosine the lobes'
/// weighted g (each HG lobe's is its g), and one lobe where α is 0 or 1.
#[test]
fn two_term_henyey_greenstein_is_normalised_with_the_lobes_mean_cosine() {
    for (g1, g2, alpha) in [
        (0.8, -0.3, 0.9),
        (0.6, -0.5, 0.5),
        (0.9, 0.2, 0.7),
        (0.5, -0.2, 0.0),
    ] {
        let (m0, m1) = moments(|nu| two_term_henyey_greenstein_phase(g1, g2, alpha, nu));
        assert!(
            (m0 - 1.0).abs() < 1e-6,
            "({g1}, {g2}, {alpha}): ∫p dω = {m0}"
        );
        let mean = alpha * g1 + (1.0 - alpha) * g2;
        assert!(
            (m1 - mean).abs() < 1e-5,
            "({g1}, {g2}, {alpha}): ⟨cos⟩ {m1}, want {mean}"
        );
    }
    for nu in [-1.0, -0.4, 0.0, 0.7, 0.99] {
        let one = two_term_henyey_greenstein_phase(0.8, -0.3, 1.0, nu);
        assert_eq!(one, henyey_greenstein_phase(0.8, nu));
        let other = two_term_henyey_greenstein_phase(0.8, -0.3, 0.0, nu);
        assert_eq!(other, henyey_greenstein_phase(-0.3, nu));
    }
    // A backward lobe lifts the back half above one HG of the same mean g.
    let two = two_term_henyey_greenstein_phase(0.8, -0.3, 0.9, -1.0);
    let one = henyey_greenstein_phase(0.9 * 0.8 - 0.1 * 0.3, -1.0);
    assert!(two > 1.5 * one, "{two} vs {one}");
}
