//! Work the view does off the frame loop, one job of each kind at a time:
//! the terrain's samples (CPU: those a move brings into the clipmap's
//! levels, or new lit fractions when the sun moves), and
//! new tables after a change of atmosphere or dust (the GPU order chain on
//! a worker thread, sharing the device). What is on screen stays until a
//! job's result is ready.

use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::Stage;
use aresky_gpu::{GpuAtmosphere, GpuPrecomputer};
use aresky_model::{AtmosphereRecipe, Precomputer};
use aresky_pipeline::TerrainSources;
use aresky_scene::clipmap::{self, Clipmap, Layout, Patch, Relight};
use aresky_scene::terrain::ProceduralTerrain;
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
    let (placed, ground) = aresky_pipeline::place_over(&heightfield, &camera, radius_m);
    let src = TerrainSources::new(terrain, heightfield, camera, lighting);
    let map = src.clipmap(&placed, ground);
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

/// New tables of `recipe` (the view's own, another atmosphere or dust
/// load; not cached: a slider would fill the cache) on the view's GPU
/// (`precomputer`), or with none (a CPU driver, where the CPU chain is
/// faster: mars, `--orders auto`, ~15 s against ~84 s on 2 cores) on the
/// CPU, then uploaded to `device`. The update carries the parameters as
/// the recipe made them (with their dust and its τ, which the raised
/// ground drops).
pub fn tables(
    recipe: AtmosphereRecipe,
    precomputer: Option<Arc<GpuPrecomputer>>,
    device: aresky_frame::wgpu::Device,
    queue: aresky_frame::wgpu::Queue,
    key: TablesKey,
) -> TablesUpdate {
    let started = Instant::now();
    let result = (|| {
        let on = match &precomputer {
            Some(p) => Precomputer::Gpu(p),
            None => Precomputer::Cpu,
        };
        let built = recipe.build_on(on, &|_: Stage| {})?;
        let atmosphere = GpuAtmosphere::upload(&device, &queue, &built.model)?;
        aresky_frame::gpu::context::wait(&device)?;
        Ok((built.params, atmosphere))
    })();
    TablesUpdate {
        key,
        result,
        seconds: started.elapsed().as_secs_f64(),
    }
}
