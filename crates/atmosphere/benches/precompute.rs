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

criterion_group!(benches, bench, bench_tau, bench_wavelengths);
criterion_main!(benches);

/// Dust optical depth as a live parameter: Mie theory and the phase kernels
/// are kept; the rest is recomputed (issue target on a GPU: ≤ 50 ms).
fn bench_tau(c: &mut Criterion) {
    use aresky_atmosphere::precompute::Precomputer;
    let mut g = c.benchmark_group("dust-optical-depth");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(40))
        .warm_up_time(Duration::from_secs(1));
    let mars = preset("mars").unwrap();
    let warm = Precomputer::default();
    let s = PrecomputeSettings::with_orders(4);
    warm.precompute(&mars, &s, &|_| {}).unwrap();
    let mut tau = 0.5;
    g.bench_function("mars/change-tau/4-orders", |b| {
        b.iter(|| {
            tau = if tau == 0.5 { 0.9 } else { 0.5 };
            warm.precompute(&mars.with_dust_optical_depth(tau), &s, &|_| {})
                .unwrap()
        })
    });
    g.bench_function("mars/cold/4-orders", |b| {
        b.iter(|| precompute(&mars.with_dust_optical_depth(0.7), &s, &|_| {}).unwrap())
    });
    // `--orders auto` (issue 9's targets: ≤ 15 s cold, ≤ 8 s for a τ change).
    let auto = PrecomputeSettings::converged_orders();
    warm.precompute(&mars, &auto, &|_| {}).unwrap();
    g.bench_function("mars/change-tau/auto-orders", |b| {
        b.iter(|| {
            tau = if tau == 0.5 { 0.9 } else { 0.5 };
            warm.precompute(&mars.with_dust_optical_depth(tau), &auto, &|_| {})
                .unwrap()
        })
    });
    g.bench_function("mars/cold/auto-orders", |b| {
        b.iter(|| precompute(&mars, &auto, &|_| {}).unwrap())
    });
    g.finish();
}

/// 3 against 15 wavelengths (issue 11's target: the 15-wavelength `mars`
/// ≤ 30 s on 2 cores), the groups computed together, 4 orders (and
/// `--orders auto` for the 15-wavelength `mars`); the
/// atmosphere's Mie theory is outside the timing (it is cached after the
/// first run).
fn bench_wavelengths(c: &mut Criterion) {
    use aresky_atmosphere::precompute::precompute_groups;
    use aresky_atmosphere::spectral::{visible_wavelengths_nm, SpectralAtmosphere};
    let mut g = c.benchmark_group("wavelengths");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(120))
        .warm_up_time(Duration::from_secs(1));
    let s = PrecomputeSettings::with_orders(4);
    for name in ["mars", "earth"] {
        let p = preset(name).unwrap();
        g.bench_function(format!("{name}/3/4-orders"), |b| {
            b.iter(|| precompute(&p, &s, &|_| {}).unwrap())
        });
        let groups = SpectralAtmosphere::of(&p, visible_wavelengths_nm(15))
            .unwrap()
            .groups;
        g.bench_function(format!("{name}/15/4-orders"), |b| {
            b.iter(|| precompute_groups(&groups, &s, &|_| {}).unwrap())
        });
        if name == "mars" {
            // What a cold `aresky render` computes (the scenes' orders).
            let auto = PrecomputeSettings::converged_orders();
            g.bench_function(format!("{name}/15/auto-orders"), |b| {
                b.iter(|| precompute_groups(&groups, &auto, &|_| {}).unwrap())
            });
        }
    }
    g.finish();
}
