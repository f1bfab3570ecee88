//! The colour path against its standards: the sRGB matrices (IEC
//! 61966-2-1: inverse of each other, D65 white), CIE L*a*b* of known XYZ
//! and CIEDE2000 against the test pairs of Sharma, Wu & Dalal (2005).

use aresky_atmosphere::physics::color::{
    apply, chromaticity, delta_e_2000, xyz_to_lab, D65_WHITE_XYZ, LINEAR_SRGB_TO_XYZ,
    XYZ_TO_LINEAR_SRGB,
};

#[test]
fn ciede2000_matches_the_published_test_pairs() {
    // (Lab 1, Lab 2, ΔE00) from Sharma, Wu & Dalal 2005, Table 1.
    let pairs = [
        ([50.0, 2.6772, -79.7751], [50.0, 0.0, -82.7485], 2.0425),
        ([50.0, 0.0, 0.0], [50.0, -1.0, 2.0], 2.3669),
        ([50.0, 2.5, 0.0], [73.0, 25.0, -18.0], 27.1492),
        (
            [60.2574, -34.0099, 36.2677],
            [60.4626, -34.1751, 39.4387],
            1.2644,
        ),
        ([50.0, 2.5, 0.0], [50.0, 0.0, -2.5], 4.3065),
        (
            [22.7233, 20.0904, -46.6940],
            [23.0331, 14.9730, -42.5619],
            2.0373,
        ),
    ];
    for (a, b, want) in pairs {
        let got = delta_e_2000(a, b);
        assert!((got - want).abs() < 1e-4, "{a:?} {b:?}: {got} ≠ {want}");
        assert!((delta_e_2000(b, a) - got).abs() < 1e-9, "symmetric");
    }
    assert_eq!(delta_e_2000([40.0, 10.0, -5.0], [40.0, 10.0, -5.0]), 0.0);
}

#[test]
fn lab_of_white_grey_and_a_primary() {
    let white = xyz_to_lab(D65_WHITE_XYZ, D65_WHITE_XYZ);
    assert!((white[0] - 100.0).abs() < 1e-9 && white[1].abs() < 1e-9 && white[2].abs() < 1e-9);
    // 18 % grey: L* = 116·0.18^(1/3) − 16 = 49.496.
    let grey = xyz_to_lab(D65_WHITE_XYZ.map(|v| 0.18 * v), D65_WHITE_XYZ);
    assert!((grey[0] - 49.496).abs() < 1e-3, "{grey:?}");
    // sRGB red (XYZ 0.4124, 0.2126, 0.0193): L* 53.24, a* 80.09, b* 67.20.
    let red = xyz_to_lab([0.4124, 0.2126, 0.0193], D65_WHITE_XYZ);
    for (g, w) in red.iter().zip([53.24, 80.09, 67.20]) {
        assert!((g - w).abs() < 0.05, "{red:?}");
    }
}

#[test]
fn srgb_matrices_are_inverse_and_map_d65_to_white() {
    // D65 (Y = 1): x = 0.3127, y = 0.3290.
    let white = apply(&LINEAR_SRGB_TO_XYZ, [1.0, 1.0, 1.0]);
    let [x, y] = chromaticity(white);
    assert!(
        (x - 0.3127).abs() < 2e-4 && (y - 0.3290).abs() < 2e-4,
        "{x} {y}"
    );
    assert!((white[1] - 1.0).abs() < 1e-3);
    for v in [[1.0, 0.0, 0.0], [0.2, 0.5, 0.9]] {
        let back = apply(&XYZ_TO_LINEAR_SRGB, apply(&LINEAR_SRGB_TO_XYZ, v));
        for c in 0..3 {
            assert!((back[c] - v[c]).abs() < 2e-3, "{v:?} → {back:?}");
        }
    }
}
