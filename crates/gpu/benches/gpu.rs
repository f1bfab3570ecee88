//! GPU precomputation and atmosphere pass. Measured with GPU timestamps
//! where the adapter has them (`iter_custom`), wall clock otherwise. Skips
//! with a message when there is no adapter. On lavapipe (a CPU) each
//! iteration takes seconds.

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::multiple::with_multiple_scattering;
use aresky_atmosphere::precompute::PrecomputeSettings;
use aresky_atmosphere::spectral::{visible_wavelengths_nm, SpectralAtmosphere};
use aresky_atmosphere::tables::TableResolution;
use aresky_gpu::timing::GpuTimer;
use aresky_gpu::{AtmospherePass, GpuAtmosphere, GpuContext, GpuPrecomputer, PassConfig};
use criterion::{criterion_group, criterion_main, Criterion};
use pass_frame::PassFrame;
use std::time::{Duration, Instant};

mod pass_frame;

fn gpu(c: &mut Criterion) {
    let ctx = match GpuContext::new() {
        Ok(ctx) => ctx,
        Err(e) => {
            eprintln!("skipping GPU benchmarks: {e}");
            return;
        }
    };
    eprintln!("adapter: {}", ctx.describe());
    let timer = GpuTimer::new(&ctx);
    let encoder_timer = timer.as_ref().filter(|t| t.inside_encoders);
    let precomputer = GpuPrecomputer::new(&ctx.device, &ctx.queue);
    let mut group = c.benchmark_group("gpu");
    group.sample_size(10);
    let mars = preset("mars").unwrap();
    for (label, resolution) in [
        ("small", TableResolution::small()),
        ("default", TableResolution::default()),
    ] {
        let settings = PrecomputeSettings {
            resolution,
            ..PrecomputeSettings::with_orders(4)
        };
        precomputer.precompute(&mars, &settings).unwrap(); // phase kernels
        group.bench_function(format!("precompute mars {label} 4 orders"), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let t = Instant::now();
                    precomputer
                        .precompute_timed(&mars, &settings, encoder_timer)
                        .unwrap();
                    ctx.wait().unwrap();
                    total += match encoder_timer {
                        Some(tm) => {
                            Duration::from_secs_f64(tm.read_ms(&ctx.device).unwrap() * 1e-3)
                        }
                        None => t.elapsed(),
                    };
                }
                total
            })
        });
    }
    // 3 against 15 wavelengths (issue 11): the spectral groups one after
    // another, read back (as the view folds them into luminance). Small
    // tables on a CPU driver, where default ones take minutes a group.
    let cpu_driver = ctx.is_cpu_driver();
    let resolution = if cpu_driver {
        TableResolution::small()
    } else {
        TableResolution::default()
    };
    let label = if cpu_driver { "small" } else { "default" };
    let settings = PrecomputeSettings {
        resolution,
        ..PrecomputeSettings::with_orders(4)
    };
    let spectral = SpectralAtmosphere::of(&mars, visible_wavelengths_nm(15)).unwrap();
    precomputer
        .precompute_spectral(spectral.clone(), &settings)
        .unwrap(); // every group's phase kernels
    group.bench_function(
        format!("precompute mars 15 wavelengths {label} 4 orders"),
        |b| {
            b.iter(|| {
                precomputer
                    .precompute_spectral(spectral.clone(), &settings)
                    .unwrap()
            })
        },
    );
    // The pass over the classic tables (single scattering read from them),
    // and over tables of multiple scattering alone with single scattering
    // integrated along each pixel's ray (the CPU's model, uploaded).
    let settings = PrecomputeSettings::with_orders(4);
    let atmosphere = precomputer.precompute(&mars, &settings).unwrap();
    let classic = atmosphere.read_tables(&ctx.device, &ctx.queue).unwrap();
    let integrated = AtmosphereModel::new(
        mars.clone(),
        with_multiple_scattering(&mars, classic, &settings).unwrap(),
    );
    let integrated = GpuAtmosphere::upload(&ctx.device, &ctx.queue, &integrated).unwrap();
    for (label, atmosphere) in [("", &atmosphere), (" single integrated", &integrated)] {
        let pass = AtmospherePass::new(&ctx.device, atmosphere, PassConfig::default()).unwrap();
        for (w, h) in [(1920, 1080), (3840, 2160)] {
            let name = format!("pass mars {w}x{h}{label}");
            bench_pass(
                &mut group,
                &ctx,
                timer.as_ref(),
                &pass,
                &name,
                (w, h),
                &mars,
            );
        }
    }
    group.finish();
}

/// The pass over a w × h synthetic frame from 2 m above Mars, with GPU
/// timestamps where the adapter has them.
fn bench_pass(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    ctx: &GpuContext,
    timer: Option<&GpuTimer>,
    pass: &AtmospherePass,
    name: &str,
    (w, h): (usize, usize),
    mars: &aresky_atmosphere::params::AtmosphereParameters,
) {
    let frame = PassFrame::new(ctx, (w, h), mars.bottom_radius_m).unwrap();
    group.bench_function(name, |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                let (wall_ms, gpu_ms) = frame.run(ctx, pass, timer).unwrap();
                total += Duration::from_secs_f64(gpu_ms.unwrap_or(wall_ms) * 1e-3);
            }
            total
        })
    });
}

criterion_group!(benches, gpu);
criterion_main!(benches);
