//! # aresky-gpu
//!
//! The atmosphere on the GPU with wgpu and WGSL:
//!
//! - [`GpuAtmosphere`]: the table set in textures (uploaded from the CPU
//!   precomputation or computed on the GPU, [`precompute`]) with the
//!   atmosphere's constants;
//! - [`AtmospherePass`]: the post-process over any renderer's colour and
//!   depth (Collienne et al., section 5), the GPU twin of
//!   `aresky_composite::composite` with the same inputs and steps;
//! - [`medium`]: the medium its shaders walk rays through (bind group 0),
//!   so that the pass integrates single scattering along each pixel's ray
//!   as the CPU does, where the uploaded model holds tables of multiple
//!   scattering alone ([`GpuAtmosphere::upload`]).
//!
//! The WGSL in `src/shaders/` mirrors the Rust functions of the same names
//! (see the comments there); [`twin`] runs one of them over a grid of
//! inputs, and `tests/twins.rs` compares it with its Rust twin. The
//! shaders' constants and enum codes are written from Rust (a prelude),
//! their uniforms derive their layouts, and each uniform's reflection test
//! holds it against naga's layout of the shader.

pub mod medium;
pub mod pass;
pub mod precompute;
pub mod shaders;
pub mod tables;
pub mod twin;

// The device, transfers and timestamps live below the atmosphere, in
// `aresky-frame`; re-exported for users of the pass.
pub use aresky_frame::gpu::{timing, transfer};
pub use aresky_frame::wgpu;
pub use aresky_frame::{test_context, GpuContext};
pub use pass::{AtmospherePass, PassConfig, PassInputs};
pub use precompute::GpuPrecomputer;
pub use tables::GpuAtmosphere;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("GPU device: {0}")]
    Device(String),
    #[error("{what}: {reason}")]
    Input { what: String, reason: String },
    #[error(transparent)]
    Frame(#[from] aresky_frame::Error),
    #[error(transparent)]
    Atmosphere(#[from] aresky_atmosphere::Error),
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
