//! # aresky-composite
//!
//! The atmosphere as a post-process (Collienne et al., section 5) over any
//! renderer, from its colour image, depth buffer and camera matrices only.
//! This is the CPU implementation; the GPU pass (`aresky-gpu`'s
//! `AtmospherePass`, `shaders/pass.wgsl`) takes the same frame types and
//! does the same per-pixel steps:
//!
//! 1. the view ray from the inverse projection of the far plane,
//! 2. sky pixels (depth at the far plane): sky radiance plus the sun disc, or
//!    an analytic ground sphere if the ray meets the planet,
//! 3. surface pixels: the surface point from the depth, then in-scattering
//!    from the camera minus transmittance × in-scattering from the point
//!    (the rough-terrain correction), plus the attenuated surface light.

pub mod pixel;
pub mod spectral;
pub mod synthetic;

// The frame types and the pass's settings are the pass's inputs:
// re-exported so that a renderer needs one import (they live in
// `aresky-frame`, below the atmosphere and below the GPU pass).
pub use aresky_frame::pass::{validate_frame, CompositeSettings, SurfaceMode};
pub use aresky_frame::{
    pixel_ndc_x, pixel_ndc_y, CameraFrame, DepthConvention, LinearImage, PlanetFrame, Unprojector,
};
pub use pixel::{composite, validate_inputs, Inputs, NEGATIVE_COLOUR_TOLERANCE};

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum Error {
    #[error("{what}: {reason}")]
    Input { what: String, reason: String },
    #[error(transparent)]
    Frame(#[from] aresky_frame::Error),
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
