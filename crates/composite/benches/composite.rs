//! The CPU compositing at 1920×1080 (issue target: ≤ 30 ms on 2 cores):
//! a ground view, half sky, half terrain.

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_composite::*;
use criterion::{criterion_group, criterion_main, Criterion};
use glam::{DQuat, DVec3};
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let p = preset("mars").unwrap();
    let model = AtmosphereModel::new(
        p.clone(),
        precompute(&p, &PrecomputeSettings::default(), &|_| {}).unwrap(),
    );
    let (w, h) = (1920, 1080);
    let eye = DVec3::Z * (p.bottom_radius_m + 2.0);
    let view = glam::dcamera::rh::view::look_at_mat4(eye, eye + DVec3::X, DVec3::Z);
    let projection = glam::dcamera::rh::proj::directx::perspective_infinite_reverse(
        1.0,
        w as f64 / h as f64,
        0.1,
    );
    let camera = CameraFrame {
        view,
        projection,
        depth: DepthConvention::ReversedZ,
    };
    let planet = PlanetFrame {
        center: DVec3::ZERO,
        orientation: DQuat::IDENTITY,
        metres_per_unit: 1.0,
    };
    let mut color = LinearImage::new(w, h);
    color.data.iter_mut().for_each(|c| *c = [0.05, 0.03, 0.02]);
    // Lower half: terrain 1 km to 20 km away (depth ≈ near / distance).
    let depth: Vec<f32> = (0..w * h)
        .map(|i| {
            let y = i / w;
            if y < h / 2 {
                0.0
            } else {
                (0.1 / (1000.0 + 19_000.0 * (h - y) as f64 / (h / 2) as f64)) as f32
            }
        })
        .collect();
    let settings = CompositeSettings::new(DVec3::new(0.3, 0.2, 0.9));
    let inputs = Inputs {
        color: &color,
        depth: &depth,
        normals: None,
        sun_visibility: None,
    };
    let mut g = c.benchmark_group("composite");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("cpu/1920x1080/mars", |b| {
        b.iter(|| composite(&model, &camera, &planet, &settings, &inputs).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
