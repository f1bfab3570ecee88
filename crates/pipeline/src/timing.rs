//! Where a GPU frame's time goes, for the benchmark, the timings example
//! and `scripts/gpu-timings.sh`: a scene's terrain drawn and the
//! atmosphere put over it at a given size, then the tone map, with GPU
//! timestamps around each part where the adapter has them.

use crate::backend::GpuBackend;
use crate::{Error, Result};
use aresky_composite::CompositeSettings;
use aresky_frame::gpu::display::{display_texture, DisplayOp, DisplayPass};
use aresky_frame::gpu::timing::GpuTimer;
use aresky_frame::gpu::transfer::output_texture;
use aresky_frame::tonemap::{Quantise, ToneMapper};
use aresky_frame::wgpu;
use aresky_scene::clipmap::gpu::{GpuClipmap, TerrainDraw};
use aresky_scene::clipmap::Clipmap;
use aresky_scene::raster::GpuTerrainFrame;
use aresky_scene::terrain::direction;
use aresky_scene::{Scene, SceneCamera};
use std::sync::Arc;
use std::time::Instant;

/// Milliseconds of one frame's parts (GPU timestamps; `None` where the
/// adapter has none) and of the whole frame, submitted and waited for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameTimes {
    pub terrain_ms: Option<f64>,
    pub pass_ms: Option<f64>,
    pub tone_map_ms: Option<f64>,
    pub wall_ms: f64,
}

/// A scene ready to draw on the GPU: its terrain clipmap (computed once)
/// and the camera and light of its first frame.
pub struct GpuScene {
    pub backend: GpuBackend,
    map: Clipmap,
    gpu_map: GpuClipmap,
    lighting: aresky_scene::Lighting,
    camera: SceneCamera,
    /// The planet's datum radius, m: the terrain's (the atmosphere's
    /// tables may start at the site's ground instead).
    radius_m: f64,
    ground_m: f64,
    settings: CompositeSettings,
    display: DisplayPass,
    timers: Option<[GpuTimer; 3]>,
    exposure: f32,
    mapper: ToneMapper,
}

impl GpuScene {
    /// The scene's first frame over a planet of datum radius `radius_m`.
    pub fn new(
        backend: GpuBackend,
        scene: &Scene,
        radius_m: f64,
        solar_irradiance: glam::DVec3,
    ) -> Result<Self> {
        let camera = scene.camera;
        let site = direction(camera.latitude_deg, camera.longitude_deg);
        let terrain = Arc::new(scene.terrain(radius_m, site)?);
        let hf = Arc::new(crate::heightfield_around(&terrain, &camera));
        let (placed, ground_m) = crate::place_camera(&hf, &camera, radius_m, &scene.name)?;
        let (sun, solar_scale) = scene.sun.direction(&placed)?;
        let (lighting, settings) = crate::scene_light(scene, sun, solar_scale, solar_irradiance);
        let map =
            crate::TerrainSources::new(terrain, hf, camera, lighting).clipmap(&placed, ground_m);
        let ctx = &backend.ctx;
        let gpu_map = GpuClipmap::new(&ctx.device, &ctx.queue, &map);
        let timers = [GpuTimer::new(ctx), GpuTimer::new(ctx), GpuTimer::new(ctx)];
        let timers = match timers {
            [Some(a), Some(b), Some(c)] if a.inside_encoders => Some([a, b, c]),
            _ => None,
        };
        Ok(GpuScene {
            display: DisplayPass::new(&ctx.device, wgpu::TextureFormat::Rgba8Unorm),
            mapper: ToneMapper::parse(&scene.tone_mapper).unwrap_or(ToneMapper::Exponential),
            exposure: scene.exposure as f32,
            backend,
            map,
            gpu_map,
            lighting,
            camera,
            radius_m,
            ground_m,
            settings,
            timers,
        })
    }

    /// Draws `frames` frames of `width` × `height` (after one to warm up)
    /// and returns each one's times.
    pub fn time_frames(&self, width: u32, height: u32, frames: usize) -> Result<Vec<FrameTimes>> {
        let ctx = &self.backend.ctx;
        let radius = self.radius_m;
        let camera = SceneCamera {
            width: width as usize,
            height: height as usize,
            ..self.camera
        };
        let placed = camera.place(radius, self.ground_m);
        let targets = GpuTerrainFrame::new(&ctx.device, width, height);
        let hdr = output_texture(&ctx.device, width, height);
        let display = display_texture(&ctx.device, width, height);
        let (hdr_view, display_view) = (
            hdr.create_view(&Default::default()),
            display.create_view(&Default::default()),
        );
        let mut out = Vec::with_capacity(frames);
        for i in 0..=frames {
            let started = Instant::now();
            let mut encoder = ctx.device.create_command_encoder(&Default::default());
            let timers = self.timers.as_ref();
            self.backend.encode_frame_timed(
                &mut encoder,
                &TerrainDraw {
                    gpu: &self.gpu_map,
                    map: &self.map,
                    lighting: &self.lighting,
                },
                &placed,
                &self.settings,
                &targets,
                &hdr_view,
                timers.map(|[a, b, _]| (a, b)),
            )?;
            if let Some([_, _, t]) = timers {
                t.write(&mut encoder, 0);
            }
            self.display.encode(
                &ctx.device,
                &mut encoder,
                DisplayOp::ToneMap {
                    exposure: self.exposure,
                    mapper: self.mapper,
                    quantise: Quantise::Triangular,
                },
                &hdr,
                &display_view,
                (width, height),
            );
            if let Some([_, _, t]) = timers {
                t.write(&mut encoder, 1);
                t.resolve(&mut encoder);
            }
            ctx.queue.submit([encoder.finish()]);
            ctx.wait()?;
            let wall_ms = 1e3 * started.elapsed().as_secs_f64();
            let read = |t: &GpuTimer| t.read_ms(&ctx.device).map_err(Error::from);
            let times = match timers {
                Some([a, b, c]) => FrameTimes {
                    terrain_ms: Some(read(a)?),
                    pass_ms: Some(read(b)?),
                    tone_map_ms: Some(read(c)?),
                    wall_ms,
                },
                None => FrameTimes {
                    terrain_ms: None,
                    pass_ms: None,
                    tone_map_ms: None,
                    wall_ms,
                },
            };
            if i > 0 {
                out.push(times);
            }
        }
        Ok(out)
    }
}

/// The median of `values` (NaN for none).
pub fn median(mut values: Vec<f64>) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}
