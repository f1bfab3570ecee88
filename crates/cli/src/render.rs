//! `aresky render`: a scene through `aresky-pipeline` (the planet renderer,
//! CPU ray marching or its GPU raster, then the atmosphere post-process, its
//! CPU twin or the GPU pass reading the raster's targets), to a
//! tone-mapped PNG and optionally a linear EXR; sequences and shards.

use crate::image_io::{
    check_distinct, check_output, encode_exr, encode_exr_channels, encode_exr_with, encode_png,
};
use crate::options::{whole_number, Device, TableArgs, Wavelengths};
use anyhow::{bail, Context, Result};
use aresky_atmosphere::io::output::{check_outputs_spare_inputs, classify, OutputKind, OutputSet};
use aresky_atmosphere::precompute::PrecomputeSettings;
use aresky_atmosphere::spectral::SpectralModel;
use aresky_composite::spectral::composite_spectral;
use aresky_frame::tonemap::{to_srgb8_quantised, ToneMapper};
use aresky_model::{AtmosphereRecipe, Built, Source};
use aresky_pipeline::{Backend, FramePipeline};
use aresky_scene::{PlacedCamera, Scene};
use clap::Args;
use glam::DVec3;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// A built-in scene (mars-noon, mars-sunset, mars-orbit, earth-noon,
    /// earth-sunset, earth-orbit, mars-sunset-gale-sol956, mars-noon-jezero,
    /// mars-dust-storm, mars-mount-sharp, mars-pathfinder-sol24,
    /// mars-dayside-orbit) or a scene TOML file.
    pub scene: String,
    /// Output PNG (tone-mapped sRGB).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Also write the linear image and the distance (Z, m) as EXR: the
    /// atmosphere's radiances (W m⁻² sr⁻¹ nm⁻¹), or with `--wavelengths`
    /// linear sRGB or XYZ (`--color-space`) on that scale or in cd m⁻²
    /// (`--photometric`).
    #[arg(long)]
    pub exr: Option<PathBuf>,
    #[arg(long, allow_hyphen_values = true, value_parser = whole_number::<usize>)]
    pub width: Option<usize>,
    #[arg(long, allow_hyphen_values = true, value_parser = whole_number::<usize>)]
    pub height: Option<usize>,
    /// Where the terrain raster and the atmosphere pass run (`auto`: a GPU
    /// adapter if there is one that is not a CPU driver, else the CPU).
    #[arg(long, value_enum, default_value = "auto")]
    pub device: Device,
    /// Render a sequence of N frames (the scene's [sequence] says what
    /// moves), written as OUT-0000.png, OUT-0001.png, …
    #[arg(long, allow_hyphen_values = true, value_parser = whole_number::<usize>)]
    pub frames: Option<usize>,
    /// Render only frames i with i mod N = K (0-based), e.g. a Slurm array
    /// task `--shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT`.
    #[arg(long, allow_hyphen_values = true)]
    pub shard: Option<String>,
    #[command(flatten)]
    pub tables: TableArgs,
    #[command(flatten)]
    pub output_color: crate::options::OutputColorArgs,
    /// Also write one EXR channel per wavelength (`spectral.<nm>`, W m⁻²
    /// sr⁻¹ nm⁻¹), the atmosphere composited at every wavelength on the CPU
    /// over the renderer's buffers; needs `--wavelengths` and `--exr`.
    #[arg(long)]
    pub spectral: bool,
    /// Also write the planet renderer's own output to this folder —
    /// color.exr (no atmosphere), depth.exr (reversed-Z buffer),
    /// normals.exr, camera.toml and the `aresky composite` command that
    /// adds the atmosphere to them (single frames only).
    #[arg(long)]
    pub export_inputs: Option<PathBuf>,
}

/// Stages the renderer's buffers and camera for `aresky composite` in
/// `outputs` (the folder is created if missing).
fn export_inputs(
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
    fn of(recipe: &AtmosphereRecipe, resolution: &str, wavelengths: Option<usize>) -> Self {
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
const EXPORTED_FILES: [&str; 5] = [
    "color.exr",
    "depth.exr",
    "normals.exr",
    "camera.toml",
    "composite-command.txt",
];

/// Refuses a render whose outputs (every frame's, the exported inputs)
/// would overwrite a file it reads: the scene file, its atmosphere file or
/// its maps.
fn check_spares_inputs(
    args: &RenderArgs,
    scene: &Scene,
    frame_indices: &[usize],
    frames: usize,
    png_kind: &OutputKind,
    exr_kind: Option<&OutputKind>,
) -> Result<()> {
    let inputs = scene_inputs(scene, &args.scene, "SCENE");
    let mut outputs: Vec<(&'static str, PathBuf)> = Vec::new();
    for &i in frame_indices {
        let name = |p: &Path, k: &OutputKind| match frames {
            1 => p.to_path_buf(),
            _ => numbered(p, i, k),
        };
        outputs.push(("--output", name(&args.output, png_kind)));
        if let (Some(p), Some(k)) = (&args.exr, exr_kind) {
            outputs.push(("--exr", name(p, k)));
        }
    }
    if let Some(dir) = &args.export_inputs {
        outputs.extend(EXPORTED_FILES.map(|f| ("--export-inputs", dir.join(f))));
    }
    Ok(check_outputs_spare_inputs(
        &as_refs(&outputs),
        &as_refs(&inputs),
    )?)
}

/// The files a scene given as `target` reads: the scene file itself (as
/// `option`, when `target` is a file) and its atmosphere file and maps.
pub(crate) fn scene_inputs(
    scene: &Scene,
    target: &str,
    option: &'static str,
) -> Vec<(&'static str, PathBuf)> {
    let mut inputs = scene.input_files(aresky_atmosphere::params::presets::PRESET_NAMES);
    if Path::new(target).exists() {
        inputs.push((option, PathBuf::from(target)));
    }
    inputs
}

pub(crate) fn as_refs<'a>(v: &'a [(&'static str, PathBuf)]) -> Vec<(&'static str, &'a Path)> {
    v.iter().map(|(n, p)| (*n, p.as_path())).collect()
}

/// A built-in scene or a scene file.
pub fn load_scene(name: &str) -> Result<Scene> {
    let path = Path::new(name);
    if name.ends_with(".toml") || path.exists() {
        let text = aresky_atmosphere::io::input::read_text(path)
            .with_context(|| format!("scene file `{name}`: cannot read it"))?;
        let mut scene = Scene::parse(&text, name)?;
        scene.resolve_paths(
            path.parent().unwrap_or(Path::new(".")),
            aresky_atmosphere::params::presets::PRESET_NAMES,
        );
        Ok(scene)
    } else {
        Ok(Scene::builtin(name)?)
    }
}

fn parse_shard(s: &str) -> Result<(usize, usize)> {
    let err = || format!("--shard `{s}`: expected K/N with 0 ≤ K < N");
    let (k, n) = s.split_once('/').with_context(err)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().with_context(err)?,
        n.trim().parse().with_context(err)?,
    );
    if n == 0 || k >= n {
        bail!(err());
    }
    Ok((k, n))
}

/// Bytes of the per-pixel buffers of one frame (colour, depth, normals,
/// distance, composite, PNG and EXR copies).
const BYTES_PER_PIXEL: u64 = 12 + 4 + 12 + 4 + 12 + 3 + 16;

fn check_size(w: usize, h: usize) -> Result<()> {
    let max = aresky_scene::scene::MAX_SIDE;
    for (name, v) in [("width", w), ("height", h)] {
        if v == 0 || v > max {
            bail!("--{name} {v}: must be in [1, {max}]");
        }
    }
    let need = (w as u64 * h as u64).checked_mul(BYTES_PER_PIXEL);
    Ok(aresky_atmosphere::memory::check(
        &format!("{w}×{h}: the frame's buffers"),
        need,
    )?)
}

/// Frame `i`'s file name, `OUT-0000.png`, …; a device or FIFO gets every
/// frame.
fn numbered(path: &Path, i: usize, kind: &OutputKind) -> PathBuf {
    if !kind.is_file() {
        return path.to_path_buf();
    }
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = path.extension().map(|e| e.to_string_lossy().into_owned());
    let name = match ext {
        Some(e) => format!("{stem}-{i:04}.{e}"),
        None => format!("{stem}-{i:04}"),
    };
    path.with_file_name(name)
}

pub fn run(args: RenderArgs) -> Result<ExitCode> {
    let mut scene = load_scene(&args.scene)?;
    if let Some(w) = args.width {
        scene.camera.width = w;
    }
    if let Some(h) = args.height {
        scene.camera.height = h;
    }
    let (w, h) = (scene.camera.width, scene.camera.height);
    check_size(w, h)?;
    // Outputs are checked before minutes of rendering.
    let png_kind = check_output("--output", &args.output, &["png"])?;
    let wavelengths = scene_wavelengths(&scene, args.tables.wavelengths)?;
    let exr_color = args.output_color.exr_color(wavelengths)?;
    let png_exposure = args
        .output_color
        .png_exposure(scene.exposure as f32, wavelengths)?;
    if args.spectral && (wavelengths.is_none() || args.exr.is_none()) {
        bail!("--spectral: needs a spectral atmosphere (--wavelengths N; earth and the Mars presets by default) and --exr (where its channels go)");
    }
    let exr_kind = match &args.exr {
        Some(p) => Some(check_output("--exr", p, &["exr"])?),
        None => None,
    };
    let mut named: Vec<(&str, &Path)> = vec![("--output", &args.output)];
    if let Some(p) = &args.exr {
        named.push(("--exr", p));
    }
    check_distinct(&named)?;
    if let Some(dir) = &args.export_inputs {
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
    }
    let frames = match (args.frames, &scene.sequence) {
        (Some(0), _) => bail!("--frames 0: must be at least 1"),
        (Some(n), _) if n > 100_000 => bail!("--frames {n}: at most 100000"),
        (Some(n), Some(_)) => n,
        (Some(n), None) if n > 1 => bail!(
            "--frames {n}: scene `{}` has no [sequence] table saying what moves",
            scene.name
        ),
        (Some(n), None) => n,
        (None, _) => 1,
    };
    if args.export_inputs.is_some() && frames > 1 {
        bail!("--export-inputs: only for single frames");
    }
    let (shard, shards) = match &args.shard {
        Some(s) => parse_shard(s)?,
        None => (0, 1),
    };
    let frame_indices: Vec<usize> = (0..frames).filter(|i| i % shards == shard).collect();
    if frame_indices.is_empty() {
        eprintln!(
            "aresky: shard {shard}/{shards} has no frames of {frames} (frames i with i mod {shards} = {shard}); nothing to render"
        );
        return Ok(ExitCode::SUCCESS);
    }
    check_spares_inputs(
        &args,
        &scene,
        &frame_indices,
        frames,
        &png_kind,
        exr_kind.as_ref(),
    )?;
    let tone = ToneMapper::parse(&scene.tone_mapper).expect("validated");

    let (recipe, built) = scene_model(&scene, &args.tables, true)?;
    let atmosphere = AtmosphereFlags::of(&recipe, &args.tables.resolution, wavelengths);
    let Built {
        model, spectral, ..
    } = built;
    let spectral = spectral.filter(|_| args.spectral);
    let (backend, chosen) =
        Backend::choose(args.device, &model, rayon::current_num_threads(), (w, h))?;
    eprintln!("aresky: {chosen}");
    let luminance_sun = model.params.solar_irradiance;
    let mut pipeline = FramePipeline::new(model, backend);
    let wants_buffers = args.exr.is_some() || args.export_inputs.is_some();

    for i in frame_indices {
        // One frame; in a sequence its errors say which frame failed.
        let mut render_frame = || -> Result<()> {
            let (scene_camera, sun_spec) = scene.at_frame(i, frames)?;
            let bar = ProgressBar::new((w + h) as u64);
            bar.set_style(
                ProgressStyle::with_template("{spinner} render [{bar:30}] {percent} % ({elapsed})")
                    .expect("valid template")
                    .progress_chars("=> "),
            );
            let frame = pipeline.render(&scene, &scene_camera, &sun_spec, wants_buffers, &|| {
                bar.inc(1)
            });
            bar.finish_and_clear();
            let frame = frame?;
            let (png, exr) = if frames > 1 {
                (
                    numbered(&args.output, i, &png_kind),
                    args.exr
                        .as_ref()
                        .zip(exr_kind.as_ref())
                        .map(|(p, k)| numbered(p, i, k)),
                )
            } else {
                (args.output.clone(), args.exr.clone())
            };
            // Every output of the frame goes to a temporary first: none is put
            // in place unless all of them could be written.
            let mut outputs = OutputSet::default();
            let quantise = args.output_color.quantise();
            let srgb = to_srgb8_quantised(&frame.image, png_exposure, tone, quantise);
            outputs
                .stage(&png, &encode_png(w, h, &srgb)?)
                .context("--output")?;
            if let (Some(exr), Some(buffers)) = (&exr, &frame.buffers) {
                let extra = match &spectral {
                    Some(sm) => spectral_channels(sm, luminance_sun, &scene, &frame, buffers)?,
                    None => Vec::new(),
                };
                outputs
                    .stage(
                        exr,
                        &encode_exr_with(
                            &frame.image,
                            Some(&buffers.distance_m),
                            exr_color,
                            extra,
                        )?,
                    )
                    .context("--exr")?;
            }
            if let (Some(dir), Some(buffers)) = (&args.export_inputs, &frame.buffers) {
                export_inputs(
                    &mut outputs,
                    dir,
                    buffers,
                    &frame.camera,
                    frame.sun,
                    &atmosphere,
                    scene.albedo_mode,
                )?;
            }
            outputs.commit()?;
            let t = frame.timings;
            eprintln!(
                "aresky: wrote {} ({w}×{h}; heightfield {:.2} s, terrain {:.2} s, atmosphere {:.2} s)",
                png.display(),
                t.heightfield_s,
                t.terrain_s,
                t.atmosphere_s
            );
            Ok(())
        };
        if frames > 1 {
            render_frame().with_context(|| format!("frame {i} of {frames}"))?;
        } else {
            render_frame()?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The `spectral.<nm>` EXR channels of `frame`: the atmosphere over the
/// renderer's buffers at every wavelength of `model` (`luminance_sun`: the
/// precomputed-luminance sun the terrain was lit with).
fn spectral_channels(
    model: &SpectralModel,
    luminance_sun: glam::DVec3,
    scene: &Scene,
    frame: &aresky_pipeline::Frame,
    buffers: &aresky_scene::RenderedFrame,
) -> Result<Vec<(String, Vec<f32>)>> {
    let (lighting, settings) =
        aresky_pipeline::scene_light(scene, frame.sun, frame.solar_scale, luminance_sun);
    let images = composite_spectral(
        model,
        lighting.sun_irradiance.to_array(),
        &frame.camera.frame,
        &aresky_pipeline::PLANET,
        &settings,
        &aresky_composite::Inputs {
            color: &buffers.color,
            depth: &buffers.depth,
            normals: Some(&buffers.normals),
            sun_visibility: Some(&buffers.sun_visibility),
        },
    )?;
    Ok(model
        .atmosphere
        .wavelengths_nm
        .iter()
        .zip(images)
        .map(|(nm, v)| (format!("spectral.{nm:.1}"), v))
        .collect())
}

/// The wavelength count a scene renders with (`options::wavelengths_for`
/// of its atmosphere).
pub(crate) fn scene_wavelengths(
    scene: &Scene,
    asked: Option<Wavelengths>,
) -> Result<Option<usize>> {
    let params = aresky_atmosphere::params::presets::preset_or_file(&scene.atmosphere)
        .with_context(|| format!("scene `{}`: atmosphere", scene.name))?;
    Ok(crate::options::wavelengths_for(asked, &params))
}

/// The recipe of `scene`'s atmosphere (`aresky_pipeline::scene_recipe`
/// with `tables`' settings; at the site's ground when `at_site`) and the
/// model built from it.
pub fn scene_model(
    scene: &Scene,
    tables: &TableArgs,
    at_site: bool,
) -> Result<(AtmosphereRecipe, Built)> {
    let context = || format!("scene `{}`", scene.name);
    let source = Source::Named(scene.atmosphere.clone());
    let template = tables.recipe(source, PrecomputeSettings::default())?;
    let recipe = aresky_pipeline::scene_recipe(scene, &template, at_site).with_context(context)?;
    if let Some(h) = recipe.ground_elevation_m {
        eprintln!(
            "aresky: the atmosphere's tables start at the site's ground, {h:+.0} m from the datum"
        );
    }
    let built = crate::options::build(&recipe).with_context(context)?;
    Ok((recipe, built))
}
