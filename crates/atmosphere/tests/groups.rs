//! Wavelength groups precomputed together share their geometry but must
//! give each group the tables it gets alone: bit for bit where their rays
//! are cut alike (groups of which only some need the δ-M scaling, a warm
//! precomputer against a cold one), within the ray quadrature's error
//! where all groups' extinction cuts them (the spectral Mars); groups of
//! different atmospheres are refused.

use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::physics::phase::PhaseFunction;
use aresky_atmosphere::precompute::{
    precompute, precompute_groups, PrecomputeSettings, Precomputer,
};
use aresky_atmosphere::spectral::{visible_wavelengths_nm, SpectralAtmosphere};
use aresky_atmosphere::tables::{TableResolution, TableSet};
use glam::DVec3;

fn settings() -> PrecomputeSettings {
    PrecomputeSettings {
        resolution: TableResolution::small(),
        ..PrecomputeSettings::with_orders(3)
    }
}

/// The wavelength groups of `params`' spectral form at `n` wavelengths.
fn groups_of(params: &AtmosphereParameters, n: usize) -> Vec<AtmosphereParameters> {
    SpectralAtmosphere::of(params, visible_wavelengths_nm(n))
        .unwrap()
        .groups
}

/// Largest relative difference of two tables' values (over a floor of
/// 1e-4 of the largest, as in the GPU's comparison with the CPU).
fn worst_difference(a: &[f32], b: &[f32]) -> f64 {
    let peak = b.iter().fold(0.0f32, |m, v| m.max(v.abs())) as f64;
    a.iter()
        .zip(b)
        .map(|(&x, &y)| (x as f64 - y as f64).abs() / (y.abs() as f64).max(1e-4 * peak))
        .fold(0.0, f64::max)
}

/// Groups computed together cut their rays by the extinction of all of
/// them (`path::ExtinctionEnvelope`: they share their nodes), so a group
/// alone, cut by its own, has its nodes elsewhere. Measured (spectral Mars
/// at 6 and 15 wavelengths, small tables): up to 0.41 %, at rays that meet
/// the ground, toward the sun's azimuth, where a piece holds the view's and
/// the sun's transmittance at once and the two node sets sample them
/// differently: the ray quadrature's own error. With the scattering
/// density on its own μ axis, uniform in angle (2.9° between texels in
/// these small tables, `ScatteringGrid::density_texel_mu`), the nodes read
/// it between texels differently too: 0.63 % at a ground ray near the
/// horizon (r texel 5, μ texel 8); with thin dust truncated at 1.8° (3.5°
/// before), the orders ≥ 2 keep nearly all of its forward peak, and the
/// most is 0.87 % (r texel 3, a ground ray at μ texel 54, μs texel 3, the
/// fourth channel, 2e-3 of the table's largest value). The bound, 1.2 %,
/// covers that. Light copied from one group into another would move them
/// by the groups' own difference instead. The transmittance does not depend on the cuts.
fn assert_tables_of_the_same_light(together: &TableSet, alone: &TableSet, what: &str) {
    let pairs = [
        (
            "scattering",
            &together.scattering.data,
            &alone.scattering.data,
        ),
        (
            "irradiance",
            &together.irradiance.data,
            &alone.irradiance.data,
        ),
        (
            "single Mie",
            &together.single_mie_scattering.data,
            &alone.single_mie_scattering.data,
        ),
    ];
    for (name, a, b) in pairs {
        let w = worst_difference(a, b);
        println!("{what}: {name} together vs alone {w:.2e}");
        assert!(w < 1.2e-2, "{what}: {name} {w:.2e}");
    }
    assert!(
        together.optical_depth == alone.optical_depth,
        "{what}: optical depth"
    );
}

fn assert_same_tables(together: &TableSet, alone: &TableSet, what: &str) {
    assert!(
        together.scattering == alone.scattering,
        "{what}: scattering"
    );
    assert!(
        together.irradiance == alone.irradiance,
        "{what}: irradiance"
    );
    assert!(
        together.single_mie_scattering == alone.single_mie_scattering,
        "{what}: single Mie"
    );
    assert!(
        together.optical_depth == alone.optical_depth,
        "{what}: optical depth"
    );
}

#[test]
fn spectral_groups_computed_together_equal_each_group_alone() {
    let atm = SpectralAtmosphere::mars("mars", 0.6, visible_wavelengths_nm(6)).unwrap();
    let s = settings();
    let together = precompute_groups(&atm.groups, &s, &|_| {}).unwrap();
    assert_eq!(together.len(), 2);
    for (i, (g, t)) in atm.groups.iter().zip(&together).enumerate() {
        let alone = precompute(g, &s, &|_| {}).unwrap();
        assert_tables_of_the_same_light(t, &alone, &format!("group {i}"));
    }
    // The groups differ: sharing did not copy one group's light into another.
    assert!(together[0].scattering != together[1].scattering);
}

#[test]
fn a_group_without_a_narrow_peak_is_unchanged_beside_a_scaled_one() {
    let dusty = preset("mars").unwrap();
    let mut broad = dusty.clone();
    broad.name = "broad".into();
    broad.dust = None;
    let mie = broad.mie.as_mut().unwrap();
    mie.phase = PhaseFunction::HenyeyGreenstein {
        g: DVec3::splat(0.3),
    };
    let s = settings();
    let together = precompute_groups(&[dusty.clone(), broad.clone()], &s, &|_| {}).unwrap();
    assert_same_tables(
        &together[0],
        &precompute(&dusty, &s, &|_| {}).unwrap(),
        "scaled group",
    );
    assert_same_tables(
        &together[1],
        &precompute(&broad, &s, &|_| {}).unwrap(),
        "unscaled group",
    );
}

#[test]
fn groups_of_different_atmospheres_are_refused() {
    let mars = preset("mars").unwrap();
    let mut other = mars.clone();
    other.top_radius_m += 1000.0;
    let err = precompute_groups(&[mars, other], &settings(), &|_| {}).expect_err("refused");
    let msg = err.to_string();
    assert!(msg.contains("groups") && msg.contains("geometry"), "{msg}");
    assert!(precompute_groups(&[], &settings(), &|_| {}).is_err());
}

/// A warm precomputer reuses the groups' phase kernels (all of them cached:
/// nothing is left to compute, which once panicked) and gives the tables a
/// cold run gives, for the same atmosphere again and for another τ.
#[test]
fn a_warm_precomputer_reuses_every_kernel_and_matches_a_cold_run() {
    let mars = preset("mars").unwrap();
    let groups = groups_of(&mars, 6);
    let warm = Precomputer::default();
    warm.precompute_groups(&groups, &settings(), &|_| {})
        .unwrap();
    let warm_matches_cold = |groups: &[AtmosphereParameters], what: &str| {
        let w = warm
            .precompute_groups(groups, &settings(), &|_| {})
            .unwrap();
        let c = precompute_groups(groups, &settings(), &|_| {}).unwrap();
        for (g, (a, c)) in w.iter().zip(&c).enumerate() {
            assert_same_tables(a, c, &format!("group {g} {what}"));
        }
    };
    warm_matches_cold(&groups, "again");
    warm_matches_cold(
        &groups_of(&mars.with_dust_optical_depth(1.2), 6),
        "at τ 1.2",
    );
}

/// With `--orders auto` the groups computed together stop once every group
/// has converged by its own test, each with its own geometric tail: as
/// many orders as the slowest group alone, and a group that needs that
/// many alone gets exactly its own tables (the summed series of all groups
/// used to run 2 orders longer, its ratio drifting).
#[test]
fn groups_together_converge_as_each_does_alone() {
    let mars = preset("mars").unwrap();
    let groups = groups_of(&mars, 15);
    let s = PrecomputeSettings {
        resolution: TableResolution::small(),
        ..PrecomputeSettings::converged_orders()
    };
    let alone: Vec<TableSet> = groups
        .iter()
        .map(|p| precompute(p, &s, &|_| {}).unwrap())
        .collect();
    let orders: Vec<usize> = alone.iter().map(|t| t.order_contributions.len()).collect();
    let together = precompute_groups(&groups, &s, &|_| {}).unwrap();
    let slowest = *orders.iter().max().unwrap();
    println!(
        "alone: {orders:?} orders; together: {}",
        together[0].order_contributions.len()
    );
    assert_eq!(together[0].order_contributions.len(), slowest);
    let mut matched = 0;
    for (g, (t, a)) in together.iter().zip(&alone).enumerate() {
        if orders[g] == slowest {
            assert_tables_of_the_same_light(t, a, &format!("group {g}"));
            matched += 1;
        }
    }
    assert!(matched >= 1);
}
