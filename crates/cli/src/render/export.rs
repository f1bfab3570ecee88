//! `aresky render --export-inputs`: the planet renderer's own output
//! (colour, depth, normals, camera) and the `aresky composite` command that
//! adds the atmosphere to them.

use crate::image_io::{encode_exr, encode_exr_channels};
use anyhow::{bail, Context, Result};
use aresky_atmosphere::io::output::{classify, OutputSet};
use aresky_model::{AtmosphereRecipe, Source};
use aresky_scene::PlacedCamera;
use glam::DVec3;
use std::path::Path;

/// Stages the renderer's buffers and camera for `aresky composite` in
/// `outputs` (the folder is created if missing).
pub(super) fn export_inputs(
    outputs: &mut OutputSet,
    dir: &Path,
    frame: &aresky_scene::RenderedFrame,
    camera: &PlacedCamera,
    sun: DVec3,
    atmosphere: &AtmosphereFlags,
    albedo_mode: bool,
) -> Result<()> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("--export-inputs `{}`: cannot create it", dir.display()))?;
    let (w, h) = (frame.color.width, frame.color.height);
    let [color, depth, normals, camera_file, command] = EXPORTED_FILES;
    let mut stage = |name: &str, bytes: Vec<u8>| -> Result<()> {
        outputs
            .stage(&dir.join(name), &bytes)
            .with_context(|| format!("--export-inputs `{}`", dir.display()))
    };
    stage(color, encode_exr(&frame.color, None)?)?;
    stage(
        depth,
        encode_exr_channels(w, h, "depth", vec![("Z", frame.depth.clone())])?,
    )?;
    // Normals in R, G, B and the sun's visibility past the terrain in A,
    // as `composite --normals` reads them.
    let channel = |c: usize| frame.normals.iter().map(|n| n[c]).collect::<Vec<f32>>();
    stage(
        normals,
        encode_exr_channels(
            w,
            h,
            "normals",
            vec![
                ("R", channel(0)),
                ("G", channel(1)),
                ("B", channel(2)),
                ("A", frame.sun_visibility.clone()),
            ],
        )?,
    )?;
    let list = |m: glam::DMat4| {
        m.to_cols_array()
            .iter()
            .map(|v| format!("{v:e}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let toml = format!(
        "# Camera of an aresky render, for `aresky composite` (world = planet frame, metres).\n\
         view = [{}]\nprojection = [{}]\ndepth = \"reversed-z\"\nplanet_center = [0.0, 0.0, 0.0]\nmetres_per_unit = 1.0\n",
        list(camera.frame.view),
        list(camera.frame.projection)
    );
    stage(camera_file, toml.into_bytes())?;
    let d = dir.display();
    stage(
        command,
        format!(
            "aresky composite --color {d}/{color} --depth {d}/{depth} --camera {d}/{camera_file}{} --atmosphere {} --orders {} --resolution {}{}{} --sun {:e},{:e},{:e} -o out.exr\n",
            match albedo_mode {
                true => format!(" --surface albedo --normals {d}/{normals}"),
                false => String::new(),
            },
            atmosphere.atmosphere,
            atmosphere.orders,
            atmosphere.resolution,
            match atmosphere.wavelengths {
                Some(n) => format!(" --wavelengths {n}"),
                None => " --wavelengths rgb".to_string(),
            },
            match atmosphere.ground_elevation_m {
                Some(h) => format!(" --ground-elevation-m {h}"),
                None => String::new(),
            },
            sun.x,
            sun.y,
            sun.z
        )
        .into_bytes(),
    )?;
    Ok(())
}

/// The `aresky composite` flags that reproduce a render's atmosphere.
pub struct AtmosphereFlags {
    pub atmosphere: String,
    pub orders: String,
    pub resolution: String,
    /// The spectral wavelength count (None: `rgb`).
    pub wavelengths: Option<usize>,
    pub ground_elevation_m: Option<f64>,
}

impl AtmosphereFlags {
    /// The flags of `recipe` (tables of `resolution`, as given), built
    /// with `wavelengths` (resolved, so the command does not depend on
    /// defaults).
    pub(super) fn of(
        recipe: &AtmosphereRecipe,
        resolution: &str,
        wavelengths: Option<usize>,
    ) -> Self {
        let s = &recipe.settings;
        AtmosphereFlags {
            atmosphere: match &recipe.source {
                Source::Named(name) => name.clone(),
                Source::Parameters(p) => p.name.clone(),
            },
            orders: match s.order_tolerance {
                Some(_) => "auto".into(),
                None => s.scattering_orders.to_string(),
            },
            resolution: resolution.to_string(),
            wavelengths,
            ground_elevation_m: recipe.ground_elevation_m,
        }
    }
}

/// The files `--export-inputs` writes into its folder.
pub(super) const EXPORTED_FILES: [&str; 5] = [
    "color.exr",
    "depth.exr",
    "normals.exr",
    "camera.toml",
    "composite-command.txt",
];

/// Refuses an `--export-inputs` folder that cannot take the files: a
/// dangling link, a file, a folder under a missing one, or files there
/// that may not be replaced.
pub(super) fn check_folder(dir: &Path) -> Result<()> {
    let dangling = std::fs::symlink_metadata(dir).is_ok() && !dir.exists();
    if dangling {
        bail!(
            "--export-inputs `{}`: is a symlink to a missing folder",
            dir.display()
        );
    }
    if dir.exists() && !dir.is_dir() {
        bail!("--export-inputs `{}`: is not a folder", dir.display());
    }
    if dir.is_dir() {
        for name in EXPORTED_FILES {
            classify(&dir.join(name))
                .with_context(|| format!("--export-inputs `{}`", dir.display()))?;
        }
    }
    if let Some(parent) = dir.parent().filter(|p| !p.as_os_str().is_empty()) {
        if !parent.is_dir() {
            bail!(
                "--export-inputs `{}`: folder `{}` does not exist",
                dir.display(),
                parent.display()
            );
        }
    }
    Ok(())
}
