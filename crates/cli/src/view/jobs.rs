//! Work the view does off the frame loop, one job of each kind at a time:
//! the terrain around a new camera position (heightfield + mesh, CPU), and
//! new tables after a change of atmosphere or dust (the GPU order chain on
//! a worker thread, sharing the device). What is on screen stays until a
//! job's result is ready.

use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::PrecomputeSettings;
use aresky_gpu::{GpuAtmosphere, GpuPrecomputer};
use aresky_scene::raster::{build_mesh, TerrainMesh};
use aresky_scene::terrain::ProceduralTerrain;
use aresky_scene::{Heightfield, Lighting, SceneCamera};
use glam::DVec3;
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

/// New terrain: the heightfield (when the camera moved or changed scale)
/// and the mesh lit as `lighting` says, positions relative to `origin`.
pub struct TerrainUpdate {
    pub heightfield: Arc<Heightfield>,
    pub mesh: TerrainMesh,
    /// The camera the heightfield is centred under.
    pub camera: SceneCamera,
    pub lighting: Lighting,
    pub seconds: f64,
}

/// The terrain mesh over `heightfield` (centred under `camera`).
pub fn terrain(
    terrain: &ProceduralTerrain,
    heightfield: Arc<Heightfield>,
    camera: SceneCamera,
    origin: DVec3,
    lighting: Lighting,
) -> TerrainUpdate {
    let started = Instant::now();
    let mesh = build_mesh(&heightfield, terrain, origin, &lighting);
    TerrainUpdate {
        heightfield,
        mesh,
        camera,
        lighting,
        seconds: started.elapsed().as_secs_f64(),
    }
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

/// The parameters `make` gives (Mie theory may run there), then the order
/// chain for them on `on`, the tables ending on `ctx`'s device.
pub fn tables(
    on: TableDevice,
    device: aresky_frame::wgpu::Device,
    queue: aresky_frame::wgpu::Queue,
    key: TablesKey,
    make: impl FnOnce() -> anyhow::Result<AtmosphereParameters>,
    settings: PrecomputeSettings,
) -> TablesUpdate {
    let started = Instant::now();
    let result = make().and_then(|params| {
        let atmosphere = match on {
            TableDevice::Gpu(precomputer) => precomputer.precompute(&params, &settings)?,
            TableDevice::Cpu => {
                let tables =
                    aresky_atmosphere::precompute::precompute(&params, &settings, &|_| {})?;
                let model =
                    aresky_atmosphere::evaluate::AtmosphereModel::new(params.clone(), tables);
                GpuAtmosphere::upload(&device, &queue, &model)?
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
