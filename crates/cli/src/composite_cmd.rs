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
use aresky_composite::{composite, validate_inputs, CompositeSettings, Inputs, SurfaceMode};
use aresky_frame::tonemap::{to_srgb8_quantised, ToneMapper};
use clap::Args;
use glam::DVec3;
use std::path::{Path, PathBuf};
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
            "--exposure {:e}: must be finite, > 0 and at most {:e}",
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
    let normals_exr = match &args.normals {
        Some(p) => Some((ExrChannels::read(p)?, p.as_path())),
        None => None,
    };
    let buffers = CompositeBuffers::from_exr(
        (ExrChannels::read(&args.color)?, &args.color),
        (ExrChannels::read(&args.depth)?, &args.depth),
        normals_exr,
    )?;
    let settings = CompositeSettings {
        surface,
        ..CompositeSettings::new(DVec3::new(x, y, z))
    };
    // Before the tables, which may take minutes to compute.
    let clamped = validate_inputs(&camera, &planet, &settings, &buffers.inputs())
        .map_err(|e| name_the_file(e, &args))?;
    if clamped > 0 {
        eprintln!(
            "aresky: --color: {clamped} slightly negative values (a filter's ringing) read as 0"
        );
    }
    let model = args.atmosphere.build_from(params)?.model;
    let out = composite(&model, &camera, &planet, &settings, &buffers.inputs())?;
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

/// A buffer's error with the option and file it came from (the composite
/// names its buffers `color`, `depth`, `normals`, `sun_visibility`).
fn name_the_file(e: aresky_composite::Error, args: &CompositeArgs) -> anyhow::Error {
    let file = match &e {
        aresky_composite::Error::Input { what, .. } => match what.as_str() {
            "color" => Some(("--color", args.color.as_path())),
            "depth" => Some(("--depth", args.depth.as_path())),
            "normals" | "sun_visibility" => args.normals.as_deref().map(|p| ("--normals", p)),
            _ => None,
        },
        _ => None,
    };
    match file {
        Some((option, path)) => {
            anyhow::Error::new(e).context(format!("{option} `{}`", path.display()))
        }
        None => e.into(),
    }
}

/// The renderer's buffers that `composite` reads, from its EXR files.
pub struct CompositeBuffers {
    pub color: aresky_composite::LinearImage,
    pub depth: Vec<f32>,
    pub normals: Option<Vec<[f32; 3]>>,
    /// The normals' A channel, if present: the sun's visibility.
    pub sun_visibility: Option<Vec<f32>>,
}

impl CompositeBuffers {
    /// The colour's R, G, B; the depth's Z channel, or its only channel;
    /// the normals' R, G, B and A; each image the colour's size. Each
    /// decoded EXR comes with the path that names it in errors.
    pub fn from_exr(
        (color_exr, color_path): (ExrChannels, &Path),
        (depth_exr, depth_path): (ExrChannels, &Path),
        normals: Option<(ExrChannels, &Path)>,
    ) -> Result<Self> {
        let color = color_exr.rgb(color_path)?;
        let depth = match depth_exr.channel(depth_path, "Z") {
            Ok(z) => z.to_vec(),
            Err(_) if depth_exr.channels.len() == 1 => depth_exr.channels[0].1.clone(),
            Err(e) => return Err(e),
        };
        let size = |exr: &ExrChannels, option: &str, path: &Path| -> Result<()> {
            if (exr.width, exr.height) != (color.width, color.height) {
                bail!(
                    "{option} `{}` is {}×{}, --color `{}` is {}×{}",
                    path.display(),
                    exr.width,
                    exr.height,
                    color_path.display(),
                    color.width,
                    color.height
                );
            }
            Ok(())
        };
        size(&depth_exr, "--depth", depth_path)?;
        let (normals, sun_visibility) = match normals {
            None => (None, None),
            Some((n, path)) => {
                size(&n, "--normals", path)?;
                let visibility = n.channel(path, "A").ok().map(<[f32]>::to_vec);
                (Some(n.rgb(path)?.data), visibility)
            }
        };
        Ok(CompositeBuffers {
            color,
            depth,
            normals,
            sun_visibility,
        })
    }

    /// The buffers as the composite takes them.
    pub fn inputs(&self) -> Inputs<'_> {
        Inputs {
            color: &self.color,
            depth: &self.depth,
            normals: self.normals.as_deref(),
            sun_visibility: self.sun_visibility.as_deref(),
        }
    }
}
