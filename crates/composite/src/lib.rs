//! # aresky-composite
//!
//! The atmosphere as a post-process (Collienne et al., section 5) over any
//! renderer, from its colour image, depth buffer and camera matrices only.
//! This is the CPU implementation; the GPU pass will use the same frame
//! types and the same per-pixel steps:
//!
//! 1. the view ray from the inverse projection of the far plane,
//! 2. sky pixels (depth at the far plane): sky radiance plus the sun disc, or
//!    an analytic ground sphere if the ray meets the planet,
//! 3. surface pixels: the surface point from the depth, then in-scattering
//!    from the camera minus transmittance × in-scattering from the point
//!    (the rough-terrain correction), plus the attenuated surface light.

pub mod frame;
pub mod pixel;
pub mod synthetic;
pub mod tonemap;

pub use frame::{pixel_ndc_x, pixel_ndc_y, CameraFrame, DepthConvention, PlanetFrame, Unprojector};
pub use pixel::{composite, validate_frame, CompositeSettings, Inputs, LinearImage, SurfaceMode};

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum Error {
    #[error("{what}: {reason}")]
    Input { what: String, reason: String },
}

impl Error {
    pub(crate) fn input(what: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Input {
            what: what.into(),
            reason: reason.into(),
        }
    }
}

pub type Result<T> = std::result::Result<T, Error>;
