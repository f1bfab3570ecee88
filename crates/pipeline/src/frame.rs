//! One frame: the scene's terrain around the camera, the renderer's
//! buffers, then the atmosphere over them.

use crate::backend::{Backend, GpuBackend};
use crate::terrain::{heightfield_around, place_camera, terrain_spacing_m, TerrainSources};
use crate::{Error, Result};
use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_composite::{composite, CompositeSettings, Inputs, SurfaceMode};
use aresky_frame::gpu::timing::GpuTimer;
use aresky_frame::gpu::transfer::{output_texture, read_image};
use aresky_frame::wgpu;
use aresky_frame::LinearImage;
use aresky_scene::clipmap::gpu::{GpuClipmap, TerrainDraw};
use aresky_scene::raster::GpuTerrainFrame;
use aresky_scene::terrain::{direction, ProceduralTerrain};
use aresky_scene::{
    Heightfield, Lighting, PlacedCamera, RenderedFrame, Scene, SceneCamera, Shading, SunSpec,
};
use glam::DVec3;
use std::sync::Arc;
use std::time::Instant;

/// Where the time of a frame went (CPU clock, seconds).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FrameTimings {
    /// The heightfield around the camera (0 when it was reused).
    pub heightfield_s: f64,
    /// The terrain: ray marched on the CPU; on the GPU, its clipmap
    /// computed and uploaded (it is drawn in the atmosphere's submission).
    pub terrain_s: f64,
    /// The atmosphere over it (on the GPU with the raster), with the
    /// read-back of the image.
    pub atmosphere_s: f64,
}

/// A rendered frame, linear radiance (W m⁻² sr⁻¹ nm⁻¹) per channel.
pub struct Frame {
    pub image: LinearImage,
    /// The renderer's own buffers (colour without the atmosphere, depth,
    /// normals, distance): on the CPU always, on the GPU when asked for.
    pub buffers: Option<RenderedFrame>,
    pub camera: PlacedCamera,
    /// Unit direction to the sun, planet frame.
    pub sun: DVec3,
    /// The solar irradiance factor of the date (1 for a local sun).
    pub solar_scale: f64,
    pub timings: FrameTimings,
}

/// The terrain's light and the pass's settings for a frame of `scene`: the
/// sun (unit, planet frame), the solar irradiance factor of the date and
/// the atmosphere's solar irradiance (W m⁻² nm⁻¹). The scene's surface mode
/// decides both: lit colour (the unattenuated sun, terrain shadows) or
/// albedo + normals for the pass to light.
pub fn scene_light(
    scene: &Scene,
    sun: DVec3,
    solar_scale: f64,
    solar_irradiance: DVec3,
) -> (Lighting, CompositeSettings) {
    let (shading, surface) = if scene.albedo_mode {
        (Shading::Albedo, SurfaceMode::Albedo)
    } else {
        (Shading::Lit, SurfaceMode::LitColor)
    };
    let lighting = Lighting {
        sun,
        sun_irradiance: solar_irradiance * solar_scale,
        shading,
    };
    let settings = CompositeSettings {
        exposure: 1.0,
        surface,
        sun_disc: scene.sun_disc,
        solar_scale,
        ..CompositeSettings::new(sun)
    };
    (lighting, settings)
}

/// Renders frames of scenes over one atmosphere on one backend, keeping the
/// terrain around the camera while the camera stays put. `render` draws
/// whole frames with [`Self::render`]; the view keeps its terrain on the
/// GPU between frames, updated as the camera moves, and records each frame
/// with [`Self::encode_gpu_frame`], which `render`'s GPU frames go through
/// too.
pub struct FramePipeline {
    pub model: AtmosphereModel,
    pub backend: Backend,
    /// (site, spacing) → the terrain and its heightfield.
    terrain: Option<TerrainKept>,
}

type TerrainKept = (([f64; 3], f64), Arc<ProceduralTerrain>, Arc<Heightfield>);

impl FramePipeline {
    pub fn new(model: AtmosphereModel, backend: Backend) -> Self {
        FramePipeline {
            model,
            backend,
            terrain: None,
        }
    }

    /// The GPU backend, if this is one.
    pub fn gpu(&self) -> Option<&GpuBackend> {
        match &self.backend {
            Backend::Gpu(g) => Some(g),
            Backend::Cpu => None,
        }
    }

    pub fn gpu_mut(&mut self) -> Option<&mut GpuBackend> {
        match &mut self.backend {
            Backend::Gpu(g) => Some(g),
            Backend::Cpu => None,
        }
    }

    /// Drops the terrain kept from the last frame: the next one builds its
    /// heightfield again (a whole frame's cost, as a benchmark measures it).
    pub fn forget_terrain(&mut self) {
        self.terrain = None;
    }

    /// The heightfield and terrain around `camera`, reused when the site and
    /// the resolution are the same as the last frame's.
    fn terrain_for(&mut self, scene: &Scene, camera: &SceneCamera) -> Result<()> {
        let site = direction(camera.latitude_deg, camera.longitude_deg);
        let spacing = terrain_spacing_m(camera);
        let key = (site.to_array(), spacing);
        if self.terrain.as_ref().is_some_and(|(k, _, _)| *k == key) {
            return Ok(());
        }
        let terrain = scene.terrain(self.model.datum_radius_m, site)?;
        let hf = heightfield_around(&terrain, camera);
        self.terrain = Some((key, Arc::new(terrain), Arc::new(hf)));
        Ok(())
    }

    /// The terrain's light and the pass's settings for a frame of `scene`
    /// under `sun` (unit, planet frame) at the date's `solar_scale`.
    pub fn light(
        &self,
        scene: &Scene,
        sun: DVec3,
        solar_scale: f64,
    ) -> (Lighting, CompositeSettings) {
        scene_light(scene, sun, solar_scale, self.model.params.solar_irradiance)
    }

    /// Records a frame of `scene` on the GPU: `terrain` drawn into
    /// `targets` as `camera` sees it under `sun`, then the atmosphere over
    /// it into `output` (an rgba32float view of the targets' size), with
    /// GPU timestamps around both parts where `timers` are given. An error
    /// on the CPU backend.
    #[allow(clippy::too_many_arguments)]
    pub fn encode_gpu_frame(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        scene: &Scene,
        terrain: &TerrainDraw,
        camera: &PlacedCamera,
        (sun, solar_scale): (DVec3, f64),
        targets: &GpuTerrainFrame,
        output: &wgpu::TextureView,
        timers: Option<(&GpuTimer, &GpuTimer)>,
    ) -> Result<()> {
        let Backend::Gpu(g) = &self.backend else {
            return Err(Error::Input(
                "a GPU frame needs the GPU backend".to_string(),
            ));
        };
        let settings = self.light(scene, sun, solar_scale).1;
        g.encode_frame_timed(encoder, terrain, camera, &settings, targets, output, timers)
    }

    /// Frame of `scene` seen from `camera` under `sun`. `wants_buffers`: also
    /// read the renderer's buffers back from the GPU. `on_line` is called
    /// per image line and column marched on the CPU (a progress bar).
    pub fn render(
        &mut self,
        scene: &Scene,
        camera: &SceneCamera,
        sun: &SunSpec,
        wants_buffers: bool,
        on_line: &(dyn Fn() + Sync),
    ) -> Result<Frame> {
        let started = Instant::now();
        self.terrain_for(scene, camera)?;
        let (_, terrain, hf) = self.terrain.clone().expect("just built");
        let heightfield_s = started.elapsed().as_secs_f64();
        let (placed, ground) = place_camera(&hf, camera, self.model.datum_radius_m, &scene.name)?;
        let (sun, solar_scale) = sun.direction(&placed)?;
        let (lighting, settings) = self.light(scene, sun, solar_scale);
        let terrain_started = Instant::now();
        let (image, buffers, terrain_s) = match &self.backend {
            Backend::Cpu => {
                let frame = aresky_scene::render(&hf, &terrain, &placed, &lighting, on_line);
                if let Some(i) = frame.depth.iter().position(|d| !d.is_finite()) {
                    return Err(Error::Input(format!(
                        "the camera ({:.2} m above the datum) is inside the terrain: the view ray of pixel ({}, {}) starts below the surface",
                        placed.eye.length() - self.model.datum_radius_m,
                        i % placed.width,
                        i / placed.width
                    )));
                }
                let terrain_s = terrain_started.elapsed().as_secs_f64();
                let image = composite(
                    &self.model,
                    &placed.frame,
                    &crate::planet::PLANET,
                    &settings,
                    &Inputs {
                        color: &frame.color,
                        depth: &frame.depth,
                        normals: Some(&frame.normals),
                        sun_visibility: Some(&frame.sun_visibility),
                    },
                )?;
                (image, Some(frame), terrain_s)
            }
            Backend::Gpu(g) => {
                let (device, queue) = (&g.ctx.device, &g.ctx.queue);
                let src = TerrainSources::new(terrain, hf, *camera, lighting);
                let map = src.clipmap(&placed, ground);
                let gpu_map = GpuClipmap::new(device, queue, &map);
                let terrain_s = terrain_started.elapsed().as_secs_f64();
                let targets =
                    GpuTerrainFrame::new(device, placed.width as u32, placed.height as u32);
                let out = output_texture(device, placed.width as u32, placed.height as u32);
                let mut encoder = device.create_command_encoder(&Default::default());
                self.encode_gpu_frame(
                    &mut encoder,
                    scene,
                    &TerrainDraw {
                        gpu: &gpu_map,
                        map: &map,
                        lighting: &src.lighting,
                    },
                    &placed,
                    (sun, solar_scale),
                    &targets,
                    &out.create_view(&Default::default()),
                    None,
                )?;
                queue.submit([encoder.finish()]);
                let image = read_image(device, queue, &out)?;
                let buffers = if wants_buffers {
                    Some(aresky_scene::raster::read_back(&g.ctx, &targets)?)
                } else {
                    None
                };
                (image, buffers, terrain_s)
            }
        };
        let total_s = started.elapsed().as_secs_f64();
        Ok(Frame {
            image,
            buffers,
            camera: placed,
            sun,
            solar_scale,
            timings: FrameTimings {
                heightfield_s,
                terrain_s,
                atmosphere_s: total_s - heightfield_s - terrain_s,
            },
        })
    }
}
