//! Time to a 0.3 % sky radiance (all channels) with `aresky truth`'s
//! estimator: dusty Mars (the `mars` preset, sun 60° from the zenith; the
//! issue's target is ≤ 10 s on 2 cores) and the paper's Mars.

use aresky_atmosphere::params::presets::preset;
use aresky_reference::{Reference, StopRule};
use criterion::{criterion_group, criterion_main, Criterion};
use glam::DVec3;
use std::time::Duration;

fn sky_to_0_3_percent(c: &mut Criterion) {
    let mut g = c.benchmark_group("truth_sky_0.3%");
    g.sample_size(10).measurement_time(Duration::from_secs(5));
    for name in ["mars-collienne", "mars"] {
        let reference = Reference::new(preset(name).unwrap());
        let camera = DVec3::Z * (reference.params().bottom_radius_m + 2.0);
        let sun = DVec3::new(60f64.to_radians().sin(), 0.0, 60f64.to_radians().cos());
        let view = DVec3::new(1.0, 1.0, 1.0).normalize();
        let rule = StopRule {
            rel_error: 0.003,
            max_seconds: 600.0,
            ..StopRule::default()
        };
        g.bench_function(name, |b| {
            b.iter(|| reference.sky(camera, view, sun, &rule, 1));
        });
    }
    g.finish();
}

criterion_group!(benches, sky_to_0_3_percent);
criterion_main!(benches);
