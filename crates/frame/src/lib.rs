//! # aresky-frame
//!
//! The bottom of the pipeline: what the renderer, the atmosphere pass and
//! the programs around them all pass to each other, with no atmosphere code.
//!
//! - [`camera`]: cameras and planets as a renderer describes them
//!   ([`CameraFrame`], [`PlanetFrame`], the depth convention and the
//!   inverse projection of a pixel);
//! - [`image`]: the linear image ([`LinearImage`]);
//! - [`pass`]: the atmosphere pass's settings and their validation, which
//!   the CPU composite and the GPU pass share;
//! - [`tonemap`]: from linear radiance to 8-bit sRGB;
//! - [`gpu`]: the wgpu device ([`GpuContext`]), moving images and tables
//!   between the CPU and the GPU, GPU timestamps, and the CPU↔GPU contract
//!   every shader keeps: derived uniform layouts (`gpu::layout`), constants
//!   from Rust (`gpu::prelude`) and their reflection test (`gpu::reflect`).

pub mod camera;
pub mod gpu;
pub mod image;
pub mod pass;
pub mod tonemap;

pub use camera::{
    pixel_ndc_x, pixel_ndc_y, CameraFrame, DepthConvention, PlanetFrame, Unprojector,
};
pub use gpu::{test_context, GpuContext};
pub use image::LinearImage;
pub use wgpu;

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum Error {
    #[error("{what}: {reason}")]
    Input { what: String, reason: String },
    #[error("no GPU adapter: {0}")]
    NoAdapter(String),
    #[error("GPU device: {0}")]
    Device(String),
}

impl Error {
    pub fn input(what: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Input {
            what: what.into(),
            reason: reason.into(),
        }
    }
}

pub type Result<T> = std::result::Result<T, Error>;
