//! # aresky-model
//!
//! How an atmosphere becomes a model, written once: an
//! [`AtmosphereRecipe`] (a preset, a file or parameters; the dust's optical
//! depth; the ground's elevation; the wavelengths; the orders and table
//! settings; the device) is built into an
//! [`aresky_atmosphere::evaluate::AtmosphereModel`] through the table
//! cache, its missing tables computed on the CPU or the GPU, a spectral
//! atmosphere's groups folded into precomputed luminance. `aresky render`,
//! `composite`, `query`, `precompute` and `view`, the validation report
//! and bindings all build their models here; they only map their own
//! inputs (flags, a scene, keyword arguments) onto a recipe.
//!
//! The arrows: `atmosphere` ← `gpu` ← this crate ← `pipeline` ← the CLI.

pub mod build;
pub mod recipe;

pub use build::{Built, Computed, Precomputer};
pub use recipe::{AtmosphereRecipe, CacheMode, Device, Field, Resolved, Source, Wavelengths};

/// Why a recipe could not be built.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// One of the recipe's inputs is wrong: which one, its value and why.
    #[error("{field} = {value}: {reason}")]
    Field {
        field: Field,
        value: String,
        reason: String,
    },
    /// The GPU the recipe asked for is not there or failed.
    #[error("{0}")]
    Device(String),
    #[error(transparent)]
    Atmosphere(#[from] aresky_atmosphere::Error),
    #[error(transparent)]
    Gpu(#[from] aresky_gpu::Error),
}

impl Error {
    /// True where the progress callback stopped the precomputation.
    pub fn is_cancelled(&self) -> bool {
        matches!(
            self,
            Error::Atmosphere(aresky_atmosphere::Error::Cancelled)
                | Error::Gpu(aresky_gpu::Error::Atmosphere(
                    aresky_atmosphere::Error::Cancelled
                ))
        )
    }
}

pub type Result<T> = std::result::Result<T, Error>;
