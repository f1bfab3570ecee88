//! Branch-free, call-free polynomial acos and exp for the precomputation's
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
