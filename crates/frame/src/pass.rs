//! What the atmosphere pass is told besides the renderer's buffers: the
//! sun, the exposure, what the colour means, the sun disc
//! ([`CompositeSettings`]), and their validation with the planet frame
//! ([`validate_frame`]). The CPU composite (`aresky-composite`) and the GPU
//! pass (`aresky-gpu`) both take these, so they live below both.

use crate::{Error, PlanetFrame, Result};
use glam::DVec3;

/// `v / |v|` without overflow or underflow (scaled by its largest component
/// first, so `[1e200, 0, 0]` is the x axis); `None` for a zero or
/// non-finite vector. (The atmosphere's `physics::geometry::unit_direction`
/// is the same function for the atmosphere's own inputs; this crate sits
/// below the atmosphere.)
pub fn unit_direction(v: DVec3) -> Option<DVec3> {
    if !v.is_finite() {
        return None;
    }
    let m = v.abs().max_element();
    if m == 0.0 {
        return None;
    }
    let u = v / m;
    Some(u / u.length())
}

/// What the renderer's colour means on surface pixels. The discriminant is
/// the GPU pass's `SURFACE_*` code.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SurfaceMode {
    /// The paper's mode: the colour is the surface radiance the renderer
    /// computed with the unattenuated sun (same units as the atmosphere's
    /// solar irradiance). The pass attenuates it twice — by the sun's
    /// transmittance to the point and by the point-to-camera transmittance —
    /// and adds no sky light (the albedo is unknown).
    LitColor = 0,
    /// A G-buffer: the colour is the Lambertian albedo and `Inputs::normals`
    /// the world-space normal; the pass lights it with sun and sky
    /// irradiance from the tables (Bruneton 2017).
    Albedo = 1,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompositeSettings {
    /// Direction toward the sun in the renderer's world.
    pub sun_direction_world: DVec3,
    /// Factor applied to the output radiance.
    pub exposure: f64,
    pub surface: SurfaceMode,
    /// Draw the sun disc on sky pixels.
    pub sun_disc: bool,
    /// Solar irradiance relative to the atmosphere's (e.g. (a/r)² from the
    /// sun's distance). Everything the atmosphere adds scales with it (the
    /// tables are linear in the solar irradiance); a lit colour from the
    /// renderer does not.
    pub solar_scale: f64,
    /// Angular radius of the sun disc, radians; `None`: the atmosphere's.
    pub sun_angular_radius_rad: Option<f64>,
}

impl CompositeSettings {
    /// Defaults: exposure 1, the paper's lit-colour mode, sun disc drawn,
    /// the atmosphere's sun.
    pub fn new(sun_direction_world: DVec3) -> Self {
        CompositeSettings {
            sun_direction_world,
            exposure: 1.0,
            surface: SurfaceMode::LitColor,
            sun_disc: true,
            solar_scale: 1.0,
            sun_angular_radius_rad: None,
        }
    }

    /// The unit direction toward the sun in the planet frame (validated
    /// finite and non-zero; any length, even 1e200, is fine).
    pub fn sun_in_planet(&self, planet: &PlanetFrame) -> DVec3 {
        let world = unit_direction(self.sun_direction_world).unwrap_or(DVec3::Z);
        planet.direction_to_planet(world).normalize()
    }

    /// cos of the disc's angular radius and the factor on the atmosphere's
    /// disc radiance (0 without a disc). The radiance of the disc does not
    /// depend on distance: E scales as α², so the factor is
    /// solar_scale · (α_atmosphere / α)².
    pub fn sun_disc(&self, atmosphere_sun_radius_rad: f64) -> (f64, f64) {
        let alpha = self
            .sun_angular_radius_rad
            .unwrap_or(atmosphere_sun_radius_rad);
        let scale = if self.sun_disc {
            self.solar_scale * (atmosphere_sun_radius_rad / alpha).powi(2)
        } else {
            0.0
        };
        (alpha.cos(), scale)
    }
}

/// Checks the planet frame and the settings (shared with the GPU pass);
/// `missing_normals`: the albedo mode was asked for without normals.
pub fn validate_frame(
    planet: &PlanetFrame,
    settings: &CompositeSettings,
    missing_normals: bool,
) -> Result<()> {
    if missing_normals {
        return Err(Error::input(
            "normals",
            "the albedo surface mode needs normals",
        ));
    }
    if unit_direction(settings.sun_direction_world).is_none() {
        return Err(Error::input(
            "sun direction",
            "must be a finite, non-zero vector",
        ));
    }
    if !(settings.exposure.is_finite() && settings.exposure >= 0.0) {
        return Err(Error::input("exposure", "must be finite and ≥ 0"));
    }
    if !(settings.solar_scale.is_finite() && settings.solar_scale >= 0.0) {
        return Err(Error::input("solar scale", "must be finite and ≥ 0"));
    }
    if let Some(a) = settings.sun_angular_radius_rad {
        if !(a.is_finite() && a > 0.0 && a < 0.5) {
            return Err(Error::input(
                "sun angular radius",
                format!("{a} rad is not in (0, 0.5)"),
            ));
        }
    }
    if !(planet.metres_per_unit.is_finite() && planet.metres_per_unit > 0.0) {
        return Err(Error::input(
            "planet length unit",
            "metres per unit must be finite and > 0",
        ));
    }
    if !(planet.center.is_finite() && planet.orientation.is_finite()) {
        return Err(Error::input(
            "planet frame",
            "centre and orientation must be finite",
        ));
    }
    if planet.orientation.length() == 0.0 {
        return Err(Error::input(
            "planet frame",
            "the orientation quaternion must be non-zero",
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_direction_takes_any_finite_length() {
        assert_eq!(unit_direction(DVec3::new(1e200, 0.0, 0.0)), Some(DVec3::X));
        let tiny = unit_direction(DVec3::new(3e-300, 4e-300, 0.0)).unwrap();
        assert!((tiny - DVec3::new(0.6, 0.8, 0.0)).length() < 1e-15);
        assert_eq!(unit_direction(DVec3::ZERO), None);
        assert_eq!(unit_direction(DVec3::new(f64::NAN, 0.0, 1.0)), None);
        assert_eq!(unit_direction(DVec3::new(f64::INFINITY, 0.0, 1.0)), None);
    }

    #[test]
    fn validate_frame_names_the_bad_setting() {
        let planet = PlanetFrame {
            center: DVec3::ZERO,
            orientation: glam::DQuat::IDENTITY,
            metres_per_unit: 1.0,
        };
        let good = CompositeSettings::new(DVec3::new(0.0, 1.0, 1.0));
        assert_eq!(validate_frame(&planet, &good, false), Ok(()));
        let cases = [
            (
                CompositeSettings {
                    exposure: f64::NAN,
                    ..good
                },
                "exposure",
            ),
            (CompositeSettings::new(DVec3::ZERO), "sun direction"),
            (
                CompositeSettings {
                    sun_angular_radius_rad: Some(0.7),
                    ..good
                },
                "sun angular radius",
            ),
        ];
        for (settings, what) in cases {
            let e = validate_frame(&planet, &settings, false).unwrap_err();
            assert!(e.to_string().starts_with(what), "{e}");
        }
        let e = validate_frame(&planet, &good, true).unwrap_err();
        assert!(e.to_string().starts_with("normals"), "{e}");
    }
}
