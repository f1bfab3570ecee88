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

#[test]
fn fifteen_wavelength_weights_integrate_the_sun_like_the_full_table() {
    use aresky_atmosphere::physics::spectra::{bin_edges_nm, xyz_weights};
    // Bruneton's 15 wavelengths, 360–830 nm: the sun's XYZ from bin-averaged
    // samples against the 1 nm integral of the tables themselves.
    let wavelengths: Vec<f64> = (0..15).map(|i| 360.0 + 470.0 * i as f64 / 14.0).collect();
    let edges = bin_edges_nm(&wavelengths);
    assert_eq!(edges.len(), 16);
    assert!((edges[0] - (360.0 - 470.0 / 28.0)).abs() < 1e-9);
    let sun = solar_irradiance_astm_g173();
    let w = xyz_weights(&wavelengths);
    let sampled: [f64; 3] = std::array::from_fn(|c| {
        (0..15)
            .map(|i| sun.bin_mean(edges[i], edges[i + 1]) * w[i][c])
            .sum()
    });
    let cmf = cie_1931_2deg();
    let full: [f64; 3] = std::array::from_fn(|c| {
        (360..830)
            .map(|l| {
                let (a, b) = (l as f64, l as f64 + 1.0);
                0.5 * (sun.at(a) * cmf[c].at(a) + sun.at(b) * cmf[c].at(b))
            })
            .sum()
    });
    for c in 0..3 {
        let e = sampled[c] / full[c] - 1.0;
        // Measured: −0.14, −0.12, −0.26 %.
        assert!(e.abs() < 0.01, "channel {c}: {e:+.4}");
    }
    // A flat spectrum of 1 W m⁻² nm⁻¹: Y = ∫ȳ = 106.857.
    let y: f64 = w.iter().map(|v| v[1]).sum();
    assert!((y - 106.857).abs() < 0.01, "{y}");
}
