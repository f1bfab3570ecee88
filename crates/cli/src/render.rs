//! `aresky render`: a scene through the planet renderer (aresky-scene: CPU
//! ray marching, or its GPU raster) and the atmosphere post-process (its
//! CPU twin, or the GPU pass reading the raster's targets), to a
//! tone-mapped PNG and optionally a linear EXR; sequences and shards.

use crate::image_io::{check_distinct, check_output, encode_exr, encode_exr_channels, encode_png};
use crate::options::AtmosphereArgs;
use anyhow::{bail, Context, Result};
use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::io::output::{OutputKind, OutputSet};
use aresky_composite::tonemap::{to_srgb8, ToneMapper};
use aresky_composite::{
    composite, CompositeSettings, Inputs, LinearImage, PlanetFrame, SurfaceMode,
};
use aresky_ephemeris::{earth::EarthSun, mars24::MarsOrbit, sites::parse_site, UtcTime};
use aresky_scene::heightfield::tangent_basis;
use aresky_scene::terrain::direction;
use aresky_scene::{Heightfield, Orders, PlacedCamera, Scene, SceneCamera, Shading, SunSpec};
use clap::{Args, ValueEnum};
use glam::{DQuat, DVec3};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum Device {
    /// A GPU adapter if there is one (not a CPU driver such as lavapipe),
    /// else the CPU.
    Auto,
    Gpu,
    Cpu,
}

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// A built-in scene (mars-noon, mars-sunset, mars-orbit, earth-noon,
    /// earth-sunset, earth-orbit, mars-sunset-gale-sol956, mars-noon-jezero,
    /// mars-dust-storm) or a scene TOML file.
    pub scene: String,
    /// Output PNG (tone-mapped sRGB).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Also write linear radiance (W m⁻² sr⁻¹ nm⁻¹) and distance (Z, m) as EXR.
    #[arg(long)]
    pub exr: Option<PathBuf>,
    #[arg(long)]
    pub width: Option<usize>,
    #[arg(long)]
    pub height: Option<usize>,
    /// Where the terrain raster and the atmosphere pass run (`auto`: a GPU
    /// adapter if there is one that is not a CPU driver, else the CPU).
    #[arg(long, value_enum, default_value = "auto")]
    pub device: Device,
    /// Render a sequence of N frames (the scene's [sequence] says what
    /// moves), written as OUT-0000.png, OUT-0001.png, …
    #[arg(long)]
    pub frames: Option<usize>,
    /// Render only frames i with i mod N = K (0-based), e.g. a Slurm array
    /// task `--shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT`.
    #[arg(long)]
    pub shard: Option<String>,
    /// Table sizes (default, small, or R,MU,MUS,NU).
    #[arg(long, default_value = "default")]
    pub resolution: String,
    /// Recompute the tables even if the cache has them.
    #[arg(long)]
    pub no_cache: bool,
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
    atmosphere: &AtmosphereArgs,
) -> Result<()> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("--export-inputs `{}`: cannot create it", dir.display()))?;
    let (w, h) = (frame.color.width, frame.color.height);
    let mut stage = |name: &str, bytes: Vec<u8>| -> Result<()> {
        outputs
            .stage(&dir.join(name), &bytes)
            .with_context(|| format!("--export-inputs `{}`", dir.display()))
    };
    stage("color.exr", encode_exr(&frame.color, None)?)?;
    stage(
        "depth.exr",
        encode_exr_channels(w, h, "depth", vec![("Z", frame.depth.clone())])?,
    )?;
    let normals = LinearImage {
        width: w,
        height: h,
        data: frame.normals.clone(),
    };
    stage("normals.exr", encode_exr(&normals, None)?)?;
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
    stage("camera.toml", toml.into_bytes())?;
    let d = dir.display();
    stage(
        "composite-command.txt",
        format!(
            "aresky composite --color {d}/color.exr --depth {d}/depth.exr --camera {d}/camera.toml --atmosphere {} --orders {} --resolution {} --sun {:e},{:e},{:e} -o out.exr\n",
            atmosphere.atmosphere, atmosphere.orders, atmosphere.resolution, sun.x, sun.y, sun.z
        )
        .into_bytes(),
    )?;
    Ok(())
}

fn load_scene(name: &str) -> Result<Scene> {
    let path = Path::new(name);
    if name.ends_with(".toml") || path.exists() {
        let text = std::fs::read_to_string(path)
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

/// Frame `i` of `n` of the scene (the sequence's values interpolated).
pub fn frame_of(scene: &Scene, i: usize, n: usize) -> Result<(SceneCamera, SunSpec)> {
    let f = if n > 1 {
        i as f64 / (n - 1) as f64
    } else {
        0.0
    };
    let mut camera = scene.camera;
    let mut sun = scene.sun.clone();
    let Some(q) = &scene.sequence else {
        return Ok((camera, sun));
    };
    let lerp = |a: f64, b: Option<f64>| b.map_or(a, |b| a + (b - a) * f);
    camera.altitude_m = lerp(camera.altitude_m, q.camera_altitude_end_m);
    camera.heading_deg = lerp(camera.heading_deg, q.camera_heading_end_deg);
    camera.pitch_deg = lerp(camera.pitch_deg, q.camera_pitch_end_deg);
    camera.latitude_deg = lerp(camera.latitude_deg, q.camera_latitude_end_deg);
    camera.longitude_deg = lerp(camera.longitude_deg, q.camera_longitude_end_deg);
    sun = match sun {
        SunSpec::Local {
            azimuth_deg,
            elevation_deg,
        } => SunSpec::Local {
            azimuth_deg: lerp(azimuth_deg, q.sun_azimuth_end_deg),
            elevation_deg: lerp(elevation_deg, q.sun_elevation_end_deg),
        },
        SunSpec::Dated { utc, site, earth } => {
            let utc = match &q.utc_end {
                None => utc,
                Some(end) => {
                    let (a, b) = (UtcTime::parse(&utc)?, UtcTime::parse(end)?);
                    let span = b.seconds_since(&a);
                    a.plus_seconds(span * f).to_iso()
                }
            };
            SunSpec::Dated { utc, site, earth }
        }
    };
    Ok((camera, sun))
}

/// Sun direction in the planet frame and the solar irradiance factor.
pub fn sun_direction(sun: &SunSpec, camera: &PlacedCamera) -> Result<(DVec3, f64)> {
    Ok(match sun {
        SunSpec::Local {
            azimuth_deg,
            elevation_deg,
        } => {
            let (a, e) = (azimuth_deg.to_radians(), elevation_deg.to_radians());
            let d = camera.east * (a.sin() * e.cos())
                + camera.north * (a.cos() * e.cos())
                + camera.up * e.sin();
            (d, 1.0)
        }
        SunSpec::Dated { utc, site, earth } => {
            let t = UtcTime::parse(utc)?;
            let (lat, lon) = parse_site(site)?;
            let (s, factor) = if *earth {
                let e = EarthSun::at(&t);
                (e.sun_at(lat, lon), e.irradiance_factor())
            } else {
                let o = MarsOrbit::at(&t);
                (o.sun_at(lat, lon), o.irradiance_factor())
            };
            let up = direction(lat, lon);
            let (east, north) = tangent_basis(up);
            let [x, y, z] = s.direction_enu();
            (east * x + north * y + up * z, factor)
        }
    })
}

enum Pass {
    Cpu,
    Gpu(Box<GpuPass>),
}

struct GpuPass {
    ctx: aresky_gpu::GpuContext,
    pass: aresky_gpu::AtmospherePass,
}

fn choose_device(device: Device, model: &AtmosphereModel) -> Result<Pass> {
    if device == Device::Cpu {
        eprintln!(
            "aresky: atmosphere pass on the CPU ({} threads)",
            rayon::current_num_threads()
        );
        return Ok(Pass::Cpu);
    }
    match aresky_gpu::GpuContext::new() {
        Ok(ctx) => {
            let is_cpu_driver = ctx.adapter_info.device_type == aresky_gpu::wgpu::DeviceType::Cpu;
            if device == Device::Auto && is_cpu_driver {
                eprintln!(
                    "aresky: atmosphere pass on the CPU ({} threads); the only adapter, {}, is a CPU driver (slower than the CPU path)",
                    rayon::current_num_threads(),
                    ctx.describe()
                );
                return Ok(Pass::Cpu);
            }
            eprintln!("aresky: atmosphere pass on the GPU: {}", ctx.describe());
            let atmosphere = aresky_gpu::GpuAtmosphere::upload(&ctx.device, &ctx.queue, model)?;
            let pass = aresky_gpu::AtmospherePass::new(
                &ctx.device,
                &atmosphere,
                aresky_gpu::PassConfig::default(),
            )?;
            Ok(Pass::Gpu(Box::new(GpuPass { ctx, pass })))
        }
        Err(e) if device == Device::Auto => {
            eprintln!(
                "aresky: atmosphere pass on the CPU ({} threads): {e}",
                rayon::current_num_threads()
            );
            Ok(Pass::Cpu)
        }
        Err(e) => bail!("--device gpu: {e}"),
    }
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
        if dir.exists() && !dir.is_dir() {
            bail!("--export-inputs `{}`: is not a folder", dir.display());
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
    let tone = ToneMapper::parse(&scene.tone_mapper).expect("validated");

    let (atmosphere, model) = load_model(&scene, &args)?;
    let radius = model.params.bottom_radius_m;
    let pass = choose_device(args.device, &model)?;

    let mut cached: Option<(
        ([f64; 3], f64),
        aresky_scene::terrain::ProceduralTerrain,
        Heightfield,
    )> = None;
    for i in (0..frames).filter(|i| i % shards == shard) {
        // One frame; in a sequence its errors say which frame failed.
        let mut render_frame = || -> Result<()> {
            let (scene_camera, sun_spec) = frame_of(&scene, i, frames)?;
            let started = std::time::Instant::now();
            let site = direction(scene_camera.latitude_deg, scene_camera.longitude_deg);
            let clearance = match scene_camera.altitude_reference {
                aresky_scene::AltitudeReference::Terrain => scene_camera.altitude_m,
                aresky_scene::AltitudeReference::Datum => scene_camera.altitude_m.abs().max(1.0),
            };
            let spacing = (clearance * 0.25).max(0.25);
            // A sequence whose camera stays put reuses its terrain.
            let key = (site.to_array(), spacing);
            if cached.as_ref().is_none_or(|(k, _, _)| *k != key) {
                let terrain = scene.terrain(radius, site)?;
                let hf = Heightfield::new(&terrain, site, spacing, 3.0e6);
                cached = Some((key, terrain, hf));
            }
            let (_, terrain, hf) = cached.as_ref().expect("just set");
            let heightfield_s = started.elapsed().as_secs_f64();
            let ground = hf.height(site);
            if scene_camera.altitude_reference == aresky_scene::AltitudeReference::Datum
                && scene_camera.altitude_m <= ground
            {
                bail!(
                    "scene `{}`: camera.altitude_m {} m (above the datum) is below the terrain there ({ground:.1} m)",
                    scene.name,
                    scene_camera.altitude_m
                );
            }
            let camera = scene_camera.place(radius, ground);
            let (sun, solar_scale) = sun_direction(&sun_spec, &camera)?;
            let shading = if scene.albedo_mode {
                Shading::Albedo
            } else {
                Shading::Lit
            };
            let lighting = aresky_scene::Lighting {
                sun,
                sun_irradiance: model.params.solar_irradiance * solar_scale,
                shading,
            };
            let settings = CompositeSettings {
                exposure: 1.0,
                surface: if scene.albedo_mode {
                    SurfaceMode::Albedo
                } else {
                    SurfaceMode::LitColor
                },
                sun_disc: scene.sun_disc,
                solar_scale,
                ..CompositeSettings::new(sun)
            };
            let wants_buffers = args.exr.is_some() || args.export_inputs.is_some();
            let ((image, terrain_s), frame) = draw(
                &pass,
                &model,
                (hf, terrain),
                &camera,
                &lighting,
                &settings,
                wants_buffers,
            )?;
            let total_s = started.elapsed().as_secs_f64();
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
            let srgb = to_srgb8(&image, scene.exposure as f32, tone);
            outputs
                .stage(&png, &encode_png(w, h, &srgb)?)
                .context("--output")?;
            if let (Some(exr), Some(frame)) = (&exr, &frame) {
                outputs
                    .stage(exr, &encode_exr(&image, Some(&frame.distance_m))?)
                    .context("--exr")?;
            }
            if let (Some(dir), Some(frame)) = (&args.export_inputs, &frame) {
                export_inputs(&mut outputs, dir, frame, &camera, sun, &atmosphere)?;
            }
            outputs.commit()?;
            eprintln!(
                "aresky: wrote {} ({w}×{h}; heightfield {heightfield_s:.2} s, terrain {:.2} s, atmosphere {:.2} s)",
                png.display(),
                terrain_s,
                total_s - heightfield_s - terrain_s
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

/// The atmosphere's parameters (with the scene's dust override) and tables.
fn load_model(scene: &Scene, args: &RenderArgs) -> Result<(AtmosphereArgs, AtmosphereModel)> {
    let atmosphere = AtmosphereArgs {
        atmosphere: scene.atmosphere.clone(),
        orders: match scene.orders {
            Orders::Auto => "auto".into(),
            Orders::Fixed(n) => n.to_string(),
        },
        resolution: args.resolution.clone(),
        no_cache: args.no_cache,
    };
    let mut params = atmosphere
        .params()
        .with_context(|| format!("scene `{}`: atmosphere", scene.name))?;
    if let Some(tau) = scene.dust_optical_depth {
        if params.dust.is_none() {
            bail!(
                "scene `{}`: dust_optical_depth is set but atmosphere `{}` has no [dust]",
                scene.name,
                scene.atmosphere
            );
        }
        params = params.with_dust_optical_depth(tau);
    }
    let settings = atmosphere.settings()?;
    let tables = atmosphere.tables(&params, &settings)?;
    Ok((atmosphere, AtmosphereModel::new(params, tables)))
}

/// One frame: the terrain, then the atmosphere over it, on the chosen
/// device. Returns (the image, seconds spent on the terrain) and, on the
/// CPU or if `wants_buffers`, the renderer's own buffers.
#[allow(clippy::type_complexity)]
fn draw(
    pass: &Pass,
    model: &AtmosphereModel,
    (hf, terrain): (&Heightfield, &aresky_scene::terrain::ProceduralTerrain),
    camera: &PlacedCamera,
    lighting: &aresky_scene::Lighting,
    settings: &CompositeSettings,
    wants_buffers: bool,
) -> Result<((LinearImage, f64), Option<aresky_scene::RenderedFrame>)> {
    let started = std::time::Instant::now();
    let planet = PlanetFrame {
        center: DVec3::ZERO,
        orientation: DQuat::IDENTITY,
        metres_per_unit: 1.0,
    };
    match pass {
        Pass::Cpu => {
            let (w, h) = (camera.width, camera.height);
            let bar = ProgressBar::new((w + h) as u64);
            bar.set_style(
                ProgressStyle::with_template("{spinner} render [{bar:30}] {percent} % ({elapsed})")
                    .expect("valid template")
                    .progress_chars("=> "),
            );
            let frame = aresky_scene::render(hf, terrain, camera, lighting, &|| bar.inc(1));
            bar.finish_and_clear();
            if let Some(i) = frame.depth.iter().position(|d| !d.is_finite()) {
                bail!(
                    "the camera ({:.2} m above the datum) is inside the terrain: the view ray of pixel ({}, {}) starts below the surface",
                    camera.eye.length() - model.params.bottom_radius_m,
                    i % w,
                    i / w
                );
            }
            let terrain_s = started.elapsed().as_secs_f64();
            let image = composite(
                model,
                &camera.frame,
                &planet,
                settings,
                &Inputs {
                    color: &frame.color,
                    depth: &frame.depth,
                    normals: Some(&frame.normals),
                },
            )?;
            Ok(((image, terrain_s), Some(frame)))
        }
        Pass::Gpu(g) => {
            // Terrain rasterised on the GPU, its targets read by the pass.
            let mesh = aresky_scene::raster::build_mesh(hf, terrain, camera, lighting);
            let targets = aresky_scene::raster::render_gpu(&g.ctx, &mesh, camera);
            g.ctx.wait()?;
            let terrain_s = started.elapsed().as_secs_f64();
            let image = gpu_composite(g, &targets, camera, &planet, settings)?;
            let frame = if wants_buffers {
                Some(aresky_scene::raster::read_back(&g.ctx, &targets)?)
            } else {
                None
            };
            Ok(((image, terrain_s), frame))
        }
    }
}

fn gpu_composite(
    g: &GpuPass,
    targets: &aresky_scene::raster::GpuTerrainFrame,
    camera: &PlacedCamera,
    planet: &PlanetFrame,
    settings: &CompositeSettings,
) -> Result<LinearImage> {
    use aresky_gpu::transfer::{output_texture, read_image};
    let (device, queue) = (&g.ctx.device, &g.ctx.queue);
    let size = targets.color.size();
    let out = output_texture(device, size.width, size.height);
    let mut encoder = device.create_command_encoder(&Default::default());
    g.pass.encode(
        &mut encoder,
        &aresky_gpu::PassInputs {
            color: &targets.color,
            depth: &targets.depth,
            normals: Some(&targets.normals),
            camera: camera.frame,
            planet: *planet,
            settings: *settings,
        },
        &out.create_view(&Default::default()),
    )?;
    queue.submit([encoder.finish()]);
    Ok(read_image(device, queue, &out)?)
}
