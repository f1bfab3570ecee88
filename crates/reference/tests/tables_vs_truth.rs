//! A sample of issue 9's comparison (`docs/validation.md`), so that CI
//! catches a regression of the tables against the ground truth: a few
//! skies of `earth`, `mars-collienne` and `mars` by day, and of `mars`
//! under a low sun, near it and at twilight; tables (default size, orders
//! until converged, read as the recipe's are: single scattering integrated
//! along each ray, `precompute::multiple`) against `aresky truth`'s
//! estimator, errors net of 3σ. The bounds are today's errors with a
//! margin.

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::file::load_atmosphere_file;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::multiple::with_multiple_scattering;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_reference::{Reference, StopRule};
use glam::DVec3;
use std::sync::OnceLock;

/// The tables of a preset (default size, orders until converged, with the
/// multiple-scattering pair the recipe adds), built once per test binary
/// for `mars`, which two tests share.
fn model(name: &str) -> AtmosphereModel {
    static MARS: OnceLock<AtmosphereModel> = OnceLock::new();
    let build = || model_of(atmosphere(name));
    match name {
        "mars" => MARS.get_or_init(build).clone(),
        _ => build(),
    }
}

fn model_of(p: AtmosphereParameters) -> AtmosphereModel {
    let settings = PrecomputeSettings::converged_orders();
    let tables = precompute(&p, &settings, &|_| {}).unwrap();
    let tables = with_multiple_scattering(&p, tables, &settings).unwrap();
    let model = AtmosphereModel::new(p, tables);
    assert!(model.integrates_single_scattering());
    model
}

/// A preset, or `two-term`: `atmospheres/examples/mars-two-term-hg.toml`,
/// the paper's Mars with two-term Henyey–Greenstein aerosols.
fn atmosphere(name: &str) -> AtmosphereParameters {
    if name != "two-term" {
        return preset(name).unwrap();
    }
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../atmospheres/examples/mars-two-term-hg.toml"
    );
    let p = load_atmosphere_file(std::path::Path::new(path)).unwrap();
    assert_eq!(
        p.mie.as_ref().unwrap().phase.model_name(),
        "two-term-henyey-greenstein"
    );
    p
}

/// A sky case: camera height (m), view and sun directions.
type Case = (f64, DVec3, DVec3);

/// A direction `zenith_deg` from the zenith at `azimuth_deg` from +x.
fn direction(zenith_deg: f64, azimuth_deg: f64) -> DVec3 {
    let (z, a) = (zenith_deg.to_radians(), azimuth_deg.to_radians());
    DVec3::new(z.sin() * a.cos(), z.sin() * a.sin(), z.cos())
}

fn worst_error(name: &str) -> (f64, String) {
    let sun = DVec3::new(0.6, 0.0, 0.8); // 37° from the zenith
    let cases: Vec<Case> = [
        (2.0, DVec3::Z),
        (2.0, DVec3::new(-1.0, 0.0, 0.1)),
        (2.0, DVec3::new(0.0, 1.0, 0.3)),
        (2.0, DVec3::new(1.0, 0.2, 0.9)),
        (10_000.0, DVec3::new(-0.5, 1.0, 0.2)),
    ]
    .into_iter()
    .map(|(h, v)| (h, v, sun))
    .collect();
    worst_error_of(name, &cases, 0.005)
}

/// The largest |tables − truth| / truth over the cases and channels, less
/// 3σ of the truth (at `rel_error`), and where it is.
fn worst_error_of(name: &str, cases: &[Case], rel_error: f64) -> (f64, String) {
    let model = model(name);
    let p = &model.params;
    let reference = Reference::new(p.clone());
    let rule = StopRule {
        rel_error,
        max_seconds: 60.0,
        ..StopRule::default()
    };
    let mut worst = (0.0, String::new());
    for (i, &(h, view, sun)) in cases.iter().enumerate() {
        let camera = DVec3::Z * (p.bottom_radius_m + h);
        let (view, sun) = (view.normalize(), sun.normalize());
        let (truth, _) = reference.sky(camera, view, sun, &rule, i as u64);
        let tables = model.sky_radiance(camera, view, sun).radiance;
        for c in 0..3 {
            let e = (tables[c] - truth.mean[c]).abs() / truth.mean[c];
            // Less the truth's own uncertainty (3σ).
            let e = e - 3.0 * truth.standard_error[c] / truth.mean[c];
            if e > worst.0 {
                worst = (
                    e,
                    format!(
                        "{h} m, view {view}, sun {sun}, channel {c}: {} vs {}",
                        tables[c], truth.mean[c]
                    ),
                );
            }
        }
    }
    worst
}

#[test]
fn earth_tables_stay_near_the_truth() {
    let (e, at) = worst_error("earth");
    eprintln!("earth: worst {:.2} % at {at}", 100.0 * e);
    assert!(e < 0.02, "worst {:.2} % at {at}", 100.0 * e);
}

#[test]
fn the_papers_mars_tables_stay_near_the_truth() {
    let (e, at) = worst_error("mars-collienne");
    eprintln!("mars-collienne: worst {:.2} % at {at}", 100.0 * e);
    assert!(e < 0.02, "worst {:.2} % at {at}", 100.0 * e);
}

/// The two-term Henyey–Greenstein phase function, on the tables (its
/// function of `physics::phase`) and in the truth (sampled from its values).
#[test]
fn two_term_henyey_greenstein_tables_stay_near_the_truth() {
    let (e, at) = worst_error("two-term");
    eprintln!("two-term: worst {:.2} % at {at}", 100.0 * e);
    assert!(e < 0.02, "worst {:.2} % at {at}", 100.0 * e);
}

#[test]
fn the_dusty_mars_tables_stay_near_the_truth() {
    // +25 % before the azimuth parameterization of the 4th table axis, and
    // 8.3 % low in blue 14° from the sun before the δ-M chain's single
    // scattering correction; 0.5 % with both.
    let (e, at) = worst_error("mars");
    eprintln!("mars: worst {:.2} % at {at}", 100.0 * e);
    assert!(e < 0.02, "worst {:.2} % at {at}", 100.0 * e);
}

#[test]
fn the_dusty_mars_tables_stay_near_the_truth_under_a_low_sun_and_at_twilight() {
    // Issue 25's cases: the horizon under a low sun (2° up, 150° and 180°
    // from a sun 85° and 89° from the zenith), the aureole 3° from a low
    // sun, and twilight 2° up 60° from a sun 5° below the horizon at
    // 10 km. Targets: 3 % / 6 % at 85–90°, 5 % / 15 % at twilight.
    // Net of 3σ at 2 %: 4.5 % (the aureole in blue) with the 32 × 32
    // density; 2.2 % since (64 × 64, δ-M per channel, its beam's single
    // scattering phaseless), the horizon 150° from a sun 85° in blue; 2.4 %
    // read as the recipe's tables are (single scattering integrated, the
    // density on its own μ axis), there in green. The bound is the 85–90°
    // band's p95 target, which every case must meet.
    let (s85, s89, s95) = (
        direction(85.0, 0.0),
        direction(89.0, 0.0),
        direction(95.0, 0.0),
    );
    let near_sun = direction(82.0, 0.0);
    let cases: Vec<Case> = vec![
        (2.0, direction(88.0, 150.0), s85),
        (2.0, direction(88.0, 180.0), s89),
        (2.0, near_sun, s85),
        (10_000.0, direction(88.0, 60.0), s95),
    ];
    let (e, at) = worst_error_of("mars", &cases, 0.02);
    eprintln!(
        "mars, low sun and twilight: worst {:.2} % at {at}",
        100.0 * e
    );
    assert!(e < 0.03, "worst {:.2} % at {at}", 100.0 * e);
}
