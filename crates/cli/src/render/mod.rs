//! `aresky render`: a scene through `aresky-pipeline` (the planet renderer,
//! CPU ray marching or its GPU raster, then the atmosphere post-process, its
//! CPU twin or the GPU pass reading the raster's targets), to a
//! tone-mapped PNG and optionally a linear EXR; sequences and shards.

use crate::image_io::{check_distinct, check_output, encode_exr_with, encode_png};
use crate::options::{whole_number, Device, TableArgs};
use anyhow::{bail, Context, Result};
use aresky_atmosphere::io::output::OutputSet;
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::PrecomputeSettings;
use aresky_frame::tonemap::{to_srgb8_quantised, ToneMapper};
use aresky_model::{AtmosphereRecipe, Built, Source};
use aresky_pipeline::{Backend, FramePipeline};
use aresky_scene::Scene;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

mod export;
mod frames;
pub(crate) mod outputs;

/// A built-in scene or a scene file (`aresky_pipeline::load_scene`).
pub fn load_scene(name: &str) -> Result<Scene> {
    Ok(aresky_pipeline::load_scene(name)?)
}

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

pub fn run(args: RenderArgs) -> Result<ExitCode> {
    let mut scene = load_scene(&args.scene)?;
    if let Some(w) = args.width {
        scene.camera.width = w;
    }
    if let Some(h) = args.height {
        scene.camera.height = h;
    }
    let (w, h) = (scene.camera.width, scene.camera.height);
    frames::check_size(w, h)?;
    // Outputs are checked before minutes of rendering.
    let png_kind = check_output("--output", &args.output, &["png"])?;
    let params = scene_params(&scene)?;
    let wavelengths = crate::options::wavelengths_for(args.tables.wavelengths, &params);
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
        export::check_folder(dir)?;
    }
    let frames = frames::count(args.frames, &scene)?;
    if args.export_inputs.is_some() && frames > 1 {
        bail!("--export-inputs: only for single frames");
    }
    let shard = match &args.shard {
        Some(s) => frames::parse_shard(s)?,
        None => (0, 1),
    };
    let frame_indices = frames::of_shard(frames, shard);
    if frame_indices.is_empty() {
        let (k, n) = shard;
        eprintln!(
            "aresky: shard {k}/{n} has no frames of {frames} (frames i with i mod {n} = {k}); nothing to render"
        );
        return Ok(ExitCode::SUCCESS);
    }
    outputs::check_spares_inputs(
        &args,
        &scene,
        &frame_indices,
        frames,
        &png_kind,
        exr_kind.as_ref(),
    )?;
    let tone = ToneMapper::parse(&scene.tone_mapper).expect("validated");

    let (recipe, built) = scene_model(&scene, &args.tables, params, true)?;
    let atmosphere = export::AtmosphereFlags::of(&recipe, &args.tables.resolution, wavelengths);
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
                    frames::numbered(&args.output, i, &png_kind),
                    args.exr
                        .as_ref()
                        .zip(exr_kind.as_ref())
                        .map(|(p, k)| frames::numbered(p, i, k)),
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
                    Some(sm) => aresky_pipeline::spectral_images(
                        sm,
                        luminance_sun,
                        &scene,
                        &frame,
                        buffers,
                    )?
                    .into_iter()
                    .map(|(nm, v)| (format!("spectral.{nm:.1}"), v))
                    .collect(),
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
                export::export_inputs(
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

/// The parameters of `scene`'s atmosphere as its preset or file gives
/// them (before the scene's τ).
pub fn scene_params(scene: &Scene) -> Result<AtmosphereParameters> {
    Source::Named(scene.atmosphere.clone())
        .parameters()
        .with_context(|| format!("scene `{}`: atmosphere", scene.name))
}

/// The recipe of `scene`'s atmosphere (`aresky_pipeline::scene_recipe`
/// with `tables`' settings; at the site's ground when `at_site`) and the
/// model built from it; `params`: [`scene_params`], loaded once.
pub fn scene_model(
    scene: &Scene,
    tables: &TableArgs,
    params: AtmosphereParameters,
    at_site: bool,
) -> Result<(AtmosphereRecipe, Built)> {
    let context = || format!("scene `{}`", scene.name);
    let source = Source::Named(scene.atmosphere.clone());
    let template = tables.recipe(source, PrecomputeSettings::default())?;
    let datum = at_site.then_some(params.bottom_radius_m);
    let recipe = aresky_pipeline::scene_recipe(scene, &template, datum).with_context(context)?;
    if let Some(h) = recipe.ground_elevation_m {
        eprintln!(
            "aresky: the atmosphere's tables start at the site's ground, {h:+.0} m from the datum"
        );
    }
    let built = crate::options::build(&recipe, params).with_context(context)?;
    Ok((recipe, built))
}
