//! One 1920×1080 Mars frame (mars-noon, Gale): the heightfield, the CPU ray
//! marcher, the GPU raster (lavapipe here; skipped without an adapter), and
//! the CPU atmosphere composite with cached small tables.

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_composite::{composite, CompositeSettings, Inputs, PlanetFrame};
use aresky_scene::raster::{build_mesh, render_gpu};
use aresky_scene::{render, Heightfield, Lighting, Scene, Shading};
use criterion::{criterion_group, criterion_main, Criterion};
use glam::{DQuat, DVec3};

fn frame(c: &mut Criterion) {
    let p = preset("mars").unwrap();
    let scene = Scene::builtin("mars-noon").unwrap();
    let mut cam = scene.camera;
    cam.width = 1920;
    cam.height = 1080;
    let site = aresky_scene::terrain::direction(cam.latitude_deg, cam.longitude_deg);
    let terrain = aresky_scene::presets::terrain("gale", p.bottom_radius_m, 7, site).unwrap();
    let mut group = c.benchmark_group("mars-noon 1920x1080");
    group.sample_size(10);
    group.bench_function("heightfield", |b| {
        b.iter(|| Heightfield::new(&terrain, site, 0.5, 3.0e6))
    });
    let hf = Heightfield::new(&terrain, site, 0.5, 3.0e6);
    let camera = cam.place(p.bottom_radius_m, hf.height(site));
    let lighting = Lighting {
        sun: (camera.up * 0.9 + camera.north * 0.4).normalize(),
        sun_irradiance: p.solar_irradiance,
        shading: Shading::Lit,
    };
    group.bench_function("terrain cpu", |b| {
        b.iter(|| render(&hf, &terrain, &camera, &lighting, &|| {}))
    });
    match aresky_gpu::GpuContext::new() {
        Ok(ctx) => {
            eprintln!("adapter: {}", ctx.describe());
            group.bench_function("terrain gpu mesh (cpu)", |b| {
                b.iter(|| build_mesh(&hf, &terrain, camera.eye, &lighting))
            });
            let mesh = build_mesh(&hf, &terrain, camera.eye, &lighting);
            group.bench_function("terrain gpu raster", |b| {
                b.iter(|| {
                    let f = render_gpu(&ctx, &mesh, &camera);
                    ctx.wait().unwrap();
                    f
                })
            });
        }
        Err(e) => eprintln!("skipping GPU raster: {e}"),
    }
    let settings = PrecomputeSettings::with_orders(4);
    let model = AtmosphereModel::new(p.clone(), precompute(&p, &settings, &|_| {}).unwrap());
    let f = render(&hf, &terrain, &camera, &lighting, &|| {});
    let planet = PlanetFrame {
        center: DVec3::ZERO,
        orientation: DQuat::IDENTITY,
        metres_per_unit: 1.0,
    };
    group.bench_function("atmosphere cpu", |b| {
        b.iter(|| {
            composite(
                &model,
                &camera.frame,
                &planet,
                &CompositeSettings::new(lighting.sun),
                &Inputs {
                    color: &f.color,
                    depth: &f.depth,
                    normals: None,
                },
            )
            .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, frame);
criterion_main!(benches);
