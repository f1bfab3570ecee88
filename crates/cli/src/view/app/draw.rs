//! Drawing a frame of the view: the terrain and the atmosphere (the
//! pipeline's GPU path), the tone map, egui, the blit to the swapchain; the
//! HUD, auto exposure, screenshots and the script's timing report.

use super::{gpu_of, Viewer, ADAPTATION_S, MIDDLE_GREY};
use crate::image_io::{encode_exr, encode_png};
use crate::view::ui::{self, Action, SunMode};
use crate::view::Session;
use anyhow::{bail, Context, Result};
use aresky_atmosphere::io::output::OutputSet;
use aresky_frame::gpu::display::DisplayOp;
use aresky_frame::gpu::transfer::{read_image, read_texture_rgba32f, read_texture_rgba8};
use aresky_frame::tonemap::Quantise;
use aresky_frame::wgpu;
use aresky_scene::clipmap::gpu::TerrainDraw;
use aresky_scene::PlacedCamera;
use glam::DVec3;
use std::time::Instant;

impl Viewer {
    /// The script's frame timings, on stderr.
    pub(super) fn report_timings(&self) {
        let median = |mut v: Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
        };
        let wall = median(self.frame_log.iter().map(|f| f.0).collect());
        let (w, h) = (self.config.width, self.config.height);
        let gpu: Vec<(f64, f64)> = self.frame_log.iter().filter_map(|f| f.1).collect();
        let parts = if gpu.is_empty() {
            "no GPU timestamps on this adapter".to_string()
        } else {
            format!(
                "GPU terrain {:.2} ms, atmosphere pass {:.2} ms",
                median(gpu.iter().map(|g| g.0).collect()),
                median(gpu.iter().map(|g| g.1).collect())
            )
        };
        eprintln!(
            "aresky view: {} frames at {w}×{h} (internal {:.0} %): median frame {wall:.1} ms; {parts}",
            self.frame_log.len(),
            100.0 * self.render_scale
        );
    }

    /// Draws one frame with `placed` and `sun` and presents it.
    pub(super) fn draw(
        &mut self,
        session: &Session,
        placed: &PlacedCamera,
        sun: DVec3,
        solar_scale: f64,
        dt_s: f64,
    ) -> Result<()> {
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f)
            | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface
                    .configure(&gpu_of(&self.pipeline).ctx.device, &self.config);
                return Ok(());
            }
            other => bail!("the window's swapchain: {other:?}"),
        };
        let lighting = self.pipeline.light(&session.scene, sun, solar_scale).0;
        // A script reads GPU times and the exposure meter back every frame,
        // waited for; the interactive view times and meters a frame whenever
        // the last read has come back, and never waits.
        self.frames_drawn += 1;
        let scripted = self
            .script
            .as_ref()
            .is_some_and(|r| r.script.wait_for_reads);
        let time_this = self
            .timers
            .as_ref()
            .is_some_and(|(a, b)| a.is_free() && b.is_free());
        let meter_this = self.controls.auto_exposure && self.meter.readback.is_free();
        let hide_ui = match &self.script {
            Some(r) => r.script.hide_ui,
            None => self.ui_hidden,
        };
        if !hide_ui {
            self.hud_update(placed, sun);
        }
        self.targets();
        let t = self.targets.as_ref().expect("made");
        let device = &gpu_of(&self.pipeline).ctx.device;
        let mut encoder = device.create_command_encoder(&Default::default());
        let started = Instant::now();
        self.pipeline.encode_gpu_frame(
            &mut encoder,
            &session.scene,
            &TerrainDraw {
                gpu: &self.terrain.gpu,
                map: &self.terrain.map,
                lighting: &lighting,
            },
            placed,
            (sun, solar_scale),
            &t.terrain,
            &t.hdr.create_view(&Default::default()),
            self.timers
                .as_ref()
                .filter(|_| time_this)
                .map(|(a, b)| (a, b)),
        )?;
        let display_view = t.display.create_view(&Default::default());
        self.to_display.encode(
            device,
            &mut encoder,
            DisplayOp::ToneMap {
                exposure: self.controls.exposure as f32,
                mapper: self.controls.mapper,
                // The window and its screenshots are 8-bit: dithered as
                // `render`'s PNGs are.
                quantise: Quantise::Triangular,
            },
            &t.hdr,
            &display_view,
            t.window,
        );
        let window_size = t.window;
        if meter_this {
            self.meter.encode(device, &mut encoder, &t.hdr);
        }
        let mut actions = Vec::new();
        if !hide_ui {
            let raw = self.egui_state.take_egui_input(&self.window);
            let (controls, hud, text, file) = (
                &mut self.controls,
                &self.hud,
                &mut self.utc_text,
                &mut self.file_text,
            );
            let output = self.egui_state.egui_ctx().run_ui(raw, |ui| {
                actions = ui::draw(ui, controls, hud, text, file);
            });
            self.egui_state
                .handle_platform_output(&self.window, output.platform_output);
            let ppp = output.pixels_per_point;
            let jobs = self.egui_state.egui_ctx().tessellate(output.shapes, ppp);
            let screen = egui_wgpu::ScreenDescriptor {
                size_in_pixels: [window_size.0, window_size.1],
                pixels_per_point: ppp,
            };
            for (id, deltas) in &output.textures_delta.set {
                for delta in deltas {
                    self.egui_renderer.update_texture(
                        device,
                        &gpu_of(&self.pipeline).ctx.queue,
                        *id,
                        delta,
                    );
                }
            }
            let extra = self.egui_renderer.update_buffers(
                device,
                &gpu_of(&self.pipeline).ctx.queue,
                &mut encoder,
                &jobs,
                &screen,
            );
            {
                let mut pass = encoder
                    .begin_render_pass(&wgpu::RenderPassDescriptor {
                        label: Some("egui"),
                        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                            view: &display_view,
                            depth_slice: None,
                            resolve_target: None,
                            ops: wgpu::Operations {
                                load: wgpu::LoadOp::Load,
                                store: wgpu::StoreOp::Store,
                            },
                        })],
                        depth_stencil_attachment: None,
                        timestamp_writes: None,
                        occlusion_query_set: None,
                        multiview_mask: None,
                    })
                    .forget_lifetime();
                self.egui_renderer.render(&mut pass, &jobs, &screen);
            }
            for id in &output.textures_delta.free {
                self.egui_renderer.free_texture(id);
            }
            gpu_of(&self.pipeline).ctx.queue.submit(extra);
        }
        let t = self.targets.as_ref().expect("made");
        let surface_view = frame.texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(self.surface_view_format),
            ..Default::default()
        });
        self.to_surface.encode(
            &gpu_of(&self.pipeline).ctx.device,
            &mut encoder,
            DisplayOp::Blit,
            &t.display,
            &surface_view,
            (self.config.width, self.config.height),
        );
        gpu_of(&self.pipeline).ctx.queue.submit([encoder.finish()]);
        self.window.pre_present_notify();
        gpu_of(&self.pipeline).ctx.queue.present(frame);
        if scripted {
            self.measure_now(started)?;
        } else {
            if time_this {
                if let Some((a, b)) = &self.timers {
                    a.request();
                    b.request();
                }
            }
            if meter_this {
                self.meter.readback.request();
            }
            self.poll_measurements(dt_s)?;
        }
        for a in actions {
            self.act(a)?;
        }
        Ok(())
    }

    /// The GPU times (or the CPU clock) and the exposure meter of the frame
    /// just submitted, waited for (scripts): into the HUD and the frame log.
    fn measure_now(&mut self, started: Instant) -> Result<()> {
        let device = &gpu_of(&self.pipeline).ctx.device;
        let gpu = match &self.timers {
            Some((terrain, pass)) => Some((terrain.read_ms(device)?, pass.read_ms(device)?)),
            None => {
                gpu_of(&self.pipeline).ctx.wait()?;
                None
            }
        };
        let wall_ms = 1e3 * started.elapsed().as_secs_f64();
        self.frame_log.push((wall_ms, gpu));
        if self.controls.auto_exposure {
            // Scripts adapt at once (their frames are not real time).
            let meter = self.meter.readback.take_now(device)?;
            self.adapt_exposure(&meter, ADAPTATION_S);
        }
        self.show_times(gpu, wall_ms);
        Ok(())
    }

    /// The reads that have come back (none waited for): GPU times into the
    /// HUD, the meter into the exposure. `dt_s`: this frame's interval.
    fn poll_measurements(&mut self, dt_s: f64) -> Result<()> {
        let device = gpu_of(&self.pipeline).ctx.device.clone();
        let device = &device;
        self.meter.since_s += dt_s;
        if let Some(m) = self.meter.readback.try_take(device)? {
            let since = std::mem::take(&mut self.meter.since_s);
            self.adapt_exposure(&m, since);
        }
        match &self.timers {
            Some((terrain, pass)) => {
                let (t, p) = (terrain.try_read_ms(device)?, pass.try_read_ms(device)?);
                if let (Some(t), Some(p)) = (t, p) {
                    self.frame_log.push((1e3 * dt_s, Some((t, p))));
                    self.show_times(Some((t, p)), 1e3 * dt_s);
                }
            }
            None => self.show_times(None, 1e3 * dt_s),
        }
        Ok(())
    }

    fn show_times(&mut self, gpu: Option<(f64, f64)>, frame_ms: f64) {
        self.hud.times = match gpu {
            Some((terrain, pass)) => vec![
                ("terrain (GPU)".into(), terrain),
                ("atmosphere pass (GPU)".into(), pass),
            ],
            None => vec![("frame (CPU clock)".into(), frame_ms)],
        };
        if let Some(s) = self.last_precompute_s {
            self.hud
                .times
                .push(("last precompute (wall clock)".into(), 1e3 * s));
        }
        if let Some(s) = self.last_terrain_s {
            self.hud
                .times
                .push(("last terrain update (CPU worker)".into(), 1e3 * s));
        }
    }

    /// Moves the exposure toward middle grey for a metered frame (`meter`:
    /// the meter's rgba32float texels), over `dt_s` of adaptation.
    pub(super) fn adapt_exposure(&mut self, meter: &[u8], dt_s: f64) {
        let texels: &[[f32; 4]] = bytemuck::cast_slice(meter);
        let logs: Vec<f64> = texels
            .iter()
            .map(|p| {
                (p[..3].iter().map(|&v| f64::from(v.max(0.0))).sum::<f64>() / 3.0)
                    .max(1e-9)
                    .ln()
            })
            .filter(|l| l.is_finite())
            .collect();
        if logs.is_empty() {
            return;
        }
        let average = (logs.iter().sum::<f64>() / logs.len() as f64).exp();
        let target = (MIDDLE_GREY / average).clamp(1e-3, 1e6);
        let k = (dt_s / ADAPTATION_S).min(1.0);
        self.controls.exposure *= (target / self.controls.exposure).powf(k);
    }

    pub(super) fn hud_update(&mut self, placed: &PlacedCamera, sun: DVec3) {
        self.hud.altitude_m = self.flight.altitude_m;
        self.hud.sun_elevation_deg = sun.dot(placed.up).clamp(-1.0, 1.0).asin().to_degrees();
        self.hud.sun_azimuth_deg = sun
            .dot(placed.east)
            .atan2(sun.dot(placed.north))
            .to_degrees()
            .rem_euclid(360.0);
        (self.hud.ltst_h, self.hud.ls_deg) = match &self.controls.sun {
            SunMode::Dated { utc, earth: false } => {
                let o = aresky_ephemeris::mars24::MarsOrbit::at(utc);
                (Some(o.ltst(self.flight.longitude_deg)), Some(o.ls))
            }
            _ => (None, None),
        };
        self.hud.render_scale = self.render_scale;
        self.hud.status.clear();
        if self.tables_job.is_some() {
            self.hud.status.push("computing tables…".into());
        }
        if self.terrain_job.is_some() {
            self.hud.status.push("updating terrain…".into());
        }
        if let Some(p) = &self.problem {
            self.hud.status.push(p.clone());
        }
    }

    pub(super) fn act(&mut self, action: Action) -> Result<()> {
        match action {
            Action::GoTo {
                latitude_deg,
                longitude_deg,
            } => {
                self.flight.latitude_deg = latitude_deg;
                self.flight.longitude_deg = longitude_deg;
                self.flight.altitude_m = 2.0e3;
            }
            Action::Screenshot => {
                let name = format!(
                    "aresky-view-{}.png",
                    crate::view::clock::now().to_iso().replace(':', "-")
                );
                self.screenshot(std::path::Path::new(&name), true)?;
                eprintln!("aresky: wrote {name}");
            }
        }
        Ok(())
    }

    /// The last frame as `render` writes it: the PNG (as on screen) and, with
    /// `exr`, the linear radiance and distance beside it.
    pub(super) fn screenshot(&self, png: &std::path::Path, exr: bool) -> Result<()> {
        let t = self.targets.as_ref().context("no frame drawn yet")?;
        let (device, queue) = (
            &gpu_of(&self.pipeline).ctx.device,
            &gpu_of(&self.pipeline).ctx.queue,
        );
        let rgba = read_texture_rgba8(device, queue, &t.display)?;
        let rgb: Vec<u8> = rgba
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect();
        let mut outputs = OutputSet::default();
        outputs
            .stage(
                png,
                &encode_png(t.window.0 as usize, t.window.1 as usize, &rgb)?,
            )
            .with_context(|| format!("screenshot `{}`", png.display()))?;
        if exr {
            let image = read_image(device, queue, &t.hdr)?;
            let distance: Vec<f32> = read_texture_rgba32f(device, queue, &t.terrain.color)?
                .iter()
                .map(|c| c[3])
                .collect();
            let path = png.with_extension("exr");
            outputs
                .stage(&path, &encode_exr(&image, Some(&distance))?)
                .with_context(|| format!("screenshot `{}`", path.display()))?;
        }
        outputs.commit()?;
        Ok(())
    }
}
