//! Scene files (TOML): atmosphere, terrain, camera, sun, rendering and an
//! optional sequence. Built-in scenes are the files in `scenes/`, embedded.
//! Every error names the key and the reason.

use crate::camera::{AltitudeReference, SceneCamera};
use serde::Deserialize;

/// How the sun is placed.
#[derive(Debug, Clone, PartialEq)]
pub enum SunSpec {
    /// In the camera's local frame: degrees clockwise from north, degrees
    /// above the horizon.
    Local {
        azimuth_deg: f64,
        elevation_deg: f64,
    },
    /// From a UTC time and a site (a named Mars site or "LAT,LON"); the
    /// body is Mars unless `earth`.
    Dated {
        utc: String,
        site: String,
        earth: bool,
    },
}

/// Number of scattering orders.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Orders {
    Fixed(usize),
    /// Until converged (see `PrecomputeSettings::converged_orders`).
    Auto,
}

/// What changes over a sequence (`aresky render --frames N`), from the
/// scene's values (frame 0) to these (the last frame), linearly.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Sequence {
    pub sun_azimuth_end_deg: Option<f64>,
    pub sun_elevation_end_deg: Option<f64>,
    /// For dated suns: the UTC time of the last frame.
    pub utc_end: Option<String>,
    pub camera_altitude_end_m: Option<f64>,
    pub camera_heading_end_deg: Option<f64>,
    pub camera_pitch_end_deg: Option<f64>,
    pub camera_latitude_end_deg: Option<f64>,
    pub camera_longitude_end_deg: Option<f64>,
}

/// A validated scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub name: String,
    pub description: String,
    /// A preset name or an atmosphere file path.
    pub atmosphere: String,
    pub orders: Orders,
    /// Overrides the atmosphere's dust optical depth (at its reference
    /// wavelength), if set.
    pub dust_optical_depth: Option<f64>,
    pub terrain: String,
    pub seed: u64,
    pub camera: SceneCamera,
    pub sun: SunSpec,
    pub exposure: f64,
    pub tone_mapper: String,
    /// Lit colour (the paper's mode) or albedo + normals.
    pub albedo_mode: bool,
    pub sun_disc: bool,
    pub sequence: Option<Sequence>,
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SceneError {
    #[error("{source_name}: {reason}")]
    Parse { source_name: String, reason: String },
    #[error("{source_name}: {key}: {reason}")]
    Invalid {
        source_name: String,
        key: String,
        reason: String,
    },
    #[error("unknown scene `{0}`; built-in scenes: {list}", list = BUILTIN_NAMES.join(", "))]
    Unknown(String),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    name: Option<String>,
    description: Option<String>,
    atmosphere: String,
    orders: Option<toml::Value>,
    dust_optical_depth: Option<f64>,
    terrain: TerrainFile,
    camera: CameraFile,
    sun: SunFile,
    render: Option<RenderFile>,
    sequence: Option<SequenceFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TerrainFile {
    preset: String,
    seed: Option<u64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraFile {
    latitude_deg: f64,
    longitude_deg: f64,
    altitude_m: f64,
    altitude_reference: Option<String>,
    heading_deg: f64,
    pitch_deg: f64,
    roll_deg: Option<f64>,
    vertical_fov_deg: f64,
    width: usize,
    height: usize,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SunFile {
    azimuth_deg: Option<f64>,
    elevation_deg: Option<f64>,
    utc: Option<String>,
    site: Option<String>,
    body: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RenderFile {
    exposure: Option<f64>,
    tone_mapper: Option<String>,
    surface: Option<String>,
    sun_disc: Option<bool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SequenceFile {
    sun_azimuth_end_deg: Option<f64>,
    sun_elevation_end_deg: Option<f64>,
    utc_end: Option<String>,
    camera_altitude_end_m: Option<f64>,
    camera_heading_end_deg: Option<f64>,
    camera_pitch_end_deg: Option<f64>,
    camera_latitude_end_deg: Option<f64>,
    camera_longitude_end_deg: Option<f64>,
}

/// Largest image side accepted.
pub const MAX_SIDE: usize = 65536;

/// The built-in scenes (name, TOML).
pub const BUILTIN: [(&str, &str); 9] = [
    ("mars-noon", include_str!("../../../scenes/mars-noon.toml")),
    (
        "mars-sunset",
        include_str!("../../../scenes/mars-sunset.toml"),
    ),
    (
        "mars-orbit",
        include_str!("../../../scenes/mars-orbit.toml"),
    ),
    (
        "earth-noon",
        include_str!("../../../scenes/earth-noon.toml"),
    ),
    (
        "earth-sunset",
        include_str!("../../../scenes/earth-sunset.toml"),
    ),
    (
        "earth-orbit",
        include_str!("../../../scenes/earth-orbit.toml"),
    ),
    (
        "mars-sunset-gale-sol956",
        include_str!("../../../scenes/mars-sunset-gale-sol956.toml"),
    ),
    (
        "mars-noon-jezero",
        include_str!("../../../scenes/mars-noon-jezero.toml"),
    ),
    (
        "mars-dust-storm",
        include_str!("../../../scenes/mars-dust-storm.toml"),
    ),
];

pub const BUILTIN_NAMES: [&str; 9] = [
    "mars-noon",
    "mars-sunset",
    "mars-orbit",
    "earth-noon",
    "earth-sunset",
    "earth-orbit",
    "mars-sunset-gale-sol956",
    "mars-noon-jezero",
    "mars-dust-storm",
];

impl Scene {
    /// A built-in scene by name.
    pub fn builtin(name: &str) -> Result<Scene, SceneError> {
        let (_, text) = BUILTIN
            .iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| SceneError::Unknown(name.to_string()))?;
        Scene::parse(text, name)
    }

    /// Parses and validates a scene; `source_name` names it in errors.
    pub fn parse(text: &str, source_name: &str) -> Result<Scene, SceneError> {
        let f: SceneFile = toml::from_str(text).map_err(|e| SceneError::Parse {
            source_name: source_name.to_string(),
            reason: e.to_string().trim().replace('\n', " "),
        })?;
        let bad = |key: &str, reason: String| SceneError::Invalid {
            source_name: source_name.to_string(),
            key: key.to_string(),
            reason,
        };
        let finite = |key: &str, v: f64| {
            if v.is_finite() {
                Ok(v)
            } else {
                Err(bad(key, format!("must be finite, got {v}")))
            }
        };
        let orders = match &f.orders {
            None => Orders::Auto,
            Some(toml::Value::String(s)) if s == "auto" => Orders::Auto,
            Some(toml::Value::Integer(n)) if (1..=100).contains(n) => Orders::Fixed(*n as usize),
            Some(v) => {
                return Err(bad(
                    "orders",
                    format!("expected 1–100 or \"auto\", got {v}"),
                ))
            }
        };
        if let Some(t) = f.dust_optical_depth {
            if !(t.is_finite() && t >= 0.0) {
                return Err(bad(
                    "dust_optical_depth",
                    format!("must be finite and ≥ 0, got {t}"),
                ));
            }
        }
        if !crate::presets::TERRAINS.contains(&f.terrain.preset.as_str()) {
            return Err(bad(
                "terrain.preset",
                format!(
                    "unknown terrain `{}`; known: {}",
                    f.terrain.preset,
                    crate::presets::TERRAINS.join(", ")
                ),
            ));
        }
        let c = &f.camera;
        let lat = finite("camera.latitude_deg", c.latitude_deg)?;
        if lat.abs() > 90.0 {
            return Err(bad(
                "camera.latitude_deg",
                format!("{lat} is outside [−90, 90]"),
            ));
        }
        let reference = match c.altitude_reference.as_deref() {
            None | Some("terrain") => AltitudeReference::Terrain,
            Some("datum") => AltitudeReference::Datum,
            Some(o) => {
                return Err(bad(
                    "camera.altitude_reference",
                    format!("expected \"terrain\" or \"datum\", got \"{o}\""),
                ))
            }
        };
        let altitude = finite("camera.altitude_m", c.altitude_m)?;
        if reference == AltitudeReference::Terrain && altitude <= 0.0 {
            return Err(bad(
                "camera.altitude_m",
                format!("{altitude} m puts the camera in the terrain (must be > 0 above it)"),
            ));
        }
        let fov = finite("camera.vertical_fov_deg", c.vertical_fov_deg)?;
        if !(fov > 0.1 && fov < 170.0) {
            return Err(bad(
                "camera.vertical_fov_deg",
                format!("{fov} is not in (0.1, 170)"),
            ));
        }
        for (key, v) in [("camera.width", c.width), ("camera.height", c.height)] {
            if v == 0 || v > MAX_SIDE {
                return Err(bad(key, format!("{v} is not in [1, {MAX_SIDE}]")));
            }
        }
        let camera = SceneCamera {
            latitude_deg: lat,
            longitude_deg: finite("camera.longitude_deg", c.longitude_deg)?,
            altitude_m: altitude,
            altitude_reference: reference,
            heading_deg: finite("camera.heading_deg", c.heading_deg)?,
            pitch_deg: finite("camera.pitch_deg", c.pitch_deg)?,
            roll_deg: finite("camera.roll_deg", c.roll_deg.unwrap_or(0.0))?,
            vertical_fov_deg: fov,
            width: c.width,
            height: c.height,
        };
        if camera.pitch_deg.abs() > 90.0 {
            return Err(bad(
                "camera.pitch_deg",
                format!("{} is outside [−90, 90]", camera.pitch_deg),
            ));
        }
        let s = &f.sun;
        let sun = match (s.azimuth_deg, s.elevation_deg, &s.utc, &s.site) {
            (Some(a), Some(e), None, None) => {
                let e = finite("sun.elevation_deg", e)?;
                if e.abs() > 90.0 {
                    return Err(bad(
                        "sun.elevation_deg",
                        format!("{e} is outside [−90, 90]"),
                    ));
                }
                SunSpec::Local {
                    azimuth_deg: finite("sun.azimuth_deg", a)?,
                    elevation_deg: e,
                }
            }
            (None, None, Some(utc), Some(site)) => {
                aresky_ephemeris::UtcTime::parse(utc).map_err(|e| bad("sun.utc", e.to_string()))?;
                aresky_ephemeris::sites::parse_site(site)
                    .map_err(|e| bad("sun.site", e.to_string()))?;
                let earth = match s.body.as_deref() {
                    None | Some("mars") => false,
                    Some("earth") => true,
                    Some(o) => {
                        return Err(bad(
                            "sun.body",
                            format!("expected \"mars\" or \"earth\", got \"{o}\""),
                        ))
                    }
                };
                SunSpec::Dated {
                    utc: utc.clone(),
                    site: site.clone(),
                    earth,
                }
            }
            _ => {
                return Err(bad(
                    "sun",
                    "give either azimuth_deg and elevation_deg, or utc and site".into(),
                ))
            }
        };
        let r = f.render.as_ref();
        let exposure = r.and_then(|r| r.exposure).unwrap_or(10.0);
        if !(exposure.is_finite() && exposure > 0.0) {
            return Err(bad(
                "render.exposure",
                format!("must be finite and > 0, got {exposure}"),
            ));
        }
        let tone_mapper = r
            .and_then(|r| r.tone_mapper.clone())
            .unwrap_or_else(|| "exponential".into());
        if aresky_composite::tonemap::ToneMapper::parse(&tone_mapper).is_none() {
            return Err(bad(
                "render.tone_mapper",
                format!(
                    "unknown `{tone_mapper}`; known: {}",
                    aresky_composite::tonemap::ToneMapper::NAMES.join(", ")
                ),
            ));
        }
        let albedo_mode = match r.and_then(|r| r.surface.as_deref()) {
            None | Some("lit") => false,
            Some("albedo") => true,
            Some(o) => {
                return Err(bad(
                    "render.surface",
                    format!("expected \"lit\" or \"albedo\", got \"{o}\""),
                ))
            }
        };
        let sequence = match &f.sequence {
            None => None,
            Some(q) => {
                if let Some(u) = &q.utc_end {
                    aresky_ephemeris::UtcTime::parse(u)
                        .map_err(|e| bad("sequence.utc_end", e.to_string()))?;
                }
                Some(Sequence {
                    sun_azimuth_end_deg: q.sun_azimuth_end_deg,
                    sun_elevation_end_deg: q.sun_elevation_end_deg,
                    utc_end: q.utc_end.clone(),
                    camera_altitude_end_m: q.camera_altitude_end_m,
                    camera_heading_end_deg: q.camera_heading_end_deg,
                    camera_pitch_end_deg: q.camera_pitch_end_deg,
                    camera_latitude_end_deg: q.camera_latitude_end_deg,
                    camera_longitude_end_deg: q.camera_longitude_end_deg,
                })
            }
        };
        Ok(Scene {
            name: f.name.unwrap_or_else(|| source_name.to_string()),
            description: f.description.unwrap_or_default(),
            atmosphere: f.atmosphere,
            orders,
            dust_optical_depth: f.dust_optical_depth,
            terrain: f.terrain.preset,
            seed: f.terrain.seed.unwrap_or(7),
            camera,
            sun,
            exposure,
            tone_mapper,
            albedo_mode,
            sun_disc: r.and_then(|r| r.sun_disc).unwrap_or(true),
            sequence,
        })
    }
}
