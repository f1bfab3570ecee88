//! The shipped spectra against published facts: the CIE 1931 normalisation,
//! the equal-energy white point, and the extraterrestrial illuminance.

use aresky_atmosphere::physics::spectra::{
    cie_1931_2deg, solar_irradiance_astm_g173, SampledSpectrum, MAX_LUMINOUS_EFFICACY_LM_PER_W,
};

#[test]
fn cie_1931_functions_are_normalised_and_white_is_at_one_third() {
    let [x, y, z] = cie_1931_2deg();
    assert_eq!(y.wavelengths_nm.len(), 471);
    // CIE 015: Σ ȳ(λ) Δλ over 360–830 nm at 1 nm is 106.857.
    let sum_y: f64 = y.values.iter().sum();
    assert!((sum_y - 106.857).abs() < 0.01, "Σȳ = {sum_y}");
    // ȳ is V(λ): 1 at 555 nm.
    assert!((y.at(555.0) - 1.0).abs() < 1e-3, "ȳ(555) = {}", y.at(555.0));
    // Illuminant E (equal energy) sits at x = y = 1/3.
    let (sx, sz): (f64, f64) = (x.values.iter().sum(), z.values.iter().sum());
    let total = sx + sum_y + sz;
    assert!((sx / total - 1.0 / 3.0).abs() < 1e-3 && (sum_y / total - 1.0 / 3.0).abs() < 1e-3);
}

#[test]
fn extraterrestrial_sun_has_the_published_illuminance() {
    let sun = solar_irradiance_astm_g173();
    let [_, y, _] = cie_1931_2deg();
    // 683 lm/W ∫ E ȳ dλ: published values at 1 AU are 128–134 klx.
    let lux = MAX_LUMINOUS_EFFICACY_LM_PER_W
        * (360..830)
            .map(|l| {
                let (a, b) = (l as f64, l as f64 + 1.0);
                0.5 * (sun.at(a) * y.at(a) + sun.at(b) * y.at(b))
            })
            .sum::<f64>();
    assert!((128e3..=134e3).contains(&lux), "{lux} lx");
    // The table's 280–4000 nm hold most of the total solar irradiance
    // (1361 W m⁻²), less what lies beyond 4 µm.
    let total = sun.integral(280.0, 4000.0);
    assert!((1330.0..1361.0).contains(&total), "{total} W m⁻²");
}

#[test]
fn bin_means_are_exact_for_piecewise_linear_spectra() {
    let s = SampledSpectrum {
        wavelengths_nm: vec![400.0, 410.0, 430.0],
        values: vec![1.0, 3.0, 0.0],
    };
    // Over [405, 420]: trapezoids 405–410 (2 → 3) and 410–420 (3 → 1.5).
    let want = (0.5 * (2.0 + 3.0) * 5.0 + 0.5 * (3.0 + 1.5) * 10.0) / 15.0;
    assert!((s.bin_mean(405.0, 420.0) - want).abs() < 1e-12);
    assert_eq!(s.at(399.0), 0.0);
    assert_eq!(s.at(431.0), 0.0);
    assert!((s.integral(390.0, 440.0) - (20.0 + 30.0)).abs() < 1e-12);
}
