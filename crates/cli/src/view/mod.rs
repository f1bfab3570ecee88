//! `aresky view [scene | atmosphere]`: the real-time explorer. A window
//! (winit 0.30, wgpu 30) showing a scene through `aresky-pipeline`'s GPU
//! path, flown with WASD/QE and the mouse, with an egui panel for the sun
//! (date, time-lapse), the atmosphere and its dust, exposure, go-to sites and
//! screenshots. `--script FILE` runs it without a person (CI, timings).

mod app;
pub mod clock;
pub mod flight;
mod jobs;
pub mod script;
mod ui;

use anyhow::{bail, Context, Result};
use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_frame::tonemap::ToneMapper;
use aresky_model::{AtmosphereRecipe, CacheMode, Source};
use aresky_scene::terrain::{direction, ProceduralTerrain};
use aresky_scene::{Heightfield, Scene, SunSpec};
use clap::Args;
use flight::Flight;
use script::Script;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use ui::{Controls, SunMode};

#[derive(Args, Debug)]
pub struct ViewArgs {
    /// A built-in scene, a scene TOML file, or an atmosphere (a preset or an
    /// atmosphere file), shown over its planet's noon scene.
    #[arg(default_value = "mars-noon")]
    pub target: String,
    /// Run the TOML script FILE without a person, then exit.
    #[arg(long)]
    pub script: Option<PathBuf>,
    /// Window size (a script gives its own).
    #[arg(long, default_value_t = 1280, allow_hyphen_values = true, value_parser = crate::options::whole_number::<u32>)]
    pub width: u32,
    #[arg(long, default_value_t = 720, allow_hyphen_values = true, value_parser = crate::options::whole_number::<u32>)]
    pub height: u32,
    /// The first tables as `render` makes them (from the cache); a change
    /// of atmosphere or τ is computed anew on the GPU, unless it is a CPU
    /// driver, and not cached.
    #[command(flatten)]
    pub tables: crate::options::TableArgs,
}

/// What the view starts from, resolved before the window opens.
pub struct Session {
    scene: Scene,
    /// Until the window is made (then the frame pipeline's).
    model: Option<AtmosphereModel>,
    /// The scene's atmosphere as `render` builds it.
    recipe: AtmosphereRecipe,
    /// Its parameters, with the scene's τ (`Built::params`).
    base_params: AtmosphereParameters,
    terrain: Arc<ProceduralTerrain>,
    /// The heightfield under the scene's camera (the first frame's).
    heightfield: Arc<Heightfield>,
    /// The site the dated sun is computed for.
    site: String,
    flight: Flight,
    controls: Controls,
    script: Option<Script>,
    window_size: (u32, u32),
}

impl Session {
    /// The recipe of the tables for `key`: the scene's, with another
    /// atmosphere or τ, never cached. The scene's own atmosphere keeps its
    /// parameters (no second Mie run).
    fn recipe_for(&self, key: &jobs::TablesKey) -> AtmosphereRecipe {
        let (name, tau) = key.clone();
        let own = self.recipe.source == Source::Named(name.clone());
        AtmosphereRecipe {
            source: match own {
                true => Source::Parameters(Box::new(self.base_params.clone())),
                false => Source::Named(name),
            },
            dust_optical_depth: tau,
            cache: CacheMode::Off,
            ..self.recipe.clone()
        }
    }
}

/// A scene, or an atmosphere over its planet's noon scene.
fn resolve_target(target: &str) -> Result<Scene> {
    let scene_error = match crate::render::load_scene(target) {
        Ok(s) => return Ok(s),
        Err(e) => e,
    };
    match aresky_atmosphere::params::presets::preset_or_file(target) {
        Ok(p) => {
            // Earth-sized planets get the Earth scene.
            let mut scene = Scene::builtin(if p.bottom_radius_m > 5.0e6 {
                "earth-noon"
            } else {
                "mars-noon"
            })?;
            scene.atmosphere = target.to_string();
            scene.dust_optical_depth = None;
            Ok(scene)
        }
        Err(atmosphere_error) => bail!(
            "`{target}` is neither a scene ({scene_error:#}) nor an atmosphere ({atmosphere_error})"
        ),
    }
}

/// Neither X11 nor Wayland: say so before winit does, and what works
/// without a display.
fn check_display() -> Result<()> {
    if cfg!(target_os = "linux") {
        let set = |v: &str| std::env::var_os(v).is_some_and(|s| !s.is_empty());
        if !set("DISPLAY") && !set("WAYLAND_DISPLAY") {
            bail!(
                "aresky view needs a display: neither DISPLAY (X11) nor WAYLAND_DISPLAY (Wayland) is set. \
                 `aresky render` works without one (headless)."
            );
        }
    }
    Ok(())
}

/// Refuses a script whose screenshots (PNG, and EXR beside it) would
/// overwrite the script, the scene file or a file the scene reads.
fn check_screenshots_spare_inputs(script: &Script, args: &ViewArgs, scene: &Scene) -> Result<()> {
    let mut inputs = crate::render::outputs::scene_inputs(scene, &args.target, "the view's target");
    inputs.extend(args.script.clone().map(|p| ("--script", p)));
    let shots: Vec<PathBuf> = script
        .steps
        .iter()
        .filter_map(|s| s.screenshot.as_ref().map(|p| (p, s.exr)))
        .flat_map(|(p, exr)| {
            let exr = exr.then(|| p.with_extension("exr"));
            std::iter::once(p.clone()).chain(exr)
        })
        .collect();
    let outputs: Vec<(&str, &std::path::Path)> =
        shots.iter().map(|p| ("screenshot", p.as_path())).collect();
    Ok(aresky_atmosphere::io::output::check_outputs_spare_inputs(
        &outputs,
        &crate::render::outputs::as_refs(&inputs),
    )?)
}

pub fn run(args: ViewArgs) -> Result<ExitCode> {
    // Everything that can be checked without a window is checked first.
    let script = args.script.as_deref().map(Script::load).transpose()?;
    let window_size = match &script {
        Some(s) => (s.width, s.height),
        None => (args.width, args.height),
    };
    for (name, v) in [("--width", window_size.0), ("--height", window_size.1)] {
        if v == 0 || v > 8192 {
            bail!("{name} {v}: must be in [1, 8192]");
        }
    }
    let scene = resolve_target(&args.target)?;
    if let Some(s) = &script {
        check_screenshots_spare_inputs(s, &args, &scene)?;
    }
    check_display()?;

    let params = crate::render::scene_params(&scene)?;
    let (recipe, built) = crate::render::scene_model(&scene, &args.tables, params, true)?;
    let (model, base_params) = (built.model, built.params);
    let radius = model.datum_radius_m;
    let site_dir = direction(scene.camera.latitude_deg, scene.camera.longitude_deg);
    let terrain = Arc::new(scene.terrain(radius, site_dir)?);
    let heightfield = Arc::new(aresky_pipeline::heightfield_around(&terrain, &scene.camera));
    let ground = heightfield.height(site_dir);
    let (sun, site) = match &scene.sun {
        SunSpec::Local {
            azimuth_deg,
            elevation_deg,
        } => (
            SunMode::Local {
                azimuth_deg: *azimuth_deg,
                elevation_deg: *elevation_deg,
            },
            format!(
                "{},{}",
                scene.camera.latitude_deg, scene.camera.longitude_deg
            ),
        ),
        SunSpec::Dated { utc, site, earth } => (
            SunMode::Dated {
                utc: aresky_ephemeris::UtcTime::parse(utc)?,
                earth: *earth,
            },
            site.clone(),
        ),
    };
    let controls = Controls {
        sun,
        playing: false,
        time_lapse: 600.0,
        atmosphere: scene.atmosphere.clone(),
        // From the parameters before the site's ground drops their dust
        // (the scene's τ applied).
        dust_optical_depth: base_params.dust.as_ref().map(|d| d.optical_depth),
        exposure: scene.exposure,
        auto_exposure: false,
        mapper: ToneMapper::parse(&scene.tone_mapper).expect("validated"),
    };
    let session = Session {
        flight: Flight::from_scene(&scene.camera, ground),
        scene,
        model: Some(model),
        recipe,
        base_params,
        terrain,
        heightfield,
        site,
        controls,
        script,
        window_size,
    };
    let event_loop = winit::event_loop::EventLoop::new().map_err(|e| {
        anyhow::anyhow!(
            "aresky view cannot reach the display ({e}); `aresky render` works without one (headless)"
        )
    })?;
    event_loop.set_control_flow(winit::event_loop::ControlFlow::Poll);
    let mut app = app::App::new(session);
    event_loop
        .run_app(&mut app)
        .context("the window's event loop")?;
    if let Some(e) = app.error {
        return Err(e);
    }
    Ok(ExitCode::SUCCESS)
}
