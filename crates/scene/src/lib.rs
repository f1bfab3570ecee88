//! # aresky-scene
//!
//! The planet renderer the atmosphere is added to — and which knows nothing
//! of it: procedural terrain (fractal noise, craters, mounds), a heightfield
//! clipmap around the camera, a CPU ray marcher with exact depth and terrain
//! shadows, lit with the unattenuated sun or writing albedo + normals; and
//! scene files that tie an atmosphere, a terrain, a camera and a sun
//! together.

pub mod camera;
pub mod clipmap;
mod crater;
pub mod crater_field;
pub mod heightfield;
pub mod intersect;
pub mod maps;
pub mod noise;
pub mod presets;
pub mod raster;
pub mod raymarch;
pub mod scene;
pub mod shadows;
pub mod terrain;
pub mod timeline;

pub use camera::{AltitudeReference, PlacedCamera, SceneCamera};
pub use heightfield::Heightfield;
pub use raymarch::{render, Lighting, RenderedFrame, Shading};
pub use scene::{Orders, Scene, SceneError, Sequence, SunSpec};
