//! Shared helpers of the GPU tests: small-table models and a runner that
//! composites the same synthetic frame on the GPU.

#![allow(dead_code)]

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::scattering_density::DensityQuadrature;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_atmosphere::tables::TableResolution;
use aresky_composite::synthetic::SyntheticFrame;
use aresky_composite::{CompositeSettings, LinearImage};
use aresky_gpu::transfer::{
    output_texture, read_image, upload_depth, upload_rgb, upload_rgb_alpha,
};
use aresky_gpu::{AtmospherePass, GpuAtmosphere, GpuContext, PassConfig, PassInputs};
use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

/// How close a twin's GPU row must be to its Rust twin's, per output
/// component: |Δ| ≤ rel |cpu| + abs.
#[derive(Clone, Copy)]
pub struct Bound {
    pub rel: f64,
    pub abs: f64,
}

/// A function well conditioned in f32.
pub const F32: Bound = Bound {
    rel: 1e-5,
    abs: 0.0,
};

/// Inputs as the GPU sees them (f32).
pub fn f32_rows(inputs: &[[f64; 4]]) -> Vec<[f32; 4]> {
    inputs.iter().map(|r| r.map(|v| v as f32)).collect()
}

/// Checks a twin's GPU rows `gpu` (one per row of `rows`) component `k <
/// outputs` against `cpu` of the same f32 inputs: |Δ| ≤ rel |cpu| + abs ·
/// scale(input) (`scale`: the conditioning of that row). Prints the worst
/// error as a share of its bound under `name`.
pub fn check_rows(
    name: &str,
    (rows, gpu): (&[[f32; 4]], &[[f32; 4]]),
    outputs: usize,
    (bound, scale): (Bound, &dyn Fn([f64; 4]) -> f64),
    cpu: impl Fn([f64; 4]) -> [f64; 4],
) {
    let mut worst = 0.0f64;
    for (row, g) in rows.iter().zip(gpu) {
        let x = row.map(|v| v as f64);
        let want = cpu(x);
        for k in 0..outputs {
            let (g, w) = (g[k] as f64, want[k]);
            let err = (g - w).abs();
            let allowed = bound.rel * w.abs() + bound.abs * scale(x);
            assert!(
                err <= allowed,
                "{name}({x:?})[{k}]: GPU {g:e}, Rust {w:e} (|Δ| {err:e} > {allowed:e})"
            );
            if allowed > 0.0 {
                worst = worst.max(err / allowed);
            }
        }
    }
    println!(
        "{name}: {} inputs, worst error {:.0} % of its bound",
        rows.len(),
        100.0 * worst
    );
}

/// `atmospheres/examples/mars-two-term-hg.toml`: the paper's Mars with
/// two-term Henyey–Greenstein aerosols.
pub fn two_term_params() -> aresky_atmosphere::params::AtmosphereParameters {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../atmospheres/examples/mars-two-term-hg.toml"
    );
    aresky_atmosphere::params::file::load_atmosphere_file(std::path::Path::new(path)).unwrap()
}

/// A preset precomputed at the reduced resolution with `orders` orders.
pub fn small_model(name: &str, orders: usize) -> &'static AtmosphereModel {
    static MODELS: OnceLock<Mutex<HashMap<(String, usize), &'static AtmosphereModel>>> =
        OnceLock::new();
    let mut models = MODELS.get_or_init(Default::default).lock().unwrap();
    models.entry((name.to_string(), orders)).or_insert_with(|| {
        let p = preset(name).unwrap();
        let s = PrecomputeSettings {
            resolution: TableResolution::small(),
            density: DensityQuadrature::coarse(),
            ..PrecomputeSettings::with_orders(orders)
        };
        let t = precompute(&p, &s, &|_| {}).unwrap();
        Box::leak(Box::new(AtmosphereModel::new(p, t)))
    })
}

/// [`small_model`] with its table of multiple scattering alone: a model
/// that integrates single scattering along each ray, on either device.
pub fn integrated_model(name: &str, orders: usize) -> &'static AtmosphereModel {
    static MODELS: OnceLock<Mutex<HashMap<(String, usize), &'static AtmosphereModel>>> =
        OnceLock::new();
    let classic = small_model(name, orders);
    let mut models = MODELS.get_or_init(Default::default).lock().unwrap();
    models.entry((name.to_string(), orders)).or_insert_with(|| {
        let s = PrecomputeSettings {
            resolution: TableResolution::small(),
            density: DensityQuadrature::coarse(),
            ..PrecomputeSettings::with_orders(orders)
        };
        let t = aresky_atmosphere::precompute::multiple::with_multiple_scattering(
            &classic.params,
            classic.tables.clone(),
            &s,
        )
        .unwrap();
        Box::leak(Box::new(AtmosphereModel::new(classic.params.clone(), t)))
    })
}

/// Composites `frame` with the GPU pass and reads the result back.
pub fn gpu_composite(
    ctx: &GpuContext,
    pass: &AtmospherePass,
    frame: &SyntheticFrame,
    settings: &CompositeSettings,
) -> LinearImage {
    gpu_composite_shadowed(ctx, pass, frame, settings, None)
}

/// [`gpu_composite`] with the sun's visibility in the normals' alpha.
pub fn gpu_composite_shadowed(
    ctx: &GpuContext,
    pass: &AtmospherePass,
    frame: &SyntheticFrame,
    settings: &CompositeSettings,
    visibility: Option<&[f32]>,
) -> LinearImage {
    let (w, h) = (frame.color.width, frame.color.height);
    let (device, queue) = (&ctx.device, &ctx.queue);
    let color = upload_rgb(device, queue, w, h, &frame.color.data).unwrap();
    let depth = upload_depth(device, queue, w, h, &frame.depth).unwrap();
    let normals = upload_rgb_alpha(device, queue, w, h, &frame.normals, visibility).unwrap();
    let out = output_texture(device, w as u32, h as u32);
    let mut encoder = device.create_command_encoder(&Default::default());
    let inputs = PassInputs {
        color: &color,
        depth: &depth,
        normals: Some(&normals),
        camera: frame.camera,
        planet: frame.planet,
        settings: *settings,
    };
    pass.encode(&mut encoder, &inputs, &out.create_view(&Default::default()))
        .unwrap();
    queue.submit([encoder.finish()]);
    read_image(device, queue, &out).unwrap()
}

/// The atmosphere uploaded and its pass.
pub fn gpu_pass(ctx: &GpuContext, model: &AtmosphereModel) -> AtmospherePass {
    gpu_pass_with(ctx, model, PassConfig::default())
}

pub fn gpu_pass_with(
    ctx: &GpuContext,
    model: &AtmosphereModel,
    config: PassConfig,
) -> AtmospherePass {
    let t = std::time::Instant::now();
    let atmosphere = GpuAtmosphere::upload(&ctx.device, &ctx.queue, model).unwrap();
    let pass = AtmospherePass::new(&ctx.device, &atmosphere, config).unwrap();
    eprintln!("pass built in {:.2} s", t.elapsed().as_secs_f64());
    pass
}

/// PSNR (dB) of `test` against `reference`, peak = the reference's largest
/// value.
pub fn psnr(test: &LinearImage, reference: &LinearImage) -> f64 {
    let peak = reference
        .data
        .iter()
        .flat_map(|p| p.iter())
        .fold(0.0f32, |a, &b| a.max(b)) as f64;
    let mse = test
        .data
        .iter()
        .zip(&reference.data)
        .flat_map(|(a, b)| (0..3).map(move |c| (a[c] as f64 - b[c] as f64).powi(2)))
        .sum::<f64>()
        / (3 * test.data.len()) as f64;
    10.0 * (peak * peak / mse.max(1e-300)).log10()
}
