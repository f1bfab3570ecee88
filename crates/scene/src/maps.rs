//! User maps: an equirectangular elevation map (16-bit greyscale PNG) and
//! an optional colour map (8-bit sRGB PNG) that replace the procedural
//! relief and palette. Column 0 is longitude −180°, the last column +180°;
//! row 0 is latitude +90°, the last row −90° (the common planetary
//! convention, e.g. MOLA MEGDR mosaics resampled to PNG).

use glam::DVec3;
use std::path::Path;
use std::sync::{Arc, Mutex};

#[derive(Debug, thiserror::Error, PartialEq)]
#[error("{path}: {reason}")]
pub struct MapError {
    pub path: String,
    pub reason: String,
}

/// A regular latitude–longitude grid of values.
#[derive(Debug, Clone, PartialEq)]
pub struct LatLonGrid<T> {
    pub width: usize,
    pub height: usize,
    pub data: Vec<T>,
}

impl<T: Copy> LatLonGrid<T> {
    /// Bilinear sample at unit direction `dir` (planet frame).
    pub fn sample(&self, dir: DVec3, lerp: impl Fn(T, T, f64) -> T) -> T {
        let lat = dir.z.clamp(-1.0, 1.0).asin().to_degrees();
        let lon = dir.y.atan2(dir.x).to_degrees();
        let fx =
            ((lon + 180.0) / 360.0 * (self.width - 1) as f64).clamp(0.0, (self.width - 1) as f64);
        let fy =
            ((90.0 - lat) / 180.0 * (self.height - 1) as f64).clamp(0.0, (self.height - 1) as f64);
        let i = (fx.floor() as usize).min(self.width.saturating_sub(2));
        let j = (fy.floor() as usize).min(self.height.saturating_sub(2));
        let (u, v) = (fx - i as f64, fy - j as f64);
        let at = |a: usize, b: usize| {
            self.data[b.min(self.height - 1) * self.width + a.min(self.width - 1)]
        };
        let top = lerp(at(i, j), at(i + 1, j), u);
        let bottom = lerp(at(i, j + 1), at(i + 1, j + 1), u);
        lerp(top, bottom, v)
    }

    /// Angular size of a cell, radians.
    pub fn cell_rad(&self) -> f64 {
        (2.0 * std::f64::consts::PI / (self.width - 1).max(1) as f64)
            .max(std::f64::consts::PI / (self.height - 1).max(1) as f64)
    }
}

/// An elevation map (metres above the datum) and the range of its values,
/// found once when it is loaded: the terrain's height bounds need it for
/// every shaded pixel.
#[derive(Debug, Clone, PartialEq)]
pub struct ElevationMap {
    pub grid: LatLonGrid<f32>,
    /// Lowest and highest value, m.
    pub range_m: (f64, f64),
}

impl ElevationMap {
    pub fn new(grid: LatLonGrid<f32>) -> Self {
        let range_m = grid
            .data
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v as f64), b.max(v as f64))
            });
        ElevationMap { grid, range_m }
    }
}

fn err(path: &Path, reason: impl Into<String>) -> MapError {
    MapError {
        path: path.display().to_string(),
        reason: reason.into(),
    }
}

/// Heights (m) from a 16-bit greyscale PNG: value × `metres_per_unit` +
/// `offset_m`.
pub fn load_elevation(
    path: &Path,
    metres_per_unit: f64,
    offset_m: f64,
) -> Result<ElevationMap, MapError> {
    if !(metres_per_unit.is_finite() && metres_per_unit > 0.0) {
        return Err(err(
            path,
            format!("metres_per_unit must be finite and > 0, got {metres_per_unit}"),
        ));
    }
    let img =
        image::open(path).map_err(|e| err(path, format!("cannot read the elevation map: {e}")))?;
    let grey = match img {
        image::DynamicImage::ImageLuma16(g) => g,
        other => {
            return Err(err(
                path,
                format!(
                    "the elevation map must be a 16-bit greyscale PNG, got {:?}",
                    other.color()
                ),
            ))
        }
    };
    let (w, h) = (grey.width() as usize, grey.height() as usize);
    if w < 2 || h < 2 {
        return Err(err(path, format!("{w}×{h} is too small (at least 2×2)")));
    }
    Ok(ElevationMap::new(LatLonGrid {
        width: w,
        height: h,
        data: grey
            .pixels()
            .map(|p| (p[0] as f64 * metres_per_unit + offset_m) as f32)
            .collect(),
    }))
}

/// Linear albedo from an 8-bit sRGB PNG.
pub fn load_colour(path: &Path) -> Result<LatLonGrid<[f32; 3]>, MapError> {
    let img =
        image::open(path).map_err(|e| err(path, format!("cannot read the colour map: {e}")))?;
    let rgb = img.to_rgb8();
    let (w, h) = (rgb.width() as usize, rgb.height() as usize);
    if w < 2 || h < 2 {
        return Err(err(path, format!("{w}×{h} is too small (at least 2×2)")));
    }
    let decode = |v: u8| {
        let c = v as f32 / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    Ok(LatLonGrid {
        width: w,
        height: h,
        data: rgb
            .pixels()
            .map(|p| [decode(p[0]), decode(p[1]), decode(p[2])])
            .collect(),
    })
}

/// A map file as read: its path, size and modification time (a file
/// rewritten since is read again).
type FileStamp = (std::path::PathBuf, u64, Option<std::time::SystemTime>);

fn stamp(path: &Path) -> FileStamp {
    let meta = std::fs::metadata(path).ok();
    (
        path.to_path_buf(),
        meta.as_ref().map_or(0, |m| m.len()),
        meta.and_then(|m| m.modified().ok()),
    )
}

/// [`load_elevation`] and [`load_colour`] remembered for the process: a
/// render reads the scene's terrain once to find the site's ground and
/// again for the frame; a large map is decoded once. The last few maps
/// are kept.
pub fn shared_elevation(
    path: &Path,
    metres_per_unit: f64,
    offset_m: f64,
) -> Result<Arc<ElevationMap>, MapError> {
    type Key = (FileStamp, u64, u64);
    static KEPT: Mutex<Vec<(Key, Arc<ElevationMap>)>> = Mutex::new(Vec::new());
    let key = (stamp(path), metres_per_unit.to_bits(), offset_m.to_bits());
    remembered(&KEPT, key, || {
        load_elevation(path, metres_per_unit, offset_m)
    })
}

/// See [`shared_elevation`].
pub fn shared_colour(path: &Path) -> Result<Arc<LatLonGrid<[f32; 3]>>, MapError> {
    type Colour = LatLonGrid<[f32; 3]>;
    static KEPT: Mutex<Vec<(FileStamp, Arc<Colour>)>> = Mutex::new(Vec::new());
    remembered(&KEPT, stamp(path), || load_colour(path))
}

/// The value for `key` from `kept`, else `load`ed and kept (the last 4).
fn remembered<K: PartialEq, V>(
    kept: &Mutex<Vec<(K, Arc<V>)>>,
    key: K,
    load: impl FnOnce() -> Result<V, MapError>,
) -> Result<Arc<V>, MapError> {
    let mut kept = kept.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, v)) = kept.iter().find(|(k, _)| *k == key) {
        return Ok(v.clone());
    }
    let v = Arc::new(load()?);
    if kept.len() >= 4 {
        kept.remove(0);
    }
    kept.push((key, v.clone()));
    Ok(v)
}
