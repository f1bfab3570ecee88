//! A scene over time: the camera and sun of frame `i` of a sequence, and
//! where the sun is (from a local azimuth and elevation, or from a date and
//! site through Mars24 / NOAA).

use crate::camera::{PlacedCamera, SceneCamera};
use crate::heightfield::tangent_basis;
use crate::scene::{Scene, SunSpec};
use crate::terrain::direction;
use aresky_ephemeris::{earth::EarthSun, mars24::MarsOrbit, sites::parse_site, UtcTime};
use glam::DVec3;

impl Scene {
    /// Frame `i` of `n`: the sequence's values interpolated linearly from
    /// the scene's (frame 0) to the `[sequence]` ends (frame `n − 1`).
    pub fn at_frame(&self, i: usize, n: usize) -> aresky_ephemeris::Result<(SceneCamera, SunSpec)> {
        let f = if n > 1 {
            i as f64 / (n - 1) as f64
        } else {
            0.0
        };
        let mut camera = self.camera;
        let Some(q) = &self.sequence else {
            return Ok((camera, self.sun.clone()));
        };
        let lerp = |a: f64, b: Option<f64>| b.map_or(a, |b| a + (b - a) * f);
        camera.altitude_m = lerp(camera.altitude_m, q.camera_altitude_end_m);
        camera.heading_deg = lerp(camera.heading_deg, q.camera_heading_end_deg);
        camera.pitch_deg = lerp(camera.pitch_deg, q.camera_pitch_end_deg);
        camera.latitude_deg = lerp(camera.latitude_deg, q.camera_latitude_end_deg);
        camera.longitude_deg = lerp(camera.longitude_deg, q.camera_longitude_end_deg);
        let sun = match &self.sun {
            SunSpec::Local {
                azimuth_deg,
                elevation_deg,
            } => SunSpec::Local {
                azimuth_deg: lerp(*azimuth_deg, q.sun_azimuth_end_deg),
                elevation_deg: lerp(*elevation_deg, q.sun_elevation_end_deg),
            },
            SunSpec::Dated { utc, site, earth } => {
                let utc = match &q.utc_end {
                    None => utc.clone(),
                    Some(end) => {
                        let (a, b) = (UtcTime::parse(utc)?, UtcTime::parse(end)?);
                        let span = b.seconds_since(&a);
                        a.plus_seconds(span * f).to_iso()
                    }
                };
                SunSpec::Dated {
                    utc,
                    site: site.clone(),
                    earth: *earth,
                }
            }
        };
        Ok((camera, sun))
    }
}

impl SunSpec {
    /// The unit direction to the sun in the planet frame, and the solar
    /// irradiance factor ((1 AU / distance)² for Earth, (mean / distance)²
    /// for Mars; 1 for a local sun).
    pub fn direction(&self, camera: &PlacedCamera) -> aresky_ephemeris::Result<(DVec3, f64)> {
        Ok(match self {
            SunSpec::Local {
                azimuth_deg,
                elevation_deg,
            } => {
                let (a, e) = (azimuth_deg.to_radians(), elevation_deg.to_radians());
                let d = camera.east * (a.sin() * e.cos())
                    + camera.north * (a.cos() * e.cos())
                    + camera.up * e.sin();
                (d, 1.0)
            }
            SunSpec::Dated { utc, site, earth } => {
                let t = UtcTime::parse(utc)?;
                let (lat, lon) = parse_site(site)?;
                let (s, factor) = if *earth {
                    let e = EarthSun::at(&t);
                    (e.sun_at(lat, lon), e.irradiance_factor())
                } else {
                    let o = MarsOrbit::at(&t);
                    (o.sun_at(lat, lon), o.irradiance_factor())
                };
                let up = direction(lat, lon);
                let (east, north) = tangent_basis(up);
                let [x, y, z] = s.direction_enu();
                (east * x + north * y + up * z, factor)
            }
        })
    }
}
