//! `aresky composite`: the atmosphere as a tool for any renderer that writes
//! EXR: its colour and depth images and a camera file (matrices, depth
//! convention, planet frame, length unit) in, the image with the
//! atmosphere out (EXR linear, or PNG tone-mapped).

use crate::camera_file::load_camera;
use crate::image_io::{check_output, encode_exr_as, encode_png, ExrChannels};
use crate::options::AtmosphereArgs;
use crate::options::OutputColorArgs;
use anyhow::{bail, Context, Result};
use aresky_atmosphere::io::output::{check_outputs_spare_inputs, write_output};
use aresky_composite::{check_colour_range, composite, CompositeSettings, Inputs, SurfaceMode};
use aresky_frame::tonemap::{to_srgb8_quantised, ToneMapper};
use clap::Args;
use glam::DVec3;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args, Debug)]
pub struct CompositeArgs {
    /// Linear colour (R, G, B): the lit surface without atmosphere, or the
    /// albedo with `--surface albedo`.
    #[arg(long)]
    pub color: PathBuf,
    /// Depth buffer in [0, 1] (channel Z, or the only channel).
    #[arg(long)]
    pub depth: PathBuf,
    /// World-space normals (R, G, B = x, y, z), for `--surface albedo`;
    /// an A channel, if present, is the sun's visibility past the terrain
    /// in [0, 1] (shadows on the direct sun only).
    #[arg(long)]
    pub normals: Option<PathBuf>,
    /// Camera file (TOML): view, projection, depth, planet frame; see
    /// docs/composite.md.
    #[arg(long)]
    pub camera: PathBuf,
    #[command(flatten)]
    pub atmosphere: AtmosphereArgs,
    /// Direction toward the sun in the renderer's world, X,Y,Z.
    #[arg(long, allow_hyphen_values = true)]
    pub sun: String,
    /// `lit` (the paper's mode) or `albedo`.
    #[arg(long, default_value = "lit")]
    pub surface: String,
    /// Output: .exr (linear) or .png (tone-mapped).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Exposure for PNG output.
    #[arg(long, default_value = "10", allow_hyphen_values = true)]
    pub exposure: f64,
    #[arg(long, default_value = "exponential")]
    pub tone_mapper: String,
    #[command(flatten)]
    pub output_color: OutputColorArgs,
}

pub fn run(args: CompositeArgs) -> Result<ExitCode> {
    check_output("--output", &args.output, &["png", "exr"])?;
    let mut inputs = vec![
        ("--color", args.color.as_path()),
        ("--depth", args.depth.as_path()),
        ("--camera", args.camera.as_path()),
    ];
    inputs.extend(args.normals.as_deref().map(|n| ("--normals", n)));
    inputs.extend(args.atmosphere.input_file());
    check_outputs_spare_inputs(&[("--output", &args.output)], &inputs)?;
    let params = args.atmosphere.params()?;
    let wavelengths = args.atmosphere.wavelengths_for(&params);
    let exr_color = args.output_color.exr_color(wavelengths)?;
    // Checked in f64, before the conversion can make 1e308 infinite.
    if !(args.exposure.is_finite() && args.exposure > 0.0 && args.exposure <= f32::MAX as f64) {
        bail!(
            "--exposure {}: must be finite, > 0 and at most {:e}",
            args.exposure,
            f32::MAX
        );
    }
    let png_exposure = args
        .output_color
        .png_exposure(args.exposure as f32, wavelengths)?;
    // A device or FIFO without an extension gets linear EXR.
    let png = args
        .output
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    let tone = ToneMapper::parse(&args.tone_mapper).with_context(|| {
        format!(
            "--tone-mapper `{}`: known: {}",
            args.tone_mapper,
            ToneMapper::NAMES.join(", ")
        )
    })?;
    let surface = match args.surface.as_str() {
        "lit" => SurfaceMode::LitColor,
        "albedo" => SurfaceMode::Albedo,
        o => bail!("--surface `{o}`: expected lit or albedo"),
    };
    let sun: Vec<f64> = args
        .sun
        .split(',')
        .map(|v| v.trim().parse::<f64>())
        .collect::<std::result::Result<_, _>>()
        .with_context(|| format!("--sun `{}`: expected X,Y,Z", args.sun))?;
    let [x, y, z] = sun[..] else {
        bail!("--sun `{}`: expected 3 numbers X,Y,Z", args.sun);
    };
    let (camera, planet) = load_camera(&args.camera)?;
    let color_exr = ExrChannels::read(&args.color)?;
    let color = color_exr.rgb(&args.color)?;
    let depth_exr = ExrChannels::read(&args.depth)?;
    let depth = match depth_exr.channel(&args.depth, "Z") {
        Ok(z) => z.to_vec(),
        Err(e) if depth_exr.channels.len() == 1 => {
            let _ = e;
            depth_exr.channels[0].1.clone()
        }
        Err(e) => return Err(e),
    };
    if (depth_exr.width, depth_exr.height) != (color.width, color.height) {
        bail!(
            "--depth `{}` is {}×{}, --color `{}` is {}×{}",
            args.depth.display(),
            depth_exr.width,
            depth_exr.height,
            args.color.display(),
            color.width,
            color.height
        );
    }
    let normals = match &args.normals {
        None => None,
        Some(p) => {
            let n = ExrChannels::read(p)?;
            if (n.width, n.height) != (color.width, color.height) {
                bail!(
                    "--normals `{}` is {}×{}, --color is {}×{}",
                    p.display(),
                    n.width,
                    n.height,
                    color.width,
                    color.height
                );
            }
            // A, if present: the sun's visibility past the terrain.
            let visibility = n.channel(p, "A").ok().map(<[f32]>::to_vec);
            Some((n.rgb(p)?.data, visibility))
        }
    };
    let (normals, sun_visibility) = match normals {
        Some((n, v)) => (Some(n), v),
        None => (None, None),
    };
    let clamped = check_colour_range(&color, surface == SurfaceMode::Albedo)
        .with_context(|| format!("--color `{}`", args.color.display()))?;
    if clamped > 0 {
        eprintln!(
            "aresky: --color: {clamped} slightly negative values (a filter's ringing) read as 0"
        );
    }
    let model = args.atmosphere.model(params)?;
    let out = composite(
        &model,
        &camera,
        &planet,
        &CompositeSettings {
            surface,
            ..CompositeSettings::new(DVec3::new(x, y, z))
        },
        &Inputs {
            color: &color,
            depth: &depth,
            normals: normals.as_deref(),
            sun_visibility: sun_visibility.as_deref(),
        },
    )?;
    let bytes = if png {
        let quantise = args.output_color.quantise();
        let srgb = to_srgb8_quantised(&out, png_exposure, tone, quantise);
        encode_png(out.width, out.height, &srgb)?
    } else {
        encode_exr_as(&out, None, exr_color)?
    };
    write_output(&args.output, &bytes).context("--output")?;
    eprintln!("aresky: wrote {}", args.output.display());
    Ok(ExitCode::SUCCESS)
}
