//! From linear radiance to display: exposure, a tone curve, the sRGB
//! transfer function, 8-bit quantisation.

use crate::image::LinearImage;

/// The curve that compresses exposed radiance into [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ToneMapper {
    /// Clamp to [0, 1].
    Clamp,
    /// x / (1 + x) per channel.
    Reinhard,
    /// 1 − exp(−x) per channel (Bruneton's demo), keeps hues.
    Exponential,
    /// Narkowicz's fit of the ACES filmic curve.
    Aces,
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

/// 8-bit sRGB pixels (RGB, row-major) of `image` × `exposure`.
pub fn to_srgb8(image: &LinearImage, exposure: f32, mapper: ToneMapper) -> Vec<u8> {
    image
        .data
        .iter()
        .flat_map(|p| {
            p.map(|v| {
                let v = if v.is_finite() { v } else { 0.0 };
                (srgb_encode(mapper.apply(v * exposure)) * 255.0 + 0.5) as u8
            })
        })
        .collect()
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

    #[test]
    fn srgb_matches_the_standard_at_known_points() {
        // 18 % grey encodes to 118/255 (0.4613); the linear part below 0.0031308.
        assert!((srgb_encode(0.18) - 0.4613).abs() < 1e-3);
        assert!((srgb_encode(0.002) - 0.02584).abs() < 1e-5);
        assert!((srgb_encode(1.0) - 1.0).abs() < 1e-6);
    }
}
