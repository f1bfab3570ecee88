//! Physics functions: scattering coefficients, phase functions, ray geometry,
//! spectra and colour.
//! Each function names the equation it computes.

pub mod color;
pub mod geometry;
pub mod mie;
pub mod phase;
pub mod rayleigh;
pub mod spectra;
