//! Times each stage of a precomputation, for finding what to speed up
//! (the benchmarks in `benches/precompute.rs` give the totals):
//!
//! `cargo run --release -p aresky-atmosphere --example precompute_stages -- [PRESET] [4|auto] [WAVELENGTHS] [check]`
//!
//! With WAVELENGTHS > 3 the preset's spectral form is precomputed, all
//! groups together; `check` then also computes each group alone and says
//! whether its tables are identical.

use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::{precompute, precompute_groups, PrecomputeSettings, Stage};
use aresky_atmosphere::spectral::{visible_wavelengths_nm, SpectralAtmosphere};
use std::sync::Mutex;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map(String::as_str).unwrap_or("mars");
    let settings = match args.get(2).map(String::as_str) {
        Some("auto") => PrecomputeSettings::converged_orders(),
        Some(n) => PrecomputeSettings::with_orders(n.parse().expect("orders: a number or auto")),
        None => PrecomputeSettings::with_orders(4),
    };
    let n: usize = args.get(3).map_or(3, |s| s.parse().expect("wavelengths"));
    let check = args.get(4).is_some_and(|s| s == "check");
    let params = preset(name).expect("a preset name");
    let started = Instant::now();
    let groups = if n == 3 {
        vec![params]
    } else {
        SpectralAtmosphere::of(&params, visible_wavelengths_nm(n))
            .expect("a spectral preset")
            .groups
    };
    eprintln!(
        "atmosphere ({} groups): {:.2} s",
        groups.len(),
        started.elapsed().as_secs_f64()
    );
    let last = Mutex::new((Instant::now(), Stage::Transmittance));
    let started = Instant::now();
    let sets = precompute_groups(&groups, &settings, &|stage| {
        let mut l = last.lock().expect("lock");
        eprintln!("  {:?}: {:.2} s", l.1, l.0.elapsed().as_secs_f64());
        *l = (Instant::now(), stage);
    })
    .expect("precomputation");
    eprintln!(
        "precomputation: {:.2} s, {} orders",
        started.elapsed().as_secs_f64(),
        sets[0].order_contributions.len()
    );
    let shares: Vec<String> = sets[0]
        .order_contributions
        .iter()
        .map(|c| format!("{c:.4}"))
        .collect();
    eprintln!(
        "order shares: {}; tail {:.5}",
        shares.join(" "),
        sets[0].extrapolated_tail
    );
    if check {
        for (i, (g, set)) in groups.iter().zip(&sets).enumerate() {
            let alone = precompute(g, &settings, &|_| {}).expect("precomputation");
            let same = alone.scattering == set.scattering
                && alone.irradiance == set.irradiance
                && alone.single_mie_scattering == set.single_mie_scattering
                && alone.optical_depth == set.optical_depth;
            eprintln!("group {i}: identical alone: {same}");
        }
    }
}
