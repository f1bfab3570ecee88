//! From linear radiance to display: exposure, a tone curve, the sRGB
//! transfer function, 8-bit quantisation (exact, or dithered so that smooth
//! gradients do not band).

use crate::image::LinearImage;

/// The curve that compresses exposed radiance into [0, 1]. The
/// discriminant is the display shader's `TONE_*` code.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ToneMapper {
    /// Clamp to [0, 1].
    Clamp = 0,
    /// x / (1 + x) per channel.
    Reinhard = 1,
    /// 1 − exp(−x) per channel (Bruneton's demo), keeps hues.
    Exponential = 2,
    /// Narkowicz's fit of the ACES filmic curve.
    Aces = 3,
}

impl ToneMapper {
    pub fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "clamp" => ToneMapper::Clamp,
            "reinhard" => ToneMapper::Reinhard,
            "exponential" => ToneMapper::Exponential,
            "aces" => ToneMapper::Aces,
            _ => return None,
        })
    }

    pub const NAMES: [&'static str; 4] = ["clamp", "reinhard", "exponential", "aces"];

    /// Every mapper, in the order of [`Self::NAMES`].
    pub const ALL: [ToneMapper; 4] = [
        ToneMapper::Clamp,
        ToneMapper::Reinhard,
        ToneMapper::Exponential,
        ToneMapper::Aces,
    ];

    /// The curve at x ≥ 0.
    pub fn apply(&self, x: f32) -> f32 {
        let x = x.max(0.0);
        match self {
            ToneMapper::Clamp => x.min(1.0),
            ToneMapper::Reinhard => x / (1.0 + x),
            ToneMapper::Exponential => 1.0 - (-x).exp(),
            ToneMapper::Aces => {
                let (a, b, c, d, e) = (2.51, 0.03, 2.43, 0.59, 0.14);
                ((x * (a * x + b)) / (x * (c * x + d) + e)).clamp(0.0, 1.0)
            }
        }
    }
}

/// sRGB transfer function (IEC 61966-2-1) of a linear value in [0, 1].
pub fn srgb_encode(v: f32) -> f32 {
    let v = v.clamp(0.0, 1.0);
    if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// How the encoded value is rounded to 8 bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantise {
    /// To the nearest step: exact, comparable bit for bit (the GPU tone
    /// map's twin).
    Nearest,
    /// With triangular (TPDF) noise of ±1 step added first: the error is
    /// then independent of the signal and its mean is zero, so a gradient
    /// shallower than one step per pixel no longer breaks into bands. The
    /// noise is a hash of the pixel and channel, the same on every run.
    Triangular,
}

/// 8-bit sRGB pixels (RGB, row-major) of `image` × `exposure`, rounded to
/// the nearest step (see [`to_srgb8_quantised`]).
pub fn to_srgb8(image: &LinearImage, exposure: f32, mapper: ToneMapper) -> Vec<u8> {
    to_srgb8_quantised(image, exposure, mapper, Quantise::Nearest)
}

/// 8-bit sRGB pixels (RGB, row-major) of `image` × `exposure`, curve
/// `mapper`, rounded by `quantise`. Black and white (the curve's ends)
/// are never dithered: noise there could only go one way, a bias.
pub fn to_srgb8_quantised(
    image: &LinearImage,
    exposure: f32,
    mapper: ToneMapper,
    quantise: Quantise,
) -> Vec<u8> {
    let width = image.width.max(1);
    image
        .data
        .iter()
        .enumerate()
        .flat_map(|(i, p)| {
            let (x, y) = ((i % width) as u32, (i / width) as u32);
            let mut c = 0u32;
            p.map(|v| {
                let v = if v.is_finite() { v } else { 0.0 };
                let e = srgb_encode(mapper.apply(v * exposure)) * 255.0;
                let noise = match quantise {
                    Quantise::Triangular if e > 0.0 && e < 255.0 => triangular_noise(x, y, c),
                    _ => 0.0,
                };
                c += 1;
                (e + noise + 0.5).clamp(0.0, 255.0) as u8
            })
        })
        .collect()
}

/// Triangular noise in (−1, 1) (the sum of two uniform variables minus 1)
/// for pixel (x, y), channel c, from an integer hash.
pub fn triangular_noise(x: u32, y: u32, c: u32) -> f32 {
    let h = hash(x ^ hash(y ^ hash(c)));
    let u1 = (h & 0xffff) as f32 / 65536.0;
    let u2 = (h >> 16) as f32 / 65536.0;
    u1 + u2 - 1.0
}

/// A 32-bit integer hash with good avalanche (the "lowbias32" constants).
pub fn hash(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^ (x >> 16)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curves_are_monotonic_and_bounded() {
        for m in ToneMapper::NAMES.map(|n| ToneMapper::parse(n).unwrap()) {
            let mut last = -1.0;
            for i in 0..1000 {
                let y = m.apply(i as f32 * 0.02);
                assert!((0.0..=1.0).contains(&y) && y >= last, "{m:?} at {i}");
                last = y;
            }
        }
        assert_eq!(ToneMapper::parse("nope"), None);
    }

    /// A sky-like ramp that rises 20 steps over 1000 pixels.
    fn shallow_ramp() -> LinearImage {
        let mut image = LinearImage::new(1000, 4);
        for (i, p) in image.data.iter_mut().enumerate() {
            let t = (i % 1000) as f32 / 999.0;
            *p = [0.2 + 0.05 * t, 0.1, 0.02 + 0.02 * t];
        }
        image
    }

    /// Longest run of equal values in row 0, channel 0.
    fn longest_run(pixels: &[u8]) -> usize {
        let row: Vec<u8> = pixels.chunks(3).take(1000).map(|p| p[0]).collect();
        let (mut best, mut run) = (1, 1);
        for w in row.windows(2) {
            run = if w[0] == w[1] { run + 1 } else { 1 };
            best = best.max(run);
        }
        best
    }

    #[test]
    fn dithering_breaks_bands_and_keeps_the_mean() {
        let image = shallow_ramp();
        let m = ToneMapper::Clamp;
        let exact = to_srgb8_quantised(&image, 1.0, m, Quantise::Nearest);
        let dithered = to_srgb8_quantised(&image, 1.0, m, Quantise::Triangular);
        assert_eq!(exact, to_srgb8(&image, 1.0, m));
        let (banded, broken) = (longest_run(&exact), longest_run(&dithered));
        assert!(banded >= 30, "the ramp bands without dithering ({banded})");
        assert!(broken * 4 < banded, "dithered run {broken} vs {banded}");
        // The mean of each 50-pixel window stays within 0.2 steps of the
        // unquantised value, and no pixel moves by more than one step.
        for x0 in (0..1000).step_by(50) {
            let (mut got, mut want) = (0.0, 0.0);
            for x in x0..x0 + 50 {
                let v = image.data[x][0];
                let e = srgb_encode(m.apply(v)) * 255.0;
                want += e;
                got += f32::from(dithered[3 * x]);
                assert!((f32::from(dithered[3 * x]) - e).abs() <= 1.5, "pixel {x}");
            }
            assert!(
                (got - want).abs() / 50.0 < 0.2,
                "window {x0}: {got} vs {want}"
            );
        }
        // Deterministic, and black stays black.
        assert_eq!(
            dithered,
            to_srgb8_quantised(&image, 1.0, m, Quantise::Triangular)
        );
        let black = LinearImage::new(8, 8);
        let out = to_srgb8_quantised(&black, 1.0, m, Quantise::Triangular);
        assert!(out.iter().all(|&v| v == 0));
    }

    #[test]
    fn srgb_matches_the_standard_at_known_points() {
        // 18 % grey encodes to 118/255 (0.4613); the linear part below 0.0031308.
        assert!((srgb_encode(0.18) - 0.4613).abs() < 1e-3);
        assert!((srgb_encode(0.002) - 0.02584).abs() < 1e-5);
        assert!((srgb_encode(1.0) - 1.0).abs() < 1e-6);
    }
}
