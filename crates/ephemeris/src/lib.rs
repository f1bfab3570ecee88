//! # aresky-ephemeris
//!
//! Where the sun is, from a UTC time and a site: on Mars by the Mars24
//! algorithm (Allison & McEwen 2000), on Earth by the NOAA low-precision
//! solar position (after Meeus). Angles in degrees, times in hours unless
//! noted.

pub mod earth;
pub mod mars24;
pub mod sites;
pub mod time;

pub use time::UtcTime;

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum Error {
    #[error("utc `{input}`: {reason}")]
    Time { input: String, reason: String },
    #[error("site `{input}`: {reason}")]
    Site { input: String, reason: String },
}

pub type Result<T> = std::result::Result<T, Error>;

/// The sun seen from a site.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SunAtSite {
    /// Solar zenith angle, degrees.
    pub solar_zenith: f64,
    /// Solar azimuth, degrees clockwise from north (90 = east).
    pub solar_azimuth: f64,
}

impl SunAtSite {
    /// Unit vector toward the sun in the local frame (x east, y north, z up).
    pub fn direction_enu(&self) -> [f64; 3] {
        let (z, a) = (
            self.solar_zenith.to_radians(),
            self.solar_azimuth.to_radians(),
        );
        [z.sin() * a.sin(), z.sin() * a.cos(), z.cos()]
    }
}

/// Zenith and azimuth of a body at declination `dec` seen from latitude
/// `lat` at hour angle `hour_angle` (degrees, positive west/afternoon):
/// cos Z = sin δ sin φ + cos δ cos φ cos H (Mars24 step C-6),
/// A = atan2(−sin H, cos φ tan δ − sin φ cos H) (C-7, from north, eastward).
pub fn zenith_azimuth(dec: f64, lat: f64, hour_angle: f64) -> SunAtSite {
    let (d, p, h) = (dec.to_radians(), lat.to_radians(), hour_angle.to_radians());
    let cos_z = (d.sin() * p.sin() + d.cos() * p.cos() * h.cos()).clamp(-1.0, 1.0);
    let az = (-h.sin()).atan2(p.cos() * d.tan() - p.sin() * h.cos());
    SunAtSite {
        solar_zenith: cos_z.acos().to_degrees(),
        solar_azimuth: az.to_degrees().rem_euclid(360.0),
    }
}
