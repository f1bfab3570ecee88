//! Full precomputation at the default resolution, 4 orders (issue target:
//! ≤ 10 s on 2 cores), Earth and Mars.

use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use criterion::{criterion_group, criterion_main, Criterion};
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("precompute");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(60))
        .warm_up_time(Duration::from_secs(1));
    for name in ["earth", "mars-collienne"] {
        let p = preset(name).unwrap();
        let s = PrecomputeSettings::with_orders(4);
        g.bench_function(format!("{name}/default/4-orders"), |b| {
            b.iter(|| precompute(&p, &s, &|_| {}).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
