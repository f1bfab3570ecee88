//! One frame: the scene's terrain around the camera, the renderer's
//! buffers, then the atmosphere over them.

use crate::backend::Backend;
use crate::{Error, Result};
use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_composite::{composite, CompositeSettings, Inputs, SurfaceMode};
use aresky_frame::gpu::transfer::{output_texture, read_image};
use aresky_frame::LinearImage;
use aresky_scene::clipmap::gpu::{GpuClipmap, TerrainDraw};
use aresky_scene::clipmap::{Clipmap, Sources};
use aresky_scene::raster::GpuTerrainFrame;
use aresky_scene::shadows::SunShadows;
use aresky_scene::terrain::{direction, ProceduralTerrain};
use aresky_scene::{
    AltitudeReference, Heightfield, Lighting, PlacedCamera, RenderedFrame, Scene, SceneCamera,
    Shading, SunSpec,
};
use glam::DVec3;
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

/// The heightfield's finest spacing for `camera`, m: a quarter of its
/// clearance (finer is invisible, coarser shows facets at grazing angles).
pub fn terrain_spacing_m(camera: &SceneCamera) -> f64 {
    let clearance = match camera.altitude_reference {
        AltitudeReference::Terrain => camera.altitude_m,
        AltitudeReference::Datum => camera.altitude_m.abs().max(1.0),
    };
    (clearance * 0.25).max(0.25)
}

/// The heightfield of `terrain` centred under `camera`, levels out to
/// 3,000 km.
pub fn heightfield_around(terrain: &ProceduralTerrain, camera: &SceneCamera) -> Heightfield {
    let site = direction(camera.latitude_deg, camera.longitude_deg);
    Heightfield::new(terrain, site, terrain_spacing_m(camera), 3.0e6)
}

/// The clipmap `render` draws for `camera` (placed over ground `ground_m`
/// high) under `lighting`: heights and albedo from `terrain`, shadows from
/// `render`'s [`SunShadows`] on `hf` (in the lit colour, or as the sun's
/// visibility for the pass to light albedo with).
pub fn clipmap_for(
    hf: &Heightfield,
    terrain: &ProceduralTerrain,
    camera: &PlacedCamera,
    lighting: &Lighting,
    ground_m: f64,
) -> Clipmap {
    let shadows = SunShadows::new(hf, lighting.sun);
    let src = Sources {
        terrain,
        shadows: Some((hf, &shadows)),
    };
    Clipmap::for_camera(camera, ground_m, src)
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
/// terrain around the camera while the camera stays put.
pub struct FramePipeline {
    pub model: AtmosphereModel,
    pub backend: Backend,
    /// (site, spacing) → the terrain and its heightfield.
    terrain: Option<(([f64; 3], f64), ProceduralTerrain, Heightfield)>,
}

impl FramePipeline {
    pub fn new(model: AtmosphereModel, backend: Backend) -> Self {
        FramePipeline {
            model,
            backend,
            terrain: None,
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
        self.terrain = Some((key, terrain, hf));
        Ok(())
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
        let (_, terrain, hf) = self.terrain.as_ref().expect("just built");
        let heightfield_s = started.elapsed().as_secs_f64();
        let ground = hf.height(direction(camera.latitude_deg, camera.longitude_deg));
        if camera.altitude_reference == AltitudeReference::Datum && camera.altitude_m <= ground {
            return Err(Error::Input(format!(
                "scene `{}`: camera.altitude_m {} m (above the datum) is below the terrain there ({ground:.1} m)",
                scene.name, camera.altitude_m
            )));
        }
        let placed = camera.place(self.model.datum_radius_m, ground);
        let (sun, solar_scale) = sun.direction(&placed)?;
        let (lighting, settings) =
            scene_light(scene, sun, solar_scale, self.model.params.solar_irradiance);
        let terrain_started = Instant::now();
        let (image, buffers, terrain_s) = match &self.backend {
            Backend::Cpu => {
                let frame = aresky_scene::render(hf, terrain, &placed, &lighting, on_line);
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
                let map = clipmap_for(hf, terrain, &placed, &lighting, ground);
                let gpu_map = GpuClipmap::new(device, queue, &map);
                let terrain_s = terrain_started.elapsed().as_secs_f64();
                let targets =
                    GpuTerrainFrame::new(device, placed.width as u32, placed.height as u32);
                let out = output_texture(device, placed.width as u32, placed.height as u32);
                let mut encoder = device.create_command_encoder(&Default::default());
                g.encode_frame(
                    &mut encoder,
                    &TerrainDraw {
                        gpu: &gpu_map,
                        map: &map,
                        lighting: &lighting,
                    },
                    &placed,
                    &settings,
                    &targets,
                    &out.create_view(&Default::default()),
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
