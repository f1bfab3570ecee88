//! Branch-free, call-free polynomial acos, atan and exp for the precomputation's
//! hot loops: a loop over them vectorises, where a loop over the library
//! functions makes one call per element. Both are far more accurate than
//! the f32 tables they feed.

/// acos x (radians) by Abramowitz & Stegun's 4.4.46, √(1 − |x|) times a
/// degree-7 polynomial (|error| ≤ 2·10⁻⁸, and relative error ≤ 2·10⁻⁸ near
/// x = 1, where the √ factor takes the error to 0 with acos), reflected
/// for x < 0. x is clamped to [−1, 1].
#[inline]
pub fn acos_poly(x: f64) -> f64 {
    const A: [f64; 8] = [
        1.570_796_305_0,
        -0.214_598_801_6,
        0.088_978_987_4,
        -0.050_174_304_6,
        0.030_891_881_0,
        -0.017_088_125_6,
        0.006_670_090_1,
        -0.001_262_491_1,
    ];
    let a = x.abs().min(1.0);
    let p = A.iter().rev().fold(0.0, |p, &c| p * a + c);
    let r = (1.0 - a).sqrt() * p;
    if x < 0.0 {
        std::f64::consts::PI - r
    } else {
        r
    }
}

/// atan z (radians) for |z| ≤ 1 by Abramowitz & Stegun's 4.4.49, z times
/// a degree-8 polynomial in z² (|error| ≤ 2·10⁻⁸).
#[inline]
pub fn atan_poly(z: f64) -> f64 {
    const A: [f64; 9] = [
        1.0,
        -0.333_331_452_8,
        0.199_935_508_5,
        -0.142_088_994_4,
        0.106_562_639_3,
        -0.075_289_640_0,
        0.042_909_613_8,
        -0.016_165_736_7,
        0.002_866_225_7,
    ];
    let z2 = z * z;
    z * A.iter().rev().fold(0.0, |p, &c| p * z2 + c)
}

/// The angle in [0, π] whose cosine and sine are proportional to `c` and
/// `s` ≥ 0 (atan2(s, c) by [`atan_poly`], |error| ≤ 2·10⁻⁸; 0 for c = s =
/// 0). Unlike acos of a rounded cosine it keeps its precision at 0 and π.
#[inline]
pub fn angle_from_cos_sin(c: f64, s: f64) -> f64 {
    let (ac, s) = (c.abs(), s.max(0.0));
    // The angle from the ±c axis, in [0, π/2].
    let a = if ac >= s {
        if ac > 0.0 {
            atan_poly(s / ac)
        } else {
            0.0
        }
    } else {
        std::f64::consts::FRAC_PI_2 - atan_poly(ac / s)
    };
    if c < 0.0 {
        std::f64::consts::PI - a
    } else {
        a
    }
}

/// e^x for x ≤ 0 (x above 0 is taken as 0, below −708 as −708, where
/// e^x < 10⁻³⁰⁷ is 0 to any f32 table; NaN stays NaN): x = k ln 2 + y
/// with |y| ≤ ln 2 / 2 (Cody–Waite, ln 2 in two parts), e^y by its Taylor
/// series to y¹⁰ (relative error ≤ 3·10⁻¹³), and 2^k by building the
/// float's exponent bits, so that no step is a call or a branch.
#[inline]
pub fn exp_poly(x: f64) -> f64 {
    // 1.5 · 2⁵²: adding it rounds to an integer held in the low mantissa bits.
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    const LN2_HI: f64 = 0.693_147_180_369_123_8;
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    let x = x.clamp(-708.0, 0.0);
    let shifted = x * std::f64::consts::LOG2_E + SHIFT;
    let k = shifted - SHIFT;
    let y = (x - k * LN2_HI) - k * LN2_LO;
    // Σ yⁿ/n!, n ≤ 10, by Horner.
    const C: [f64; 11] = [
        1.0,
        1.0,
        1.0 / 2.0,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5040.0,
        1.0 / 40320.0,
        1.0 / 362880.0,
        1.0 / 3628800.0,
    ];
    let p = C.iter().rev().fold(0.0, |p, &c| p * y + c);
    // k as an integer, from the mantissa of `shifted` (|k| < 2⁵¹).
    let k_bits = shifted.to_bits().wrapping_sub(SHIFT.to_bits());
    let scale = f64::from_bits(k_bits.wrapping_add(1023) << 52);
    p * scale
}
