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

/// A user's maps for the terrain (paths as given in the file, relative to
/// it; see [`crate::maps`]).
#[derive(Debug, Clone, PartialEq)]
pub struct TerrainMaps {
    pub elevation: std::path::PathBuf,
    pub metres_per_unit: f64,
    pub offset_m: f64,
    pub colour: Option<std::path::PathBuf>,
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
    /// Where the atmosphere's tables start, m above the datum (see
    /// [`Scene::ground_elevation_m`]); None: found from the terrain.
    pub ground_elevation_m: Option<f64>,
    pub terrain: String,
    pub seed: u64,
    pub maps: Option<TerrainMaps>,
    pub camera: SceneCamera,
    pub sun: SunSpec,
    pub exposure: f64,
    pub tone_mapper: String,
    /// Albedo + normals + the sun's visibility for the pass to light with
    /// sun and sky (the default), or the lit colour (the paper's mode:
    /// direct sun only, no skylight on the ground).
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
    ground_elevation_m: Option<f64>,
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
    elevation_map: Option<String>,
    metres_per_unit: Option<f64>,
    offset_m: Option<f64>,
    colour_map: Option<String>,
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

/// Highest camera (m above the terrain) whose view is local: its tables
/// start at the site's lowest terrain, not at the datum.
pub const LOCAL_VIEW_ALTITUDE_M: f64 = 20_000.0;

/// How far around a local camera the lowest terrain is looked for, m.
pub const LOCAL_VIEW_RADIUS_M: f64 = 15_000.0;

/// Largest image side accepted.
pub const MAX_SIDE: usize = 65536;

/// The most relief a 16-bit elevation map's full range may span, metres
/// (Olympus Mons to Hellas is 30 km; a map uses part of its range): its
/// heights then stay far from the planet's centre and finite in f32.
pub const MAX_MAP_RELIEF_M: f64 = 1_000_000.0;

/// The farthest an elevation map's offset may move its heights, metres.
pub const MAX_MAP_OFFSET_M: f64 = 100_000.0;

/// Highest camera accepted, metres above the datum or the terrain (a
/// million kilometres; past it the camera's f64 matrices lose the planet).
pub const MAX_CAMERA_ALTITUDE_M: f64 = 1.0e9;

/// The checks that a key of the scene and its `[sequence]` end value share,
/// so a sequence can reach no value the scene itself could not have.
struct Ranges<'a> {
    source_name: &'a str,
}

impl Ranges<'_> {
    fn bad(&self, key: &str, reason: String) -> SceneError {
        SceneError::Invalid {
            source_name: self.source_name.to_string(),
            key: key.to_string(),
            reason,
        }
    }

    fn finite(&self, key: &str, v: f64) -> Result<f64, SceneError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.bad(key, format!("must be finite, got {v}")))
        }
    }

    /// A finite value in [−limit, limit] (latitudes, pitches, elevations).
    fn within(&self, key: &str, v: f64, limit: f64) -> Result<f64, SceneError> {
        let v = self.finite(key, v)?;
        if v.abs() > limit {
            return Err(self.bad(key, format!("{v} is outside [−{limit}, {limit}]")));
        }
        Ok(v)
    }

    fn altitude(&self, key: &str, v: f64, reference: AltitudeReference) -> Result<f64, SceneError> {
        let v = self.finite(key, v)?;
        if reference == AltitudeReference::Terrain && v <= 0.0 {
            return Err(self.bad(
                key,
                format!("{v} m puts the camera in the terrain (must be > 0 above it)"),
            ));
        }
        if v.abs() > MAX_CAMERA_ALTITUDE_M {
            return Err(self.bad(
                key,
                format!("{v:e} m is beyond ±{MAX_CAMERA_ALTITUDE_M:e} m"),
            ));
        }
        Ok(v)
    }

    fn optional(
        &self,
        key: &str,
        v: Option<f64>,
        check: impl Fn(&str, f64) -> Result<f64, SceneError>,
    ) -> Result<Option<f64>, SceneError> {
        v.map(|v| check(key, v)).transpose()
    }
}

/// The built-in scenes (name, TOML).
pub const BUILTIN: [(&str, &str); 12] = [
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
    (
        "mars-mount-sharp",
        include_str!("../../../scenes/mars-mount-sharp.toml"),
    ),
    (
        "mars-pathfinder-sol24",
        include_str!("../../../scenes/mars-pathfinder-sol24.toml"),
    ),
    (
        "mars-dayside-orbit",
        include_str!("../../../scenes/mars-dayside-orbit.toml"),
    ),
];

pub const BUILTIN_NAMES: [&str; 12] = [
    "mars-noon",
    "mars-sunset",
    "mars-orbit",
    "earth-noon",
    "earth-sunset",
    "earth-orbit",
    "mars-sunset-gale-sol956",
    "mars-noon-jezero",
    "mars-dust-storm",
    "mars-mount-sharp",
    "mars-pathfinder-sol24",
    "mars-dayside-orbit",
];

impl Scene {
    /// The scene's terrain on a planet of `radius_m` (the preset, with the
    /// user's maps if any), generic craters around `center`.
    pub fn terrain(
        &self,
        radius_m: f64,
        center: glam::DVec3,
    ) -> Result<crate::terrain::ProceduralTerrain, crate::maps::MapError> {
        let mut t = crate::presets::terrain(&self.terrain, radius_m, self.seed, center)
            .expect("validated terrain preset");
        if let Some(m) = &self.maps {
            t.elevation = Some(crate::maps::shared_elevation(
                &m.elevation,
                m.metres_per_unit,
                m.offset_m,
            )?);
            // The map carries the relief: no made-up craters, mounds or
            // regional height.
            t.craters.clear();
            t.crater_field = None;
            t.rocks = None;
            t.mounds.clear();
            t.base_elevation_m = 0.0;
            if let Some(c) = &m.colour {
                t.colour = Some(crate::maps::shared_colour(c)?);
            }
        }
        Ok(t)
    }

    /// The altitude above the datum (m) where the scene's atmosphere tables
    /// start, so that the air column above the site is the real one: the
    /// file's `ground_elevation_m`, else, for a camera within
    /// [`LOCAL_VIEW_ALTITUDE_M`] of the ground, the lowest terrain within
    /// [`LOCAL_VIEW_RADIUS_M`] of it (10 m steps, so nearby cameras share
    /// tables), else 0: a view from orbit sees the whole planet, whose
    /// mean is the datum. Terrain lower than this is lit as if at it.
    pub fn ground_elevation_m(&self, terrain: &crate::terrain::ProceduralTerrain) -> f64 {
        if let Some(h) = self.ground_elevation_m {
            return h;
        }
        let site = crate::terrain::direction(self.camera.latitude_deg, self.camera.longitude_deg);
        let ground = terrain.height(site, 50.0);
        let above = match self.camera.altitude_reference {
            AltitudeReference::Terrain => self.camera.altitude_m,
            AltitudeReference::Datum => self.camera.altitude_m - ground,
        };
        if above > LOCAL_VIEW_ALTITUDE_M {
            return 0.0;
        }
        // Rings around the site, on the tangent plane.
        let east = glam::DVec3::Z
            .cross(site)
            .try_normalize()
            .unwrap_or(glam::DVec3::X);
        let north = site.cross(east);
        let mut lowest = ground;
        for ring in 1..=6 {
            let d = LOCAL_VIEW_RADIUS_M * ring as f64 / 6.0 / terrain.radius_m;
            for k in 0..24 {
                let a = std::f64::consts::TAU * k as f64 / 24.0;
                let dir = (site + (east * a.cos() + north * a.sin()) * d).normalize();
                lowest = lowest.min(terrain.height(dir, 50.0));
            }
        }
        (lowest / 10.0).floor() * 10.0
    }

    /// The files this scene reads besides itself (after
    /// [`Scene::resolve_paths`]): the atmosphere file unless it is one of
    /// `atmosphere_presets`, and the maps; each with the key that names it.
    pub fn input_files(
        &self,
        atmosphere_presets: &[&str],
    ) -> Vec<(&'static str, std::path::PathBuf)> {
        let mut files = Vec::new();
        if !atmosphere_presets.contains(&self.atmosphere.as_str()) {
            files.push(("the scene's atmosphere", self.atmosphere.clone().into()));
        }
        if let Some(m) = &self.maps {
            files.push(("the scene's terrain.elevation_map", m.elevation.clone()));
            if let Some(c) = &m.colour {
                files.push(("the scene's terrain.colour_map", c.clone()));
            }
        }
        files
    }

    /// Resolves the relative paths of the atmosphere file and the maps
    /// against `dir` (the scene file's folder), as the format documents;
    /// `atmosphere_presets` are names, not paths.
    pub fn resolve_paths(&mut self, dir: &std::path::Path, atmosphere_presets: &[&str]) {
        let is_preset = atmosphere_presets.contains(&self.atmosphere.as_str());
        let atmosphere = std::path::Path::new(&self.atmosphere);
        if !is_preset && atmosphere.is_relative() {
            self.atmosphere = dir.join(atmosphere).to_string_lossy().into_owned();
        }
        if let Some(m) = &mut self.maps {
            if m.elevation.is_relative() {
                m.elevation = dir.join(&m.elevation);
            }
            if let Some(c) = &mut m.colour {
                if c.is_relative() {
                    *c = dir.join(&*c);
                }
            }
        }
    }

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
        let ranges = Ranges { source_name };
        let finite = |key: &str, v: f64| ranges.finite(key, v);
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
        if let Some(h) = f.ground_elevation_m {
            if !(h.is_finite() && h.abs() <= 30_000.0) {
                return Err(bad(
                    "ground_elevation_m",
                    format!("must be finite and within ±30000 m of the datum, got {h}"),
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
        let t = &f.terrain;
        let maps = match &t.elevation_map {
            None => {
                if t.colour_map.is_some() || t.metres_per_unit.is_some() || t.offset_m.is_some() {
                    return Err(bad(
                        "terrain.elevation_map",
                        "colour_map, metres_per_unit and offset_m need an elevation_map".into(),
                    ));
                }
                None
            }
            Some(e) => {
                let mpu = t.metres_per_unit.unwrap_or(1.0);
                // A 16-bit map's heights reach 65535 × metres_per_unit:
                // beyond any relief, the terrain's heights overflow f32.
                let max_mpu = MAX_MAP_RELIEF_M / 65535.0;
                if !(mpu.is_finite() && mpu > 0.0 && mpu <= max_mpu) {
                    return Err(bad(
                        "terrain.metres_per_unit",
                        format!("must be in (0, {max_mpu:.2}] (65535 units ≤ {MAX_MAP_RELIEF_M} m of relief), got {mpu}"),
                    ));
                }
                let offset_m = finite("terrain.offset_m", t.offset_m.unwrap_or(0.0))?;
                if offset_m.abs() > MAX_MAP_OFFSET_M {
                    return Err(bad(
                        "terrain.offset_m",
                        format!("must lie within ±{MAX_MAP_OFFSET_M} m, got {offset_m}"),
                    ));
                }
                Some(TerrainMaps {
                    elevation: e.into(),
                    metres_per_unit: mpu,
                    offset_m,
                    colour: t.colour_map.as_ref().map(Into::into),
                })
            }
        };
        let c = &f.camera;
        let lat = ranges.within("camera.latitude_deg", c.latitude_deg, 90.0)?;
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
        let altitude = ranges.altitude("camera.altitude_m", c.altitude_m, reference)?;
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
            pitch_deg: ranges.within("camera.pitch_deg", c.pitch_deg, 90.0)?,
            roll_deg: finite("camera.roll_deg", c.roll_deg.unwrap_or(0.0))?,
            vertical_fov_deg: fov,
            width: c.width,
            height: c.height,
        };
        let s = &f.sun;
        let sun = match (s.azimuth_deg, s.elevation_deg, &s.utc, &s.site) {
            (Some(a), Some(e), None, None) => {
                let e = ranges.within("sun.elevation_deg", e, 90.0)?;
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
        if aresky_frame::tonemap::ToneMapper::parse(&tone_mapper).is_none() {
            return Err(bad(
                "render.tone_mapper",
                format!(
                    "unknown `{tone_mapper}`; known: {}",
                    aresky_frame::tonemap::ToneMapper::NAMES.join(", ")
                ),
            ));
        }
        let albedo_mode = match r.and_then(|r| r.surface.as_deref()) {
            Some("lit") => false,
            None | Some("albedo") => true,
            Some(o) => {
                return Err(bad(
                    "render.surface",
                    format!("expected \"albedo\" or \"lit\", got \"{o}\""),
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
                // Each end value is checked as the key it ends.
                let dated = matches!(sun, SunSpec::Dated { .. });
                for (key, given, fits) in [
                    ("sequence.utc_end", q.utc_end.is_some(), dated),
                    (
                        "sequence.sun_azimuth_end_deg",
                        q.sun_azimuth_end_deg.is_some(),
                        !dated,
                    ),
                    (
                        "sequence.sun_elevation_end_deg",
                        q.sun_elevation_end_deg.is_some(),
                        !dated,
                    ),
                ] {
                    if given && !fits {
                        let sun_kind = if dated { "a dated" } else { "a local" };
                        return Err(bad(
                            key,
                            format!("does not apply to {sun_kind} sun (sun.utc/site vs azimuth/elevation)"),
                        ));
                    }
                }
                let within90 = |key: &str, v: f64| ranges.within(key, v, 90.0);
                let altitude = |key: &str, v: f64| ranges.altitude(key, v, reference);
                Some(Sequence {
                    sun_azimuth_end_deg: ranges.optional(
                        "sequence.sun_azimuth_end_deg",
                        q.sun_azimuth_end_deg,
                        finite,
                    )?,
                    sun_elevation_end_deg: ranges.optional(
                        "sequence.sun_elevation_end_deg",
                        q.sun_elevation_end_deg,
                        within90,
                    )?,
                    utc_end: q.utc_end.clone(),
                    camera_altitude_end_m: ranges.optional(
                        "sequence.camera_altitude_end_m",
                        q.camera_altitude_end_m,
                        altitude,
                    )?,
                    camera_heading_end_deg: ranges.optional(
                        "sequence.camera_heading_end_deg",
                        q.camera_heading_end_deg,
                        finite,
                    )?,
                    camera_pitch_end_deg: ranges.optional(
                        "sequence.camera_pitch_end_deg",
                        q.camera_pitch_end_deg,
                        within90,
                    )?,
                    camera_latitude_end_deg: ranges.optional(
                        "sequence.camera_latitude_end_deg",
                        q.camera_latitude_end_deg,
                        within90,
                    )?,
                    camera_longitude_end_deg: ranges.optional(
                        "sequence.camera_longitude_end_deg",
                        q.camera_longitude_end_deg,
                        finite,
                    )?,
                })
            }
        };
        Ok(Scene {
            name: f.name.unwrap_or_else(|| source_name.to_string()),
            description: f.description.unwrap_or_default(),
            atmosphere: f.atmosphere,
            orders,
            dust_optical_depth: f.dust_optical_depth,
            ground_elevation_m: f.ground_elevation_m,
            terrain: f.terrain.preset,
            seed: f.terrain.seed.unwrap_or(7),
            maps,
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
