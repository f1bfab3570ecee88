//! Frame timings of `aresky view`'s GPU path, headless (no window needed):
//! the `mars-noon` scene at each size, its parts from GPU timestamps
//! (terrain raster, atmosphere pass, tone map), the pass's share of the
//! frame, and the latency of a dust change (the GPU order chain for a new
//! τ, waited for). `scripts/gpu-timings.sh` runs it on a real GPU.
//!
//! cargo run --release -p aresky-pipeline --example frame_timings -- [--sizes 1280x720,1920x1080] [--frames 20] [--small]

use anyhow::{bail, Context, Result};
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::PrecomputeSettings;
use aresky_atmosphere::tables::TableResolution;
use aresky_frame::GpuContext;
use aresky_gpu::GpuPrecomputer;
use aresky_pipeline::timing::{median, GpuScene};
use aresky_pipeline::GpuBackend;
use aresky_scene::Scene;
use std::time::Instant;

fn main() -> Result<()> {
    let mut sizes = vec![(1280u32, 720u32)];
    let mut frames = 20usize;
    let mut resolution = TableResolution::default();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--sizes" => {
                let v = args.next().context("--sizes needs a value")?;
                sizes = v
                    .split(',')
                    .map(|s| {
                        let (w, h) = s
                            .split_once('x')
                            .with_context(|| format!("--sizes `{s}`: WxH"))?;
                        Ok((w.parse()?, h.parse()?))
                    })
                    .collect::<Result<_>>()?;
            }
            "--frames" => frames = args.next().context("--frames needs a value")?.parse()?,
            "--small" => resolution = TableResolution::small(),
            _ => bail!("unknown argument `{a}`"),
        }
    }
    let ctx = GpuContext::new()?;
    println!("adapter: {}", ctx.describe());
    let precomputer = GpuPrecomputer::new(&ctx.device, &ctx.queue);
    let settings = PrecomputeSettings {
        resolution,
        ..PrecomputeSettings::converged_orders()
    };
    let mars = preset("mars").context("the mars preset")?;
    let cold = Instant::now();
    let atmosphere = precomputer.precompute(&mars, &settings)?;
    ctx.wait()?;
    println!(
        "precompute mars, --orders auto ({} orders): {:.1} ms (cold, with shader compilation)",
        atmosphere.order_contributions.len(),
        1e3 * cold.elapsed().as_secs_f64()
    );
    let mut latencies = Vec::new();
    for tau in [2.0, 0.5, 1.0] {
        let started = Instant::now();
        let a = precomputer.precompute(&mars.with_dust_optical_depth(tau), &settings)?;
        ctx.wait()?;
        latencies.push(1e3 * started.elapsed().as_secs_f64());
        drop(a);
    }
    println!(
        "τ change latency (GPU order chain, waited for): {:.1} ms median of {:?}",
        median(latencies.clone()),
        latencies
            .iter()
            .map(|l| format!("{l:.1}"))
            .collect::<Vec<_>>()
    );
    let backend = GpuBackend::from_atmosphere(ctx, atmosphere)?;
    let scene = Scene::builtin("mars-noon")?;
    let setup = Instant::now();
    let gpu_scene = GpuScene::new(backend, &scene, mars.bottom_radius_m, mars.solar_irradiance)?;
    println!(
        "terrain clipmap (CPU, once): {:.0} ms",
        1e3 * setup.elapsed().as_secs_f64()
    );
    for (w, h) in sizes {
        let t = gpu_scene.time_frames(w, h, frames)?;
        let m = |f: fn(&aresky_pipeline::timing::FrameTimes) -> Option<f64>| {
            let v: Vec<f64> = t.iter().filter_map(f).collect();
            (!v.is_empty()).then(|| median(v))
        };
        let wall = median(t.iter().map(|x| x.wall_ms).collect());
        match (m(|x| x.terrain_ms), m(|x| x.pass_ms), m(|x| x.tone_map_ms)) {
            (Some(terrain), Some(pass), Some(tone)) => {
                let gpu = terrain + pass + tone;
                println!(
                    "{w}×{h}: frame {wall:.2} ms wall ({:.0} fps); GPU: terrain {terrain:.3} ms, atmosphere pass {pass:.3} ms, tone map {tone:.3} ms; pass share {:.1} % of the GPU frame",
                    1e3 / wall,
                    100.0 * pass / gpu
                );
            }
            _ => println!(
                "{w}×{h}: frame {wall:.2} ms wall ({:.0} fps); no GPU timestamps on this adapter",
                1e3 / wall
            ),
        }
    }
    Ok(())
}
