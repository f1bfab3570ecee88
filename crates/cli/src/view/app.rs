//! The view's window and frame loop (winit 0.30): a swapchain on the
//! window, the clipmap terrain and the atmosphere pass of
//! `aresky-pipeline`, the GPU tone map into an 8-bit display image, egui
//! over it, and a blit to the swapchain. Nothing is rebuilt on the CPU per
//! frame: a worker computes the samples that enter the clipmap's levels as
//! the camera moves (uploaded where they go), new lit fractions when the
//! sun moves, and tables (GPU) when the atmosphere or τ changes.

use super::flight::{Flight, Stick};
use super::jobs::{self, Job, TablesKey, TablesUpdate, TerrainUpdate};
use super::script::{Script, Step};
use super::ui::{Controls, Hud, SunMode};
use super::Session;
use aresky_pipeline::{place_over, TerrainSources};

mod draw;
mod meter;
use anyhow::{anyhow, bail, Context, Result};
use aresky_frame::gpu::display::{display_texture, DisplayPass};
use aresky_frame::gpu::timing::GpuTimer;
use aresky_frame::gpu::transfer::output_texture;
use aresky_frame::wgpu;
use aresky_gpu::GpuPrecomputer;
use aresky_pipeline::{Backend, FramePipeline, GpuBackend};
use aresky_scene::clipmap::gpu::GpuClipmap;
use aresky_scene::clipmap::Clipmap;
use aresky_scene::raster::GpuTerrainFrame;
use aresky_scene::terrain::direction;
use aresky_scene::{PlacedCamera, SunSpec};
use glam::DVec3;
use meter::Meter;
use std::collections::HashSet;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;
use winit::application::ApplicationHandler;
use winit::event::{DeviceEvent, ElementState, MouseButton, WindowEvent};
use winit::event_loop::ActiveEventLoop;
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::{Window, WindowId};

/// The frame time the dynamic resolution aims at on a CPU driver, s.
const TARGET_FRAME_S: f64 = 0.2;
/// The camera may move this fraction of the heightfield's finest level's
/// half extent, or change its height by this factor, before the
/// heightfield (shadows, ground height) is re-centred under it.
const RECENTRE_FRACTION: f64 = 0.2;
const RESCALE_FACTOR: f64 = 2.0;
/// Auto exposure: the grey the log-average radiance is exposed to, and how
/// fast the exposure follows (e-folding time, s).
const MIDDLE_GREY: f64 = 0.18;
const ADAPTATION_S: f64 = 0.5;
/// A lit terrain is relit when the sun has moved this far, radians.
const RELIGHT_RAD: f64 = 0.004;

/// The textures of one frame at the internal resolution, and the display
/// image at the window's.
struct Targets {
    terrain: GpuTerrainFrame,
    hdr: wgpu::Texture,
    display: wgpu::Texture,
    internal: (u32, u32),
    window: (u32, u32),
}

/// The terrain on screen: what its samples come from, the CPU copy of the
/// clipmap and the clipmap on the GPU.
struct Terrain {
    src: TerrainSources,
    map: Clipmap,
    gpu: GpuClipmap,
}

/// Everything that exists once the window does.
struct Viewer {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    surface_view_format: wgpu::TextureFormat,
    /// The model and the GPU backend (`render`'s frame pipeline: every
    /// frame is recorded by `FramePipeline::encode_gpu_frame`).
    pipeline: FramePipeline,
    /// The GPU order chain (none on a CPU driver, where the CPU's is used).
    precomputer: Option<Arc<GpuPrecomputer>>,
    to_display: DisplayPass,
    to_surface: DisplayPass,
    meter: Meter,
    egui_state: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
    timers: Option<(GpuTimer, GpuTimer)>,
    targets: Option<Targets>,
    terrain: Terrain,
    terrain_job: Option<Job<(TerrainUpdate, f64)>>,
    tables_job: Option<Job<TablesUpdate>>,
    /// What the tables on screen are of.
    tables_key: TablesKey,
    controls: Controls,
    utc_text: String,
    file_text: String,
    flight: Flight,
    keys: HashSet<KeyCode>,
    looking: bool,
    /// The panel toggled off (Tab).
    ui_hidden: bool,
    render_scale: f64,
    is_cpu_driver: bool,
    hud: Hud,
    last_frame: Instant,
    last_precompute_s: Option<f64>,
    last_terrain_s: Option<f64>,
    /// The last thing that went wrong that the view survived (HUD).
    problem: Option<String>,
    script: Option<ScriptRun>,
    /// Per frame: wall-clock ms (CPU, submitted and presented) and the GPU
    /// terrain and pass ms where timestamps exist; printed after a script.
    frame_log: Vec<(f64, Option<(f64, f64)>)>,
    frames_drawn: u64,
}

struct ScriptRun {
    script: Script,
    step: usize,
    /// Frames left in the current step; None before the step's changes.
    left: Option<u32>,
}

pub struct App {
    session: Session,
    viewer: Option<Viewer>,
    pub error: Option<anyhow::Error>,
}

impl App {
    pub fn new(session: Session) -> Self {
        App {
            session,
            viewer: None,
            error: None,
        }
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, e: anyhow::Error) {
        if self.error.is_none() {
            self.error = Some(e);
        }
        event_loop.exit();
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.viewer.is_some() {
            return;
        }
        match Viewer::new(event_loop, &mut self.session) {
            Ok(v) => {
                v.window.request_redraw();
                self.viewer = Some(v);
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        let Some(v) = self.viewer.as_mut() else {
            return;
        };
        let consumed = v.egui_state.on_window_event(&v.window, &event).consumed;
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => v.resize(size.width, size.height),
            WindowEvent::KeyboardInput { event, .. }
                if !consumed || event.state == ElementState::Released =>
            {
                if let PhysicalKey::Code(code) = event.physical_key {
                    if event.state == ElementState::Pressed {
                        match code {
                            KeyCode::Escape => event_loop.exit(),
                            KeyCode::Tab => v.ui_hidden = !v.ui_hidden,
                            _ => {}
                        }
                        v.keys.insert(code);
                    } else {
                        v.keys.remove(&code);
                    }
                }
            }
            WindowEvent::MouseInput {
                state,
                button: MouseButton::Right,
                ..
            } => v.looking = state == ElementState::Pressed && !consumed,
            WindowEvent::RedrawRequested => {
                let result = v.redraw(&self.session);
                match result {
                    Ok(true) => v.window.request_redraw(),
                    Ok(false) => event_loop.exit(),
                    Err(e) => self.fail(event_loop, e),
                }
            }
            _ => {}
        }
    }

    fn device_event(&mut self, _: &ActiveEventLoop, _: winit::event::DeviceId, event: DeviceEvent) {
        let Some(v) = self.viewer.as_mut() else {
            return;
        };
        if let DeviceEvent::MouseMotion { delta } = event {
            if v.looking {
                v.flight.look(delta.0, delta.1);
            }
        }
    }
}

/// The view's GPU: its pipeline is made on one.
fn gpu_of(pipeline: &FramePipeline) -> &GpuBackend {
    pipeline.gpu().expect("the view's pipeline runs on a GPU")
}

fn gpu_of_mut(pipeline: &mut FramePipeline) -> &mut GpuBackend {
    pipeline
        .gpu_mut()
        .expect("the view's pipeline runs on a GPU")
}

/// The sun direction (planet frame) of `mode` as seen by `camera`, and the
/// solar irradiance factor.
fn sun_of(mode: &SunMode, camera: &PlacedCamera, site: &str) -> Result<(DVec3, f64)> {
    let spec = match mode {
        SunMode::Local {
            azimuth_deg,
            elevation_deg,
        } => SunSpec::Local {
            azimuth_deg: *azimuth_deg,
            elevation_deg: *elevation_deg,
        },
        SunMode::Dated { utc, earth } => SunSpec::Dated {
            utc: utc.to_iso(),
            site: site.to_string(),
            earth: *earth,
        },
    };
    Ok(spec.direction(camera)?)
}

impl Viewer {
    fn new(event_loop: &ActiveEventLoop, session: &mut Session) -> Result<Self> {
        let (w, h) = session.window_size;
        let attributes = Window::default_attributes()
            .with_title(format!("aresky view — {}", session.scene.name))
            .with_inner_size(winit::dpi::PhysicalSize::new(w, h))
            .with_resizable(session.script.is_none());
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .context("cannot open a window")?,
        );
        let instance = aresky_frame::gpu::context::vulkan_instance(
            wgpu::InstanceDescriptor::new_with_display_handle(Box::new(
                event_loop.owned_display_handle(),
            )),
        );
        let surface = instance
            .create_surface(window.clone())
            .context("cannot make a Vulkan surface of the window")?;
        let ctx = aresky_frame::GpuContext::for_surface(&instance, &surface)?;
        eprintln!("aresky: view on {}", ctx.describe());
        let caps = surface.get_capabilities(&ctx.adapter);
        let format = *caps
            .formats
            .iter()
            .find(|f| !f.is_srgb())
            .or(caps.formats.first())
            .ok_or_else(|| anyhow!("the window's surface offers no format"))?;
        // The shaders encode sRGB themselves: view the swapchain without the
        // format's own encoding.
        let surface_view_format = format.remove_srgb_suffix();
        let size = window.inner_size();
        let present_mode = if session.script.is_some()
            && caps.present_modes.contains(&wgpu::PresentMode::Immediate)
        {
            wgpu::PresentMode::Immediate
        } else {
            wgpu::PresentMode::Fifo
        };
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes[0],
            color_space: wgpu::SurfaceColorSpace::Auto,
            view_formats: if surface_view_format == format {
                vec![]
            } else {
                vec![surface_view_format]
            },
        };
        surface.configure(&ctx.device, &config);
        let is_cpu_driver = ctx.is_cpu_driver();
        let timers = GpuTimer::new(&ctx)
            .zip(GpuTimer::new(&ctx))
            .filter(|(t, _)| t.inside_encoders);
        let precomputer =
            (!is_cpu_driver).then(|| Arc::new(GpuPrecomputer::new(&ctx.device, &ctx.queue)));
        let to_display = DisplayPass::new(&ctx.device, wgpu::TextureFormat::Rgba8Unorm);
        let to_surface = DisplayPass::new(&ctx.device, surface_view_format);
        let meter = Meter::new(&ctx.device);
        let egui_ctx = egui::Context::default();
        let egui_state = egui_winit::State::new(
            egui_ctx,
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            None,
        );
        let egui_renderer = egui_wgpu::Renderer::new(
            &ctx.device,
            wgpu::TextureFormat::Rgba8Unorm,
            egui_wgpu::RendererOptions::default(),
        );
        let model = session
            .model
            .take()
            .ok_or_else(|| anyhow!("the view's window was made twice"))?;
        let gpu = GpuBackend::new(ctx, &model)?;
        let pipeline = FramePipeline::new(model, Backend::Gpu(Box::new(gpu)));

        // The first terrain, synchronously, as `render` draws it for the
        // scene's camera (on the heightfield it builds there).
        let started = Instant::now();
        let camera = session.flight.camera(w as usize, h as usize);
        let heightfield = session.heightfield.clone();
        let radius = pipeline.model.datum_radius_m;
        let placed = place_over(&heightfield, &camera, radius).0;
        let (sun, scale) = sun_of(&session.controls.sun, &placed, &session.site)?;
        let lighting = pipeline.light(&session.scene, sun, scale).0;
        let (src, map) = jobs::whole_over(
            session.terrain.clone(),
            heightfield,
            camera,
            radius,
            lighting,
        );
        let terrain = Terrain {
            gpu: GpuClipmap::new(
                &gpu_of(&pipeline).ctx.device,
                &gpu_of(&pipeline).ctx.queue,
                &map,
            ),
            map,
            src,
        };
        let first_terrain_s = started.elapsed().as_secs_f64();
        let script = session.script.take().map(|script| ScriptRun {
            script,
            step: 0,
            left: None,
        });
        Ok(Viewer {
            window,
            surface,
            config,
            surface_view_format,
            tables_key: (
                session.controls.atmosphere.clone(),
                session.controls.dust_optical_depth,
            ),
            pipeline,
            precomputer,
            to_display,
            to_surface,
            meter,
            egui_state,
            egui_renderer,
            timers,
            targets: None,
            terrain,
            terrain_job: None,
            tables_job: None,
            controls: session.controls.clone(),
            utc_text: String::new(),
            file_text: String::new(),
            flight: session.flight,
            keys: HashSet::new(),
            looking: false,
            ui_hidden: false,
            render_scale: 1.0,
            is_cpu_driver,
            hud: Hud::default(),
            last_frame: Instant::now(),
            last_precompute_s: None,
            last_terrain_s: Some(first_terrain_s),
            problem: None,
            script,
            frame_log: Vec::new(),
            frames_drawn: 0,
        })
    }

    fn resize(&mut self, width: u32, height: u32) {
        if width == 0 || height == 0 {
            return;
        }
        self.config.width = width;
        self.config.height = height;
        self.surface
            .configure(&gpu_of(&self.pipeline).ctx.device, &self.config);
        self.targets = None;
    }

    /// The frame's targets, rebuilt when a size changed.
    fn targets(&mut self) -> &Targets {
        let window = (self.config.width, self.config.height);
        let internal = (
            ((window.0 as f64 * self.render_scale).round() as u32).max(16),
            ((window.1 as f64 * self.render_scale).round() as u32).max(16),
        );
        if self
            .targets
            .as_ref()
            .is_none_or(|t| t.window != window || t.internal != internal)
        {
            let device = &gpu_of(&self.pipeline).ctx.device;
            self.targets = Some(Targets {
                terrain: GpuTerrainFrame::new(device, internal.0, internal.1),
                hdr: output_texture(device, internal.0, internal.1),
                display: display_texture(device, window.0, window.1),
                internal,
                window,
            });
        }
        self.targets.as_ref().expect("just made")
    }

    /// Takes the results of finished jobs; `wait`: waits for running ones.
    fn collect_jobs(&mut self, wait: bool) -> Result<()> {
        if let Some(u) = jobs::take(&mut self.tables_job, wait, "precompute")? {
            let (params, atmosphere) = match u.result {
                Ok(r) => r,
                Err(e) if self.script.is_none() => {
                    // A bad atmosphere from the panel: say so, keep the old.
                    self.problem = Some(format!("atmosphere `{}`: {e:#}", u.key.0));
                    (self.controls.atmosphere, self.controls.dust_optical_depth) =
                        self.tables_key.clone();
                    return Ok(());
                }
                Err(e) => return Err(e.context(format!("tables of `{}`", u.key.0))),
            };
            self.problem = None;
            gpu_of_mut(&mut self.pipeline).set_atmosphere(atmosphere)?;
            let tau = params.dust.as_ref().map(|d| d.optical_depth);
            if self.controls.atmosphere == u.key.0
                && (tau.is_none() || self.controls.dust_optical_depth.is_none())
            {
                // An atmosphere without dust has no τ; one asked for
                // with its own τ shows it on the slider.
                self.controls.dust_optical_depth = tau;
            }
            self.tables_key = (u.key.0, tau);
            self.last_precompute_s = Some(u.seconds);
        }
        if let Some((update, seconds)) = jobs::take(&mut self.terrain_job, wait, "terrain")? {
            self.last_terrain_s = Some(seconds);
            let queue = &gpu_of(&self.pipeline).ctx.queue;
            let t = &mut self.terrain;
            match update {
                TerrainUpdate::Patch(patch) => {
                    let changed = t.map.apply(patch);
                    t.gpu.upload_changes(queue, &t.map, &changed);
                }
                TerrainUpdate::Light(src, lit) => {
                    // Computed for the layout on screen (one terrain job
                    // at a time): its lit fractions go where they belong.
                    if t.map.apply_relight(lit) {
                        t.gpu.upload_lit(queue, &t.map);
                        t.src = *src;
                    }
                }
                TerrainUpdate::Whole(src, map) => {
                    t.gpu.upload_all(queue, &map);
                    t.map = *map;
                    t.src = *src;
                }
            }
        }
        Ok(())
    }

    /// Starts the jobs the controls and the camera call for.
    fn start_jobs(&mut self, session: &Session, sun: DVec3, solar_scale: f64, exact: bool) {
        let key = (
            self.controls.atmosphere.clone(),
            self.controls.dust_optical_depth,
        );
        if self.tables_job.is_none() && key != self.tables_key {
            let recipe = session.recipe_for(&key);
            let precomputer = self.precomputer.clone();
            let (device, queue) = (
                gpu_of(&self.pipeline).ctx.device.clone(),
                gpu_of(&self.pipeline).ctx.queue.clone(),
            );
            self.tables_job = Some(Job::spawn(move || {
                jobs::tables(recipe, precomputer, device, queue, key)
            }));
        }
        if self.terrain_job.is_some() {
            return;
        }
        let camera = self.flight.camera(1, 1);
        let lighting = self.pipeline.light(&session.scene, sun, solar_scale).0;
        let radius = self.pipeline.model.datum_radius_m;
        let t = &self.terrain;
        let spawn = |work: Box<dyn FnOnce() -> TerrainUpdate + Send>| {
            Some(Job::spawn(move || {
                let started = Instant::now();
                let update = work();
                (update, started.elapsed().as_secs_f64())
            }))
        };
        let same_camera = camera.latitude_deg == t.src.camera.latitude_deg
            && camera.longitude_deg == t.src.camera.longitude_deg
            && camera.altitude_m == t.src.camera.altitude_m;
        if exact && !same_camera {
            // A scripted camera gets exactly `render`'s terrain.
            let terrain = session.terrain.clone();
            self.terrain_job = spawn(Box::new(move || {
                jobs::whole(terrain, camera, radius, lighting)
            }));
            return;
        }
        // The levels follow the camera: the samples that enter them.
        let here = direction(camera.latitude_deg, camera.longitude_deg);
        let hf = &t.src.heightfield;
        let ground = hf.height(here);
        let eye = camera.place(radius, ground).eye;
        if let Some(layout) = t.map.plan(eye.normalize(), eye.length() - radius - ground) {
            let (src, old) = (t.src.clone(), t.map.layout.clone());
            self.terrain_job = spawn(Box::new(move || jobs::patch(&src, &old, layout)));
            return;
        }
        // The shadows follow the sun, and the heightfield they are cast on
        // the camera.
        let centre = direction(t.src.camera.latitude_deg, t.src.camera.longitude_deg);
        let moved_m = here.angle_between(centre) * hf.radius();
        let reach = if hf.level_count() > 0 {
            hf.level_half_extent_m(0)
        } else {
            hf.radius()
        };
        let scale = self.flight.altitude_m / t.src.camera.altitude_m;
        let recentre = !exact
            && (moved_m > RECENTRE_FRACTION * reach
                || !(1.0 / RESCALE_FACTOR..=RESCALE_FACTOR).contains(&scale));
        let relight = lighting.sun.angle_between(t.src.lighting.sun) > RELIGHT_RAD;
        if recentre || relight {
            let (src, layout) = (t.src.clone(), t.map.layout.clone());
            self.terrain_job = spawn(Box::new(move || {
                jobs::relight(&src, &layout, recentre, camera, lighting)
            }));
        }
    }

    /// One frame; false when a script has finished.
    fn redraw(&mut self, session: &Session) -> Result<bool> {
        let now = Instant::now();
        let dt = (now - self.last_frame).as_secs_f64().min(0.5);
        self.last_frame = now;
        let radius = self.pipeline.model.datum_radius_m;

        // Input: the script's step, or the keyboard.
        let mut stick = Stick::default();
        let mut fly_dt = dt;
        let mut screenshot: Option<(PathBuf, bool)> = None;
        let mut exact = false;
        if let Some(run) = &mut self.script {
            let Some(step) = run.script.steps.get(run.step).cloned() else {
                return Ok(false);
            };
            if run.left.is_none() {
                run.left = Some(step.frames);
                apply_step(&step, &mut self.controls, &mut self.flight)?;
                exact = step.camera.is_some();
                if exact {
                    // A scripted camera gets exactly `render`'s terrain
                    // (started below), whatever was under way.
                    self.terrain_job = None;
                }
            }
            if let Some(f) = step.fly {
                stick = Stick {
                    forward: f.forward,
                    right: f.right,
                    up: f.up,
                };
                fly_dt = f.seconds_per_frame;
            }
            let left = run.left.as_mut().expect("set");
            *left -= 1;
            if *left == 0 {
                screenshot = step.screenshot.clone().map(|p| (p, step.exr));
            }
            if let Some(t) = step.time_lapse_s_per_frame {
                self.advance_clock(t);
            }
        } else {
            let axis = |plus: KeyCode, minus: KeyCode| {
                f64::from(u8::from(self.keys.contains(&plus)))
                    - f64::from(u8::from(self.keys.contains(&minus)))
            };
            stick = Stick {
                forward: axis(KeyCode::KeyW, KeyCode::KeyS),
                right: axis(KeyCode::KeyD, KeyCode::KeyA),
                up: axis(KeyCode::KeyE, KeyCode::KeyQ),
            };
            if self.controls.playing {
                self.advance_clock(dt * self.controls.time_lapse);
            }
        }
        self.flight.fly(stick, fly_dt, radius);

        self.collect_jobs(false)?;
        let (w, h) = {
            let t = self.targets();
            t.internal
        };
        let camera = self.flight.camera(w as usize, h as usize);
        let placed = place_over(&self.terrain.src.heightfield, &camera, radius).0;
        let (sun, solar_scale) = sun_of(&self.controls.sun, &placed, &session.site)?;
        self.start_jobs(session, sun, solar_scale, exact);
        if exact || screenshot.is_some() {
            // Scripts are deterministic: what a step changed is on screen
            // before its screenshot.
            self.collect_jobs(true)?;
        }
        let (placed, sun, solar_scale) = if exact || screenshot.is_some() {
            // Placed again: the jobs may have brought another heightfield.
            let placed = place_over(&self.terrain.src.heightfield, &camera, radius).0;
            let (sun, s) = sun_of(&self.controls.sun, &placed, &session.site)?;
            (placed, sun, s)
        } else {
            (placed, sun, solar_scale)
        };
        // Scripts adapt the exposure at once (their frames are not real time).
        let adapt_dt = if self.script.is_some() {
            ADAPTATION_S
        } else {
            dt
        };
        self.draw(session, &placed, sun, solar_scale, adapt_dt)?;
        if let Some((path, exr)) = screenshot {
            self.screenshot(&path, exr)?;
        }
        if let Some(run) = &mut self.script {
            if run.left == Some(0) {
                run.step += 1;
                run.left = None;
                if run.step == run.script.steps.len() {
                    self.report_timings();
                    return Ok(false);
                }
            }
        }
        // Dynamic resolution, on a CPU driver, outside scripts unless asked.
        let dynamic = match &self.script {
            Some(r) => r.script.dynamic_resolution,
            None => self.is_cpu_driver,
        };
        let frame_s = now.elapsed().as_secs_f64().max(dt);
        if dynamic {
            if frame_s > 1.1 * TARGET_FRAME_S {
                self.render_scale = (self.render_scale * 0.85).max(0.2);
            } else if frame_s < 0.7 * TARGET_FRAME_S {
                self.render_scale = (self.render_scale * 1.1).min(1.0);
            }
        }
        let fps = 1.0 / frame_s.max(1e-6);
        self.hud.fps = if self.hud.fps == 0.0 {
            fps
        } else {
            0.8 * self.hud.fps + 0.2 * fps
        };
        Ok(true)
    }

    fn advance_clock(&mut self, seconds: f64) {
        if let SunMode::Dated { utc, .. } = &mut self.controls.sun {
            *utc = utc.plus_seconds(seconds);
        }
    }
}

/// A script step's changes to the controls and the camera.
fn apply_step(step: &Step, controls: &mut Controls, flight: &mut Flight) -> Result<()> {
    if let Some(t) = step.dust_optical_depth {
        if controls.dust_optical_depth.is_none() {
            bail!(
                "dust_optical_depth: atmosphere `{}` has no [dust]",
                controls.atmosphere
            );
        }
        controls.dust_optical_depth = Some(t);
    }
    if let Some(u) = &step.utc {
        let utc = aresky_ephemeris::UtcTime::parse(u)?;
        let earth = match &controls.sun {
            SunMode::Dated { earth, .. } => *earth,
            SunMode::Local { .. } => controls.atmosphere.starts_with("earth"),
        };
        controls.sun = SunMode::Dated { utc, earth };
    }
    if let Some(a) = step.auto_exposure {
        controls.auto_exposure = a;
    }
    if let Some(e) = step.exposure {
        controls.exposure = e;
    }
    if let Some(m) = &step.tone_mapper {
        controls.mapper = aresky_frame::tonemap::ToneMapper::parse(m).expect("validated");
    }
    if let Some(c) = &step.camera {
        flight.latitude_deg = c.latitude_deg;
        flight.longitude_deg = c.longitude_deg.rem_euclid(360.0);
        flight.altitude_m = c.altitude_m;
        flight.heading_deg = c.heading_deg;
        flight.pitch_deg = c.pitch_deg;
    }
    Ok(())
}
