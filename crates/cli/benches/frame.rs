//! One whole 1920×1080 frame of `aresky render mars-noon --device cpu`, as
//! the command renders it: the scene's spectral atmosphere from the table
//! cache (computed on the first run) at the site's ground, the heightfield
//! built anew each frame, the CPU ray marcher and the CPU atmosphere pass
//! (PNG encoding left out). The stages' mean times are printed after.

use aresky_cli::options::{Device, TableArgs};
use aresky_cli::render::{load_scene, scene_model, scene_params};
use aresky_pipeline::{Backend, FramePipeline};
use criterion::{criterion_group, criterion_main, Criterion};
use std::cell::RefCell;

fn frame(c: &mut Criterion) {
    let mut scene = load_scene("mars-noon").expect("built-in scene");
    (scene.camera.width, scene.camera.height) = (1920, 1080);
    let tables = TableArgs {
        resolution: "default".into(),
        no_cache: false,
        wavelengths: None,
        precompute_device: Device::Cpu,
    };
    let params = scene_params(&scene).expect("the scene's atmosphere");
    let model = scene_model(&scene, &tables, params, true)
        .expect("the scene's atmosphere")
        .1
        .model;
    let (camera, sun) = scene.at_frame(0, 1).expect("the scene's sun");
    let mut pipeline = FramePipeline::new(model, Backend::Cpu);
    let stages = RefCell::new(Vec::new());
    let mut group = c.benchmark_group("render mars-noon");
    group.sample_size(10);
    group.bench_function("1920x1080 cpu frame", |b| {
        b.iter(|| {
            pipeline.forget_terrain();
            let f = pipeline
                .render(&scene, &camera, &sun, false, &|| {})
                .expect("frame");
            let t = f.timings;
            stages
                .borrow_mut()
                .push([t.heightfield_s, t.terrain_s, t.atmosphere_s]);
            f
        })
    });
    group.finish();
    let s = stages.borrow();
    if !s.is_empty() {
        let mean = |k: usize| s.iter().map(|v| v[k]).sum::<f64>() / s.len() as f64;
        eprintln!(
            "stages, mean of {} frames: heightfield {:.2} s, terrain {:.2} s, atmosphere {:.2} s",
            s.len(),
            mean(0),
            mean(1),
            mean(2)
        );
    }
}

criterion_group!(benches, frame);
criterion_main!(benches);
