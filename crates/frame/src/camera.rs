//! Cameras and planets as a renderer describes them: matrices in its own
//! world units, double precision on the CPU.

use crate::{Error, Result};
use glam::{DMat4, DQuat, DVec3, DVec4};

/// How the renderer's depth buffer maps distance to [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DepthConvention {
    /// Near plane 0, far plane 1.
    Standard,
    /// Near plane 1, far plane (or infinity) 0.
    ReversedZ,
}

impl DepthConvention {
    pub fn far_plane_depth(&self) -> f64 {
        match self {
            DepthConvention::Standard => 1.0,
            DepthConvention::ReversedZ => 0.0,
        }
    }

    /// Whether a depth value means "nothing drawn" (the far plane).
    pub fn is_far(&self, depth: f32) -> bool {
        match self {
            DepthConvention::Standard => depth >= 1.0,
            DepthConvention::ReversedZ => depth <= 0.0,
        }
    }
}

/// NDC x of the centre of pixel column `x` of `width` (−1 left, +1 right).
#[inline]
pub fn pixel_ndc_x(x: usize, width: usize) -> f64 {
    2.0 * (x as f64 + 0.5) / width as f64 - 1.0
}

/// NDC y of the centre of pixel row `y` of `height`, top row first (+1 top),
/// as wgpu's framebuffer coordinates.
#[inline]
pub fn pixel_ndc_y(y: usize, height: usize) -> f64 {
    1.0 - 2.0 * (y as f64 + 0.5) / height as f64
}

/// The planet in the renderer's world: centre and orientation (planet frame
/// → world) in world units, and the world unit in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanetFrame {
    pub center: DVec3,
    pub orientation: DQuat,
    pub metres_per_unit: f64,
}

impl PlanetFrame {
    /// A world point, in metres in the planet frame (centre at the origin).
    pub fn point_to_planet_m(&self, p: DVec3) -> DVec3 {
        self.orientation.inverse() * (p - self.center) * self.metres_per_unit
    }

    /// A world direction in the planet frame.
    pub fn direction_to_planet(&self, d: DVec3) -> DVec3 {
        self.orientation.inverse() * d
    }
}

/// The renderer's camera for one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraFrame {
    /// World → view.
    pub view: DMat4,
    /// View → clip, depth in [0, 1] as wgpu/Vulkan/D3D.
    pub projection: DMat4,
    pub depth: DepthConvention,
}

/// Per-frame derived data. Unprojection is camera-relative: the inverse of
/// projection × (view without its translation) turns NDC into offsets from
/// the camera, so a camera millions of units from the origin keeps full
/// precision near it.
#[derive(Debug, Clone, Copy)]
pub struct Unprojector {
    inverse_relative: DMat4,
    pub camera_world: DVec3,
    far_depth: f64,
}

impl Unprojector {
    pub fn new(camera: &CameraFrame) -> Result<Self> {
        let all_finite = |m: &DMat4| m.to_cols_array().iter().all(|v| v.is_finite());
        if !all_finite(&camera.view) {
            return Err(Error::input("view matrix", "has non-finite entries"));
        }
        if !all_finite(&camera.projection) {
            return Err(Error::input("projection matrix", "has non-finite entries"));
        }
        let view_inverse = camera.view.inverse();
        if !all_finite(&view_inverse) || camera.view.determinant() == 0.0 {
            return Err(Error::input("view matrix", "is singular"));
        }
        let mut rotation_only = camera.view;
        rotation_only.w_axis = DVec4::new(0.0, 0.0, 0.0, 1.0);
        let m = camera.projection * rotation_only;
        let inv = m.inverse();
        if m.determinant() == 0.0 || !all_finite(&inv) {
            return Err(Error::input(
                "projection matrix",
                "is singular (cannot unproject pixels)",
            ));
        }
        let cam = view_inverse * DVec4::new(0.0, 0.0, 0.0, 1.0);
        Ok(Unprojector {
            inverse_relative: inv,
            camera_world: cam.truncate() / cam.w,
            far_depth: camera.depth.far_plane_depth(),
        })
    }

    /// NDC → homogeneous offset from the camera (world units), the inverse
    /// of projection × (view without its translation).
    pub fn inverse_relative(&self) -> DMat4 {
        self.inverse_relative
    }

    /// Depth of the far plane in the camera's convention.
    pub fn far_depth(&self) -> f64 {
        self.far_depth
    }

    /// Unit world direction of the view ray through NDC (x, y), from the
    /// far plane (a point at infinity for an infinite reversed-Z
    /// projection: then the homogeneous vector is the direction).
    pub fn ray_direction(&self, ndc_x: f64, ndc_y: f64) -> DVec3 {
        let h = self.inverse_relative * DVec4::new(ndc_x, ndc_y, self.far_depth, 1.0);
        let xyz = h.truncate();
        if h.w.abs() <= 1e-12 * xyz.length() {
            // Sign from a point in front of the camera (depth half-way).
            let mid = self.inverse_relative * DVec4::new(ndc_x, ndc_y, 0.5, 1.0);
            let forward = mid.truncate() / mid.w;
            return if xyz.dot(forward) < 0.0 { -xyz } else { xyz }.normalize();
        }
        (xyz / h.w).normalize()
    }

    /// Offset from the camera (world units) of the point at NDC (x, y) and
    /// buffer depth `d`.
    pub fn offset(&self, ndc_x: f64, ndc_y: f64, d: f64) -> DVec3 {
        let h = self.inverse_relative * DVec4::new(ndc_x, ndc_y, d, 1.0);
        h.truncate() / h.w
    }
}
