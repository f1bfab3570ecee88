//! Colour spaces of the outputs: CIE 1931 XYZ and linear sRGB (D65
//! white), IEC 61966-2-1.

/// XYZ → linear sRGB (IEC 61966-2-1, D65).
pub const XYZ_TO_LINEAR_SRGB: [[f64; 3]; 3] = [
    [3.2406, -1.5372, -0.4986],
    [-0.9689, 1.8758, 0.0415],
    [0.0557, -0.2040, 1.0570],
];

/// Linear sRGB (D65) → XYZ (IEC 61966-2-1).
pub const LINEAR_SRGB_TO_XYZ: [[f64; 3]; 3] = [
    [0.4124, 0.3576, 0.1805],
    [0.2126, 0.7152, 0.0722],
    [0.0193, 0.1192, 0.9505],
];

/// `m` × `v`.
pub fn apply(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2])
}

/// CIE xy chromaticity of an XYZ triple.
pub fn chromaticity(xyz: [f64; 3]) -> [f64; 2] {
    let s = xyz[0] + xyz[1] + xyz[2];
    if s > 0.0 {
        [xyz[0] / s, xyz[1] / s]
    } else {
        [0.0, 0.0]
    }
}
