//! # aresky-atmosphere
//!
//! Physically based atmospheric scattering for planets, after Bruneton &
//! Neyret 2008 and Bruneton 2017, as used by Collienne et al. for Mars.
//! The pipeline, one module per step:
//!
//! - [`params`]: the atmosphere definition (TOML format, presets),
//! - [`physics`]: scattering coefficients, phase functions, ray geometry,
//! - [`tables`]: table layouts, their parameterisation and lookups,
//! - [`precompute`]: the tables on the CPU, all scattering orders,
//! - [`spectral`]: N wavelengths as groups of three, CIE colour and
//!   precomputed luminance,
//! - [`evaluate`]: sky radiance, aerial perspective, irradiance,
//! - [`io`]: table files (`.npy` + manifest) and the cache.
//!
//! ```no_run
//! use aresky_atmosphere::{params::presets, precompute, evaluate::AtmosphereModel};
//! let params = presets::preset("earth").unwrap();
//! let tables = precompute::precompute(&params, &Default::default(), &|_| {}).unwrap();
//! let model = AtmosphereModel::new(params, tables);
//! let camera = glam::DVec3::new(0.0, 0.0, 6_360_100.0);
//! let sky = model.sky_radiance(camera, glam::DVec3::Z, glam::DVec3::new(0.0, 1.0, 1.0));
//! println!("{:?}", sky.radiance);
//! ```

pub mod error;
pub mod evaluate;
pub mod io;
pub mod math;
pub mod memory;
pub mod params;
pub mod physics;
pub mod precompute;
pub mod spectral;
pub mod tables;

pub use error::{Error, Result};
