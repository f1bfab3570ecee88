//! One frame of `aresky view`'s GPU path (terrain raster, atmosphere pass,
//! tone map) on the `mars-noon` scene at 1280×720, submitted and waited
//! for. Small tables (their size does not change a frame's cost much);
//! skips with a message when there is no adapter. On lavapipe each frame
//! takes about a second.

use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::PrecomputeSettings;
use aresky_atmosphere::tables::TableResolution;
use aresky_frame::GpuContext;
use aresky_gpu::GpuPrecomputer;
use aresky_pipeline::timing::GpuScene;
use aresky_pipeline::GpuBackend;
use aresky_scene::Scene;
use criterion::{criterion_group, criterion_main, Criterion};
use std::time::Duration;

fn frame(c: &mut Criterion) {
    let ctx = match GpuContext::new() {
        Ok(ctx) => ctx,
        Err(e) => {
            eprintln!("skipping frame benchmark: {e}");
            return;
        }
    };
    eprintln!("adapter: {}", ctx.describe());
    let mars = preset("mars").unwrap();
    let settings = PrecomputeSettings {
        resolution: TableResolution::small(),
        ..PrecomputeSettings::with_orders(4)
    };
    let atmosphere = GpuPrecomputer::new(&ctx.device, &ctx.queue)
        .precompute(&mars, &settings)
        .unwrap();
    let backend = GpuBackend::from_atmosphere(ctx, atmosphere).unwrap();
    let scene = Scene::builtin("mars-noon").unwrap();
    let gpu_scene =
        GpuScene::new(backend, &scene, mars.bottom_radius_m, mars.solar_irradiance).unwrap();
    let mut group = c.benchmark_group("view");
    group.sample_size(10);
    group.bench_function("mars-noon/frame/1280x720", |b| {
        b.iter_custom(|n| {
            let t = gpu_scene.time_frames(1280, 720, n as usize).unwrap();
            Duration::from_secs_f64(t.iter().map(|x| x.wall_ms).sum::<f64>() * 1e-3)
        })
    });
    group.finish();
}

criterion_group!(benches, frame);
criterion_main!(benches);
