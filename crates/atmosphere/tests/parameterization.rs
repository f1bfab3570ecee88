//! The scattering grid's batch coordinate map, which the multiple-scattering
//! integral evaluates at every texel of every ray node, against the scalar
//! map every lookup uses, and the polynomial acos and exp of the hot loops
//! against the library's.

use aresky_atmosphere::math::{acos_poly, angle_from_cos_sin, atan_poly, exp_poly};
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::scattering_grid;
use aresky_atmosphere::tables::parameterization::{
    cos_sun_azimuth, sun_azimuth, unit_from_azimuth_angle, ScatteringGrid,
};
use aresky_atmosphere::tables::TableResolution;

#[test]
fn polynomial_acos_is_within_its_published_error() {
    let n = 200_000;
    let (mut worst_abs, mut worst_rel) = (0.0f64, 0.0f64);
    for i in 0..=n {
        let x = -1.0 + 2.0 * i as f64 / n as f64;
        let (a, b) = (acos_poly(x), x.acos());
        worst_abs = worst_abs.max((a - b).abs());
        if b > 0.0 {
            worst_rel = worst_rel.max((a - b).abs() / b);
        }
    }
    // Abramowitz & Stegun 4.4.46: |ε| ≤ 2·10⁻⁸ on [0, 1], mirrored below 0.
    assert!(worst_abs <= 2.5e-8, "acos off by {worst_abs:e} rad");
    // The error vanishes with acos near x = 1 (√(1 − x) factor), so the
    // sun's azimuth coordinate stays exact toward the sun.
    assert!(worst_rel <= 2e-8, "acos off by {worst_rel:e} of itself");
    assert_eq!(acos_poly(1.0), 0.0);
    assert_eq!(acos_poly(2.0), 0.0, "clamped like the map's cosines");
}

#[test]
fn polynomial_exp_matches_the_library_exp() {
    let mut worst = 0.0f64;
    for i in 0..=2_000_000 {
        let x = -708.0 * (i as f64 / 2e6).powi(2);
        let (a, b) = (exp_poly(x), x.exp());
        worst = worst.max((a - b).abs() / b);
    }
    assert!(worst <= 1e-12, "e^x off by {worst:e} of itself");
    assert_eq!(exp_poly(0.0), 1.0);
    assert_eq!(exp_poly(1.0), 1.0, "x > 0 is taken as 0");
    assert!(exp_poly(-1e6) < 1e-307);
    assert!(exp_poly(f64::NAN).is_nan(), "NaN propagates, as in exp");
}

fn grids() -> Vec<(&'static str, ScatteringGrid)> {
    ["mars", "earth", "mars-dust-storm"]
        .into_iter()
        .map(|name| {
            let p = preset(name).unwrap();
            (name, scattering_grid(&p, &TableResolution::default()))
        })
        .collect()
}

#[test]
fn batch_coordinates_match_the_scalar_map() {
    for (name, grid) in grids() {
        let mut worst = (0.0f64, 0.0f64);
        for imu in 0..=40 {
            let mu = -1.0 + imu as f64 / 20.0;
            // Every possible (μs, ν) at this μ: ν from the sun's azimuth,
            // including the vertical sun and the azimuths 0 and π.
            let mut mu_s = Vec::new();
            let mut nu = Vec::new();
            let mut across = Vec::new();
            let mut x_exact = Vec::new();
            for ims in 0..=50 {
                let ms = -1.0 + ims as f64 / 25.0;
                let s = ((1.0 - mu * mu) * (1.0 - ms * ms)).max(0.0).sqrt();
                for iphi in 0..=36 {
                    let phi = std::f64::consts::PI * (iphi as f64 / 36.0).powi(2);
                    mu_s.push(ms);
                    nu.push(mu * ms + s * phi.cos());
                    across.push(phi.sin() * (1.0 - ms * ms).max(0.0).sqrt());
                    // Where the view or the sun is vertical, φ is any: 0.
                    x_exact.push(if s > 1e-9 {
                        unit_from_azimuth_angle(phi)
                    } else {
                        1.0
                    });
                }
            }
            let (mut x_mu_s, mut x_nu) = (vec![0.0; nu.len()], vec![0.0; nu.len()]);
            grid.units_from_mu_s_nu(mu, &mu_s, &nu, &across, &mut x_mu_s, &mut x_nu);
            for i in 0..nu.len() {
                let a = grid.unit_from_mu_s(mu_s[i]);
                worst.0 = worst.0.max((x_mu_s[i] - a).abs());
                worst.1 = worst.1.max((x_nu[i] - x_exact[i]).abs());
            }
        }
        // μs: the same arithmetic with constants hoisted, and the angle-
        // uniform part's acos to 2·10⁻⁸ rad (a quarter of it, over 2 rad).
        assert!(worst.0 <= 1e-8, "{name}: x_μs off by {:e}", worst.0);
        // ν: the angle to 2·10⁻⁸ rad, then √(φ/π): 10⁻⁶ of a unit is 10⁻⁵
        // of the default grid's ν texel, even at φ = 0 (where acos of the
        // cosine was 10⁻⁴ off in f64).
        assert!(worst.1 <= 1e-6, "{name}: x_ν off by {:e}", worst.1);
    }
}

/// The sun's azimuth from a ν rounded to f32 (the GPU's): with the sun's
/// component across the view's plane it keeps φ to 10⁻⁵ rad, where acos
/// of the rounded cosine loses 10⁻³ near φ = 0 (a sixth of a default ν
/// texel there).
#[test]
fn sun_azimuth_keeps_its_precision_from_a_rounded_nu() {
    let (mut worst, mut worst_acos) = (0.0f64, 0.0f64);
    for imu in 1..40 {
        let mu = -1.0 + imu as f64 / 20.0;
        for ims in 1..50 {
            let ms = -1.0 + ims as f64 / 25.0;
            let s = ((1.0 - mu * mu) * (1.0 - ms * ms)).sqrt();
            for iphi in 0..=36 {
                let phi = std::f64::consts::PI * (iphi as f64 / 36.0).powi(2);
                let nu = (mu * ms + s * phi.cos()) as f32 as f64;
                let across = phi.sin() * (1.0 - ms * ms).sqrt();
                worst = worst.max((sun_azimuth(mu, ms, nu, across) - phi).abs());
                worst_acos = worst_acos.max((cos_sun_azimuth(mu, ms, nu).acos() - phi).abs());
            }
        }
    }
    assert!(worst < 1e-5, "sun_azimuth off by {worst:e} rad");
    assert!(
        worst_acos > 1e-4,
        "acos of the cosine loses {worst_acos:e} rad"
    );
}

#[test]
fn weights_from_batch_units_equal_the_scalar_weights() {
    for (name, grid) in grids() {
        let (mu, ms) = (0.3, 0.1);
        for inu in 0..grid.dims[3] {
            // Exactly on a ν texel: the snap to one slice must survive
            // the batch map's rounding.
            let nu = grid.texel_nu(inu, mu, ms);
            let (mut xs, mut xn) = ([0.0], [0.0]);
            let across = grid.texel_sun_across(inu, ms);
            grid.units_from_mu_s_nu(mu, &[ms], &[nu], &[across], &mut xs, &mut xn);
            let a = grid.mu_s_nu_weights_from_units(xs[0], xn[0]);
            let b = grid.mu_s_nu_weights(mu, ms, nu);
            assert_eq!((a.imus, a.inu), (b.imus, b.inu), "{name}: ν texel {inu}");
            assert!((a.fmus - b.fmus).abs() < 1e-6 && (a.fnu - b.fnu).abs() < 1e-6);
            assert_eq!(a.fnu, 0.0, "{name}: ν texel {inu} reads one slice");
        }
    }
}

#[test]
fn polynomial_atan_and_the_angle_from_cos_and_sin_match_the_library() {
    let mut worst = 0.0f64;
    for i in -1000..=1000 {
        let z = i as f64 / 1000.0;
        worst = worst.max((atan_poly(z) - z.atan()).abs());
    }
    assert!(worst < 2e-8, "atan off by {worst:e}");
    let mut worst = 0.0f64;
    for i in 0..=3600 {
        let a = std::f64::consts::PI * i as f64 / 3600.0;
        for scale in [1e-3, 1.0, 7.0] {
            let got = angle_from_cos_sin(scale * a.cos(), scale * a.sin());
            worst = worst.max((got - a).abs());
        }
    }
    assert!(worst < 2e-8, "angle off by {worst:e}");
    assert_eq!(angle_from_cos_sin(0.0, 0.0), 0.0);
}

/// The μs texels are the map's inverse, and the blended map resolves a high
/// sun: no interval near the zenith wider than 13° (Bruneton's alone left
/// the sun's first 36°, on Mars, in one interval), while the band where the
/// terminator crosses the atmosphere (sun 85–100°) keeps texels 2° apart.
#[test]
fn mu_s_texels_invert_the_map_and_resolve_a_high_sun() {
    for (name, grid) in grids() {
        let n = grid.dims[2];
        let angles: Vec<f64> = (0..n)
            .map(|i| {
                let mu_s = grid.texel_mu_s(i);
                let x = i as f64 / (n - 1) as f64;
                let back = grid.unit_from_mu_s(mu_s);
                assert!(
                    (back - x).abs() < 1e-9,
                    "{name}: texel {i} maps back to {back}"
                );
                mu_s.acos().to_degrees()
            })
            .collect();
        for w in angles.windows(2) {
            let (hi, lo) = (w[0], w[1]);
            let width = hi - lo;
            if lo < 45.0 {
                assert!(width < 13.0, "{name}: {lo:.1}–{hi:.1}° in one interval");
            }
            if (85.0..100.0).contains(&lo) {
                assert!(width < 2.0, "{name}: {lo:.1}–{hi:.1}° in one interval");
            }
        }
    }
}

/// The scattering density's μ axis: its texels invert their weights (a
/// lookup at a texel reads that texel alone) and run from the zenith to
/// the nadir evenly in angle, π / (n − 1) apart — unlike the distance map
/// of the scattering table, whose ground half is 15–30° between texels
/// looking steeply down from low altitudes.
#[test]
fn density_mu_texels_are_even_in_angle_and_invert_their_weights() {
    for (name, grid) in grids() {
        let n = grid.dims[1];
        let step = std::f64::consts::PI / (n - 1) as f64;
        for ir in [0, 1, grid.dims[0] / 2, grid.dims[0] - 1] {
            let r = grid.texel_r(ir);
            for imu in 0..n {
                let mu = grid.density_texel_mu(imu);
                let w = grid.density_r_mu_weights(r, mu);
                let at = w.imu as f64 + w.fmu;
                assert!(
                    (at - imu as f64).abs() < 1e-9,
                    "{name}: texel {imu} reads {at}"
                );
                assert!(
                    (w.ir as f64 + w.fr - ir as f64).abs() < 1e-9,
                    "{name}: r {ir}"
                );
                let angle = step * imu as f64;
                assert!((mu.acos() - angle).abs() < 1e-9, "{name}: texel {imu}");
            }
        }
        assert_eq!(grid.density_texel_mu(0), 1.0);
        assert_eq!(grid.density_texel_mu(n - 1), -1.0);
        // The distance map's widest step in angle, for comparison, a little
        // above the ground (the step across the horizon left out).
        let r = grid.texel_r(1);
        let widest = (1..n)
            .filter(|&i| i != n / 2)
            .map(|i| (grid.texel_mu(r, i).0.acos() - grid.texel_mu(r, i - 1).0.acos()).abs())
            .fold(0.0, f64::max);
        assert!(
            widest > 4.0 * step,
            "{name}: the distance map's widest gap {widest}"
        );
    }
}
