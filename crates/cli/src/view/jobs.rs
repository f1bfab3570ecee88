//! Work the view does off the frame loop, one job of each kind at a time:
//! the terrain's samples (CPU: those a move brings into the clipmap's
//! levels, or new lit fractions when the sun moves), and
//! new tables after a change of atmosphere or dust (the GPU order chain on
//! a worker thread, sharing the device). What is on screen stays until a
//! job's result is ready.

use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::PrecomputeSettings;
use aresky_gpu::{GpuAtmosphere, GpuPrecomputer};
use aresky_scene::clipmap::{self, Clipmap, Layout, Patch, Relight, Sources};
use aresky_scene::shadows::SunShadows;
use aresky_scene::terrain::{direction, ProceduralTerrain};
use aresky_scene::{Heightfield, Lighting, SceneCamera};
use std::sync::mpsc::{channel, Receiver, TryRecvError};
use std::sync::Arc;
use std::time::Instant;

/// A result on its way from a worker thread.
pub struct Job<T> {
    rx: Receiver<T>,
}

impl<T: Send + 'static> Job<T> {
    pub fn spawn(work: impl FnOnce() -> T + Send + 'static) -> Self {
        let (tx, rx) = channel();
        std::thread::spawn(move || {
            let _ = tx.send(work());
        });
        Job { rx }
    }

    /// The result if it is ready; `Err(())` if the worker died (panicked).
    pub fn poll(&self) -> Result<Option<T>, ()> {
        match self.rx.try_recv() {
            Ok(v) => Ok(Some(v)),
            Err(TryRecvError::Empty) => Ok(None),
            Err(TryRecvError::Disconnected) => Err(()),
        }
    }

    /// Waits for the result (scripts wait before a screenshot).
    pub fn wait(self) -> Result<T, ()> {
        self.rx.recv().map_err(|_| ())
    }
}

/// The result of the job in `slot` if it is done (or, with `wait`, once it
/// is), leaving a running job in place; `what` names the worker in errors.
pub fn take<T: Send + 'static>(
    slot: &mut Option<Job<T>>,
    wait: bool,
    what: &str,
) -> anyhow::Result<Option<T>> {
    let Some(job) = slot.take() else {
        return Ok(None);
    };
    let stopped = || anyhow::anyhow!("the {what} worker stopped");
    if wait {
        return job.wait().map(Some).map_err(|_| stopped());
    }
    match job.poll() {
        Ok(Some(v)) => Ok(Some(v)),
        Ok(None) => {
            *slot = Some(job);
            Ok(None)
        }
        Err(()) => Err(stopped()),
    }
}

/// What the terrain's samples are taken from: the terrain, `render`'s
/// heightfield under `camera` (ground heights, shadow rays) and its sun
/// shadows for `lighting` (lit shading only).
#[derive(Clone)]
pub struct TerrainSources {
    pub terrain: Arc<ProceduralTerrain>,
    pub heightfield: Arc<Heightfield>,
    pub shadows: Option<Arc<SunShadows>>,
    /// The camera the heightfield is centred under.
    pub camera: SceneCamera,
    /// The light the lit fractions on the GPU are for.
    pub lighting: Lighting,
}

impl TerrainSources {
    /// Sources over `heightfield`, with shadows for `lighting` computed now.
    pub fn new(
        terrain: Arc<ProceduralTerrain>,
        heightfield: Arc<Heightfield>,
        camera: SceneCamera,
        lighting: Lighting,
    ) -> Self {
        let shadows = Some(Arc::new(SunShadows::new(&heightfield, lighting.sun)));
        TerrainSources {
            terrain,
            heightfield,
            shadows,
            camera,
            lighting,
        }
    }

    pub fn sources(&self) -> Sources<'_> {
        Sources {
            terrain: &self.terrain,
            shadows: self.shadows.as_deref().map(|s| (&*self.heightfield, s)),
        }
    }
}

/// Work on the terrain, one at a time.
pub enum TerrainUpdate {
    /// The samples a move of the camera brings into the levels.
    Patch(Patch),
    /// New lit fractions: a new sun, or shadows over a heightfield
    /// re-centred under the camera.
    Light(Box<TerrainSources>, Relight),
    /// A clipmap exactly as `render` makes it for a (scripted) camera.
    Whole(Box<TerrainSources>, Box<Clipmap>),
}

/// The samples `layout` needs that the GPU (holding `old`) lacks.
pub fn patch(src: &TerrainSources, old: &Layout, layout: Layout) -> TerrainUpdate {
    TerrainUpdate::Patch(clipmap::patch(old, layout, src.sources()))
}

/// New shadows for `lighting` (over a heightfield re-centred under `camera`
/// when `recentre`), and the lit fractions of `layout` under them.
pub fn relight(
    src: &TerrainSources,
    layout: &Layout,
    recentre: bool,
    camera: SceneCamera,
    lighting: Lighting,
) -> TerrainUpdate {
    let (heightfield, camera) = if recentre {
        let hf = aresky_pipeline::heightfield_around(&src.terrain, &camera);
        (Arc::new(hf), camera)
    } else {
        (src.heightfield.clone(), src.camera)
    };
    let new = TerrainSources::new(src.terrain.clone(), heightfield, camera, lighting);
    let lit = clipmap::relight(layout, new.sources());
    TerrainUpdate::Light(Box::new(new), lit)
}

/// The clipmap `render` draws for `camera`, with its heightfield.
pub fn whole(
    terrain: Arc<ProceduralTerrain>,
    camera: SceneCamera,
    radius_m: f64,
    lighting: Lighting,
) -> TerrainUpdate {
    let hf = Arc::new(aresky_pipeline::heightfield_around(&terrain, &camera));
    let (src, map) = whole_over(terrain, hf, camera, radius_m, lighting);
    TerrainUpdate::Whole(Box::new(src), Box::new(map))
}

/// The clipmap `render` draws for `camera` over `heightfield` (built for
/// that camera), with its sources.
pub fn whole_over(
    terrain: Arc<ProceduralTerrain>,
    heightfield: Arc<Heightfield>,
    camera: SceneCamera,
    radius_m: f64,
    lighting: Lighting,
) -> (TerrainSources, Clipmap) {
    let ground = heightfield.height(direction(camera.latitude_deg, camera.longitude_deg));
    let placed = camera.place(radius_m, ground);
    let src = TerrainSources::new(terrain, heightfield, camera, lighting);
    // As `aresky_pipeline::clipmap_for` makes it for `render`.
    let map = Clipmap::for_camera(&placed, ground, src.sources());
    (src, map)
}

/// Which tables: an atmosphere (preset or file) and the dust optical depth
/// (None: the atmosphere's own).
pub type TablesKey = (String, Option<f64>);

/// New tables, computed on the GPU.
pub struct TablesUpdate {
    pub key: TablesKey,
    pub result: anyhow::Result<(AtmosphereParameters, GpuAtmosphere)>,
    /// Wall-clock seconds from the start of the job to the tables being on
    /// the GPU (waited for).
    pub seconds: f64,
}

/// Where new tables are computed.
pub enum TableDevice {
    /// The GPU order chain on the view's device.
    Gpu(Arc<GpuPrecomputer>),
    /// The CPU order chain (rayon), then an upload: on a CPU driver, where
    /// it is faster (mars, `--orders auto`: ~15 s against ~84 s on 2 cores).
    Cpu,
}

/// How the view's tables are made: on which device, with which settings,
/// at which wavelengths, from which ground.
pub struct TableRecipe {
    pub on: TableDevice,
    pub settings: PrecomputeSettings,
    /// The spectral wavelength count (None: the parameters' three).
    pub wavelengths: Option<usize>,
    /// Where the tables start, m above the datum (the site's ground, as
    /// `render` has it); None: at the datum.
    pub ground_elevation_m: Option<f64>,
}

/// The parameters `make` gives (Mie theory may run there), then the order
/// chain for them on `recipe.on`, over the recipe's ground, the tables
/// ending on `device`. With `wavelengths`, the parameters' spectral form
/// instead: every group on `recipe.on`, folded into precomputed luminance
/// on the CPU.
/// The update carries the parameters as `make` gave them (with their dust
/// and its τ, which the raised ground drops).
pub fn tables(
    recipe: TableRecipe,
    device: aresky_frame::wgpu::Device,
    queue: aresky_frame::wgpu::Queue,
    key: TablesKey,
    make: impl FnOnce() -> anyhow::Result<AtmosphereParameters>,
) -> TablesUpdate {
    let started = Instant::now();
    let TableRecipe {
        on,
        settings,
        wavelengths,
        ground_elevation_m,
    } = recipe;
    let result = make().and_then(|params| {
        let upload = |model: &aresky_atmosphere::evaluate::AtmosphereModel| {
            GpuAtmosphere::upload(&device, &queue, model)
        };
        let atmosphere = match wavelengths {
            Some(n) => {
                let mut spectral = aresky_atmosphere::spectral::SpectralAtmosphere::of(
                    &params,
                    aresky_atmosphere::spectral::visible_wavelengths_nm(n),
                )?;
                if let Some(h) = ground_elevation_m {
                    spectral = spectral.with_ground_elevation(h)?;
                }
                let model = match on {
                    TableDevice::Gpu(precomputer) => {
                        precomputer.precompute_spectral(spectral, &settings)?
                    }
                    TableDevice::Cpu => {
                        aresky_atmosphere::spectral::SpectralModel::precompute(spectral, &settings)?
                    }
                };
                upload(&aresky_atmosphere::spectral::luminance::luminance_model(
                    &model,
                ))?
            }
            None => {
                let at_ground = match ground_elevation_m {
                    Some(h) => params.with_ground_elevation(h)?,
                    None => params.clone(),
                };
                match on {
                    TableDevice::Gpu(precomputer) => {
                        precomputer.precompute(&at_ground, &settings)?
                    }
                    TableDevice::Cpu => {
                        let tables = aresky_atmosphere::precompute::precompute(
                            &at_ground,
                            &settings,
                            &|_| {},
                        )?;
                        upload(&aresky_atmosphere::evaluate::AtmosphereModel::new(
                            at_ground, tables,
                        ))?
                    }
                }
            }
        };
        aresky_frame::gpu::context::wait(&device)?;
        Ok((params, atmosphere))
    });
    TablesUpdate {
        key,
        result,
        seconds: started.elapsed().as_secs_f64(),
    }
}
