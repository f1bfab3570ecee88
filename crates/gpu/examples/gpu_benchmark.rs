//! Times the GPU precomputation and the atmosphere pass and prints one JSON
//! object per figure (GPU timestamps where the adapter has them, wall clock
//! otherwise):
//!
//! ```text
//! cargo run --release -p aresky-gpu --example gpu_benchmark [-- --quick]
//! ```
//!
//! `--quick` uses the reduced table resolution and 960×540 / 1920×1080
//! frames (for lavapipe); `--runs N` sets the repetitions (default 5).

use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::PrecomputeSettings;
use aresky_atmosphere::tables::TableResolution;
use aresky_gpu::timing::GpuTimer;
use aresky_gpu::{AtmospherePass, GpuContext, GpuPrecomputer, PassConfig};
use pass_frame::PassFrame;
use std::time::Instant;

#[path = "../benches/pass_frame/mod.rs"]
mod pass_frame;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn report(what: &str, wall_ms: f64, gpu_ms: Option<f64>) {
    let gpu = gpu_ms.map_or("null".to_string(), |g| format!("{g:.3}"));
    println!("{{\"what\": \"{what}\", \"wall_ms\": {wall_ms:.3}, \"gpu_ms\": {gpu}}}");
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let quick = std::env::args().any(|a| a == "--quick");
    let ctx = GpuContext::new()?;
    println!("{{\"adapter\": \"{}\"}}", ctx.describe());
    let timer = GpuTimer::new(&ctx);
    let encoder_timer = timer.as_ref().filter(|t| t.inside_encoders);
    let t = Instant::now();
    let gpu = GpuPrecomputer::new(&ctx.device, &ctx.queue);
    report(
        "compile precompute pipelines",
        t.elapsed().as_secs_f64() * 1e3,
        None,
    );
    let resolution = if quick {
        TableResolution::small()
    } else {
        TableResolution::default()
    };
    let settings = PrecomputeSettings {
        resolution,
        ..PrecomputeSettings::with_orders(4)
    };
    let args: Vec<String> = std::env::args().collect();
    let runs = args
        .iter()
        .position(|a| a == "--runs")
        .and_then(|i| args.get(i + 1))
        .and_then(|n| n.parse::<usize>().ok())
        .unwrap_or(if quick { 2 } else { 5 })
        .max(1);
    let mut mars_tables = None;
    for name in ["earth", "mars-collienne", "mars"] {
        let params = preset(name).ok_or("unknown preset")?;
        // The first run computes the phase kernels on the CPU (cached).
        let t = Instant::now();
        gpu.precompute(&params, &settings)?;
        ctx.wait()?;
        report(
            &format!("{name}: first precompute, 4 orders (with CPU phase kernels)"),
            t.elapsed().as_secs_f64() * 1e3,
            None,
        );
        let (mut wall, mut gpu_ms) = (Vec::new(), Vec::new());
        for _ in 0..runs {
            let t = Instant::now();
            let a = gpu.precompute_timed(&params, &settings, encoder_timer)?;
            ctx.wait()?;
            wall.push(t.elapsed().as_secs_f64() * 1e3);
            if let Some(tm) = encoder_timer {
                gpu_ms.push(tm.read_ms(&ctx.device)?);
            }
            if name == "mars" {
                mars_tables = Some(a);
            }
        }
        report(
            &format!("{name}: precompute, 4 orders"),
            median(wall),
            (!gpu_ms.is_empty()).then(|| median(gpu_ms)),
        );
    }
    // Dust optical depth as a live parameter: only the amounts change, the
    // phase kernels are reused.
    let mars = preset("mars").ok_or("unknown preset")?;
    let (mut wall, mut gpu_ms) = (Vec::new(), Vec::new());
    for (i, tau) in [0.3, 0.9, 1.5, 0.5, 2.0]
        .iter()
        .take(runs.max(3))
        .enumerate()
    {
        let p = mars.with_dust_optical_depth(*tau);
        let t = Instant::now();
        gpu.precompute_timed(&p, &settings, encoder_timer)?;
        ctx.wait()?;
        if i > 0 {
            wall.push(t.elapsed().as_secs_f64() * 1e3);
            if let Some(tm) = encoder_timer {
                gpu_ms.push(tm.read_ms(&ctx.device)?);
            }
        }
    }
    report(
        "mars: dust optical depth changed, 4 orders",
        median(wall),
        (!gpu_ms.is_empty()).then(|| median(gpu_ms)),
    );

    let atmosphere = mars_tables.expect("mars was precomputed");
    let pass = AtmospherePass::new(&ctx.device, &atmosphere, PassConfig::default())?;
    let sizes: &[(usize, usize)] = if quick {
        &[(960, 540), (1920, 1080)]
    } else {
        &[(1920, 1080), (3840, 2160)]
    };
    for &(w, h) in sizes {
        let frame = PassFrame::new(&ctx, (w, h), atmosphere.params.bottom_radius_m)?;
        let (mut wall, mut gpu_ms) = (Vec::new(), Vec::new());
        for i in 0..runs + 1 {
            let (wall_ms, frame_gpu_ms) = frame.run(&ctx, &pass, timer.as_ref())?;
            if i > 0 {
                wall.push(wall_ms);
                gpu_ms.extend(frame_gpu_ms);
            }
        }
        report(
            &format!("mars pass {w}x{h}"),
            median(wall),
            (!gpu_ms.is_empty()).then(|| median(gpu_ms)),
        );
    }
    Ok(())
}
