//! The linear image every stage passes on.

/// A linear RGB image, row-major, top row first. Channels follow the
/// atmosphere's wavelengths; values are radiance (W m⁻² sr⁻¹ nm⁻¹) or, for
/// `crate::pass::SurfaceMode::Albedo`, reflectance.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearImage {
    pub width: usize,
    pub height: usize,
    pub data: Vec<[f32; 3]>,
}

impl LinearImage {
    pub fn new(width: usize, height: usize) -> Self {
        LinearImage {
            width,
            height,
            data: vec![[0.0; 3]; width * height],
        }
    }
}
