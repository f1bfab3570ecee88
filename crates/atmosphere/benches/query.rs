//! Queries from loaded tables, one thread (issue target: ≥ 1 million sky
//! radiance queries per second per core, from the classic tables), and
//! with single scattering integrated along each ray (`integrated/…`).

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::multiple::with_multiple_scattering;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use glam::DVec3;
use std::hint::black_box;

/// Deterministic pseudo-random unit vectors (xorshift), upper half biased.
fn directions(n: usize, seed: u64) -> Vec<DVec3> {
    let mut s = seed;
    let mut next = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            let z = 2.0 * next() - 0.8;
            let phi = 2.0 * std::f64::consts::PI * next();
            let s = (1.0 - z.min(1.0) * z.min(1.0)).max(0.0).sqrt();
            DVec3::new(s * phi.cos(), s * phi.sin(), z.min(1.0))
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let p = preset("mars-collienne").unwrap();
    let settings = PrecomputeSettings::default();
    let tables = precompute(&p, &settings, &|_| {}).unwrap();
    let integrated = AtmosphereModel::new(
        p.clone(),
        with_multiple_scattering(&p, tables, &settings).unwrap(),
    );
    let model = integrated.clone().classic();
    let cam = DVec3::new(0.0, 0.0, p.bottom_radius_m + 2.0);
    let views = directions(4096, 0x9e37_79b9_7f4a_7c15);
    let suns = directions(4096, 0x1234_5678_9abc_def1);
    let mut g = c.benchmark_group("query");
    g.throughput(Throughput::Elements(views.len() as u64));
    for (prefix, m) in [("", &model), ("integrated/", &integrated)] {
        g.bench_function(format!("{prefix}sky_radiance"), |b| {
            b.iter(|| {
                let mut acc = DVec3::ZERO;
                for (v, s) in views.iter().zip(&suns) {
                    acc += m.sky_radiance(cam, *v, *s).radiance;
                }
                black_box(acc)
            })
        });
        g.bench_function(format!("{prefix}sky_radiance_to_point"), |b| {
            b.iter(|| {
                let mut acc = DVec3::ZERO;
                for (v, s) in views.iter().zip(&suns) {
                    acc += m
                        .sky_radiance_to_point(cam, cam + *v * 20_000.0, *s)
                        .radiance;
                }
                black_box(acc)
            })
        });
    }
    g.bench_function("sun_and_sky_irradiance", |b| {
        b.iter(|| {
            let mut acc = DVec3::ZERO;
            for s in &suns {
                let (a, k) = model.sun_and_sky_irradiance(cam, DVec3::Z, *s);
                acc += a + k;
            }
            black_box(acc)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
