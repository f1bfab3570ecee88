//! The camera file of `aresky composite` (docs/composite.md): the
//! renderer's view and projection matrices, depth convention and planet
//! frame, in its own world and units.

use anyhow::{bail, Context, Result};
use aresky_composite::{CameraFrame, DepthConvention, PlanetFrame};
use glam::{DMat4, DQuat, DVec3};
use serde::Deserialize;
use std::path::Path;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraFile {
    /// World → view, 16 numbers, column-major (glam / wgpu convention).
    view: Vec<f64>,
    /// View → clip with depth in [0, 1], column-major.
    projection: Vec<f64>,
    /// "standard" or "reversed-z".
    depth: String,
    /// Planet centre in world units.
    planet_center: Vec<f64>,
    /// Planet → world rotation as a quaternion x, y, z, w (default identity).
    planet_orientation: Option<Vec<f64>>,
    /// Metres per world unit.
    metres_per_unit: f64,
}

fn matrix(path: &Path, key: &str, v: &[f64]) -> Result<DMat4> {
    if v.len() != 16 {
        bail!(
            "`{}`: {key}: expected 16 numbers (column-major), got {}",
            path.display(),
            v.len()
        );
    }
    Ok(DMat4::from_cols_slice(v))
}

/// Reads and parses a camera file.
pub fn load_camera(path: &Path) -> Result<(CameraFrame, PlanetFrame)> {
    let text = aresky_atmosphere::io::input::read_text(path)
        .with_context(|| format!("camera file `{}`: cannot read it", path.display()))?;
    parse_camera(&text, path)
}

/// Parses camera-file text; `path` names it in errors. Values are checked
/// for shape here and for meaning (finite, invertible) by the composite.
pub fn parse_camera(text: &str, path: &Path) -> Result<(CameraFrame, PlanetFrame)> {
    let f: CameraFile = toml::from_str(text).map_err(|e| {
        anyhow::anyhow!("camera file `{}`: {}", path.display(), e.to_string().trim())
    })?;
    let depth = match f.depth.as_str() {
        "standard" => DepthConvention::Standard,
        "reversed-z" => DepthConvention::ReversedZ,
        o => bail!(
            "`{}`: depth: expected \"standard\" or \"reversed-z\", got \"{o}\"",
            path.display()
        ),
    };
    if f.planet_center.len() != 3 {
        bail!("`{}`: planet_center: expected 3 numbers", path.display());
    }
    let orientation = match f.planet_orientation.as_deref() {
        None => DQuat::IDENTITY,
        Some([x, y, z, w]) => {
            let q = DQuat::from_xyzw(*x, *y, *z, *w);
            if q.is_finite() && q.length() == 0.0 {
                bail!(
                    "`{}`: planet_orientation: must be a non-zero quaternion (x, y, z, w)",
                    path.display()
                );
            }
            q.normalize()
        }
        Some(_) => bail!(
            "`{}`: planet_orientation: expected x, y, z, w",
            path.display()
        ),
    };
    Ok((
        CameraFrame {
            view: matrix(path, "view", &f.view)?,
            projection: matrix(path, "projection", &f.projection)?,
            depth,
        },
        PlanetFrame {
            center: DVec3::from_slice(&f.planet_center),
            orientation,
            metres_per_unit: f.metres_per_unit,
        },
    ))
}
