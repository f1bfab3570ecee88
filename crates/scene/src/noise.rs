//! Seeded value noise in 3D with a quintic fade, and fractal sums of it.

/// A 64-bit mix of the lattice point and the seed (SplitMix64 finaliser).
#[inline]
pub(crate) fn hash(ix: i64, iy: i64, iz: i64, seed: u64) -> u64 {
    let mut h = seed
        ^ (ix as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ (iy as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
        ^ (iz as u64).wrapping_mul(0x1656_67B1_9E37_79F9);
    h = (h ^ (h >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    h = (h ^ (h >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    h ^ (h >> 31)
}

/// Lattice value in [−1, 1].
#[inline]
fn lattice(ix: i64, iy: i64, iz: i64, seed: u64) -> f64 {
    (hash(ix, iy, iz, seed) >> 11) as f64 * (2.0 / (1u64 << 53) as f64) - 1.0
}

#[inline]
fn fade(t: f64) -> f64 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

/// Value noise at p (lattice units), in [−1, 1], C² continuous.
pub fn value_noise(p: [f64; 3], seed: u64) -> f64 {
    let (fx, fy, fz) = (p[0].floor(), p[1].floor(), p[2].floor());
    let (ix, iy, iz) = (fx as i64, fy as i64, fz as i64);
    let (u, v, w) = (fade(p[0] - fx), fade(p[1] - fy), fade(p[2] - fz));
    let l = |dx, dy, dz| lattice(ix + dx, iy + dy, iz + dz, seed);
    let x00 = l(0, 0, 0) + (l(1, 0, 0) - l(0, 0, 0)) * u;
    let x10 = l(0, 1, 0) + (l(1, 1, 0) - l(0, 1, 0)) * u;
    let x01 = l(0, 0, 1) + (l(1, 0, 1) - l(0, 0, 1)) * u;
    let x11 = l(0, 1, 1) + (l(1, 1, 1) - l(0, 1, 1)) * u;
    let y0 = x00 + (x10 - x00) * v;
    let y1 = x01 + (x11 - x01) * v;
    y0 + (y1 - y0) * w
}

/// Fractal sum over octaves of wavelength λ₀/2^k down to `finest_m`:
/// Σ a₀ gᵏ noise(x/λ_k), x in metres. Octaves finer than `finest_m` are
/// left out (level of detail); the last one is faded in, so the sum is
/// continuous in `finest_m`.
pub fn fbm(
    x_m: [f64; 3],
    seed: u64,
    largest_m: f64,
    amplitude_m: f64,
    gain: f64,
    finest_m: f64,
) -> f64 {
    let mut sum = 0.0;
    let (mut lambda, mut amp) = (largest_m, amplitude_m);
    let mut k = 0u64;
    while lambda > 0.5 * finest_m && k < 40 {
        let weight = ((lambda - 0.5 * finest_m) / (0.5 * finest_m)).clamp(0.0, 1.0);
        let s = 1.0 / lambda;
        sum +=
            weight * amp * value_noise([x_m[0] * s, x_m[1] * s, x_m[2] * s], seed.wrapping_add(k));
        lambda *= 0.5;
        amp *= gain;
        k += 1;
    }
    sum
}

/// Largest |fbm| possible (the sum of the amplitudes).
pub fn fbm_bound(largest_m: f64, amplitude_m: f64, gain: f64, finest_m: f64) -> f64 {
    let (mut lambda, mut amp, mut sum) = (largest_m, amplitude_m, 0.0);
    while lambda > 0.5 * finest_m {
        sum += amp;
        lambda *= 0.5;
        amp *= gain;
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_is_bounded_seeded_and_continuous() {
        let mut max: f64 = 0.0;
        for i in 0..2000 {
            let p = [
                i as f64 * 0.173,
                i as f64 * 0.091 - 3.0,
                (i % 17) as f64 * 0.37,
            ];
            let v = value_noise(p, 7);
            max = max.max(v.abs());
            assert!(v.abs() <= 1.0);
            let q = [p[0] + 1e-7, p[1], p[2]];
            assert!((value_noise(q, 7) - v).abs() < 1e-5, "continuous at {p:?}");
        }
        assert!(max > 0.5, "noise must vary ({max})");
        assert_ne!(
            value_noise([0.5, 0.5, 0.5], 1),
            value_noise([0.5, 0.5, 0.5], 2)
        );
        // Lattice points hold the hashed values exactly.
        assert_eq!(value_noise([3.0, -2.0, 5.0], 9), lattice(3, -2, 5, 9));
    }

    #[test]
    fn fbm_respects_its_bound_and_level_of_detail() {
        let b = fbm_bound(1000.0, 100.0, 0.5, 1.0);
        for i in 0..500 {
            let x = [i as f64 * 13.7, i as f64 * -7.1, 42.0];
            assert!(fbm(x, 3, 1000.0, 100.0, 0.5, 1.0).abs() <= b);
            // Coarser detail changes the value by at most the dropped octaves.
            let fine = fbm(x, 3, 1000.0, 100.0, 0.5, 1.0);
            let coarse = fbm(x, 3, 1000.0, 100.0, 0.5, 64.0);
            assert!(
                (fine - coarse).abs() <= fbm_bound(62.5, 100.0 * 0.5f64.powi(4), 0.5, 1.0) + 1e-9
            );
        }
    }
}
