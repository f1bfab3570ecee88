//! # aresky-pipeline
//!
//! One frame of a scene, the way `aresky render` and `aresky view` both make
//! it: the scene's camera and sun at a time ([`aresky_scene::timeline`]),
//! the terrain (the CPU ray marcher or the GPU raster, [`aresky_scene`]),
//! then the atmosphere over the renderer's colour and depth (the CPU twin
//! [`aresky_composite::composite`] or the GPU [`aresky_gpu::AtmospherePass`]).
//! Tone mapping ([`aresky_frame::tonemap`]) and files are the caller's.
//!
//! A scene's atmosphere is an [`aresky_model::AtmosphereRecipe`]
//! ([`scene_recipe`]), built by `aresky-model`.
//!
//! The arrows: `frame` ← `atmosphere` ← `composite`, `frame` ←
//! `atmosphere` ← `gpu` ← `model`,
//! `frame` ← `scene`, and this crate on top of them all.

pub mod backend;
pub mod frame;
pub mod planet;
pub mod recipe;
pub mod scene_file;
pub mod spectral;
pub mod terrain;
pub mod timing;

pub use aresky_model::Device;
pub use backend::{Backend, GpuBackend};
pub use frame::{scene_light, Frame, FramePipeline, FrameTimings};
pub use planet::PLANET;
pub use recipe::{scene_ground_elevation_m, scene_recipe};
pub use scene_file::load_scene;
pub use spectral::spectral_images;
pub use terrain::{
    heightfield_around, place_camera, place_over, terrain_spacing_m, TerrainSources,
};

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("{0}")]
    Input(String),
    #[error(transparent)]
    Time(#[from] aresky_ephemeris::Error),
    #[error(transparent)]
    Map(#[from] aresky_scene::maps::MapError),
    #[error(transparent)]
    Scene(#[from] aresky_scene::SceneError),
    #[error(transparent)]
    Composite(#[from] aresky_composite::Error),
    #[error(transparent)]
    Gpu(#[from] aresky_gpu::Error),
    #[error(transparent)]
    Frame(#[from] aresky_frame::Error),
    #[error(transparent)]
    Model(#[from] aresky_model::Error),
}

pub type Result<T> = std::result::Result<T, Error>;
