//! A sample of issue 9's comparison (`docs/validation.md`), so that CI
//! catches a regression of the tables against the ground truth: a few
//! skies of `earth`, `mars-collienne` and `mars` by day, tables (default
//! size, orders until converged) against `aresky truth`'s estimator at
//! 0.5 %, errors net of 3σ. The bounds are today's errors with a margin.

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_reference::{Reference, StopRule};
use glam::DVec3;

fn worst_error(name: &str) -> (f64, String) {
    let p = preset(name).unwrap();
    let tables = precompute(&p, &PrecomputeSettings::converged_orders(), &|_| {}).unwrap();
    let model = AtmosphereModel::new(p.clone(), tables);
    let reference = Reference::new(p.clone());
    let rule = StopRule {
        rel_error: 0.005,
        max_seconds: 60.0,
        ..StopRule::default()
    };
    let sun = DVec3::new(0.6, 0.0, 0.8); // 37° from the zenith
    let mut worst = (0.0, String::new());
    for (i, (h, view)) in [
        (2.0, DVec3::Z),
        (2.0, DVec3::new(-1.0, 0.0, 0.1)),
        (2.0, DVec3::new(0.0, 1.0, 0.3)),
        (2.0, DVec3::new(1.0, 0.2, 0.9)),
        (10_000.0, DVec3::new(-0.5, 1.0, 0.2)),
    ]
    .into_iter()
    .enumerate()
    {
        let camera = DVec3::Z * (p.bottom_radius_m + h);
        let view = view.normalize();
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
                        "{h} m, view {view}, channel {c}: {} vs {}",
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

#[test]
fn the_dusty_mars_tables_stay_near_the_truth() {
    // +25 % before the azimuth parameterization of the 4th table axis, and
    // 8.3 % low in blue 14° from the sun before the δ-M chain's single
    // scattering correction; 0.5 % with both.
    let (e, at) = worst_error("mars");
    eprintln!("mars: worst {:.2} % at {at}", 100.0 * e);
    assert!(e < 0.02, "worst {:.2} % at {at}", 100.0 * e);
}
