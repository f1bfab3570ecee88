//! One 1920×1080 Mars frame (mars-noon, Gale): the heightfield, the CPU ray
//! marcher, the GPU clipmap (its samples computed whole, the samples a
//! 10 m move brings in, and its draw: lavapipe here, skipped without an
//! adapter), and the CPU atmosphere composite with cached small tables.

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_composite::{composite, CompositeSettings, Inputs, PlanetFrame};
use aresky_scene::clipmap::gpu::GpuClipmap;
use aresky_scene::clipmap::{patch, Clipmap, Sources};
use aresky_scene::raster::GpuTerrainFrame;
use aresky_scene::shadows::SunShadows;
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
    let shadows = SunShadows::new(&hf, lighting.sun);
    let src = Sources {
        terrain: &terrain,
        shadows: Some((&hf, &shadows)),
    };
    let ground = hf.height(site);
    let clearance = camera.eye.length() - p.bottom_radius_m - ground;
    group.bench_function("terrain clipmap whole (cpu)", |b| {
        b.iter(|| Clipmap::for_camera(&camera, ground, src))
    });
    let map = Clipmap::for_camera(&camera, ground, src);
    // 10 m east: the finest levels take in new columns.
    let moved = (camera.eye + camera.east * 10.0).normalize();
    let layout = map
        .plan(moved, clearance)
        .expect("a 10 m move shifts level 0");
    group.bench_function("terrain clipmap 10 m move (cpu)", |b| {
        b.iter(|| patch(&map.layout, layout.clone(), src))
    });
    match aresky_gpu::GpuContext::new() {
        Ok(ctx) => {
            eprintln!("adapter: {}", ctx.describe());
            let gpu = GpuClipmap::new(&ctx.device, &ctx.queue, &map);
            // At full size, and at 320 × 180 (where vertices dominate).
            for (w, h) in [(cam.width, cam.height), (320, 180)] {
                let targets = GpuTerrainFrame::new(&ctx.device, w as u32, h as u32);
                let camera = aresky_scene::SceneCamera {
                    width: w,
                    height: h,
                    ..cam
                }
                .place(p.bottom_radius_m, hf.height(site));
                group.bench_function(format!("terrain clipmap draw {w}x{h} (gpu)"), |b| {
                    b.iter(|| {
                        let mut encoder = ctx.device.create_command_encoder(&Default::default());
                        gpu.encode(&ctx.queue, &mut encoder, &map, &camera, &lighting, &targets);
                        ctx.queue.submit([encoder.finish()]);
                        ctx.wait().unwrap();
                    })
                });
            }
        }
        Err(e) => eprintln!("skipping the GPU clipmap: {e}"),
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
                    sun_visibility: None,
                },
            )
            .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, frame);
criterion_main!(benches);
