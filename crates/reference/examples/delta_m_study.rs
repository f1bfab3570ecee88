//! Where a dusty atmosphere's error lives: δ-M itself, or the tables?
//!
//! For a few of the report's cases, the truth is run twice: on the
//! atmosphere, and on its δ-M scaled twin (the one the chain computes
//! orders ≥ 2 in, `ChainParams::delta_scaled`). Away from the sun the
//! tables are the scaled twin's radiance, so
//! - the twin's truth against the atmosphere's measures δ-M itself;
//! - the twin's own tables, order by order, against the twin's truth
//!   measure the tables' numerics (their parameterisation and quadrature).
//!
//! ```sh
//! cargo run --release -p aresky-reference --example delta_m_study -- mars 0.01
//! ```
//!
//! Prints Markdown tables (errors in %, R G B; `docs/validation/
//! resolution-study.md`, fourth round): sky radiance, then the sky
//! irradiance of level ground, where the scaled twin's truth is given both
//! as its sky alone and with its stronger direct beam's excess counted as
//! sky (the light δ-M keeps in the beam reaches the ground either way).

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::order_chain::ChainParams;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_reference::validation::{down_nadir_deg, Camera, Case, View};
use aresky_reference::{Reference, StopRule};
use glam::DVec3;

fn tables(params: &AtmosphereParameters, settings: &PrecomputeSettings) -> AtmosphereModel {
    let t = precompute(params, settings, &|_| {}).expect("precompute");
    AtmosphereModel::new(params.clone(), t)
}

fn percent(a: DVec3, b: DVec3) -> String {
    let e = 100.0 * (a / b - DVec3::ONE);
    format!("{:+.1} {:+.1} {:+.1}", e.x, e.y, e.z)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("mars", String::as_str);
    let rel_error: f64 = args.get(2).map_or(0.01, |s| s.parse().expect("rel error"));
    let params = preset(name).expect("preset");
    let settings = PrecomputeSettings::converged_orders();
    let Some(twin) = params.delta_scaled(&settings.density) else {
        println!("{name}: no aerosol peak is truncated; nothing to study");
        return;
    };
    let model = tables(&params, &settings);
    // The twin's own tables of orders 1 and 1–2 (not truncated again:
    // its peak is flat).
    let twin_1 = tables(&twin, &PrecomputeSettings::with_orders(1));
    let twin_2 = tables(&twin, &PrecomputeSettings::with_orders(2));
    let (exact, scaled) = (Reference::new(params.clone()), Reference::new(twin));
    let rule = StopRule {
        rel_error,
        max_seconds: 30.0,
        ..StopRule::default()
    };
    let orbit = Camera::Orbit { altitude_m: 400e3 };
    let ground = Camera::Ground { altitude_m: 2.0 };
    let high = Camera::Ground { altitude_m: 10e3 };
    // The views the fourth round called "the limb": the ground 26° from
    // the nadir (`validation::down_nadir_deg`).
    let nadir_deg = down_nadir_deg(&params, 400e3);
    let down = |azimuth_deg| View::Down {
        nadir_deg,
        azimuth_deg,
    };
    let horizon = |azimuth_deg| View::Horizon {
        elevation_deg: 2.0,
        azimuth_deg,
    };
    let cases = [
        (orbit, 89.0, down(180.0)),
        (orbit, 85.0, down(180.0)),
        (high, 85.0, horizon(120.0)),
        (high, 85.0, horizon(60.0)),
        (ground, 85.0, horizon(180.0)),
        (ground, 45.0, View::Zenith),
    ];
    println!("| case | truth σ | tables vs truth | δ-M twin's truth vs truth | twin's tables vs its truth: order 1 | order 2 |");
    println!("|---|---:|---|---|---|---|");
    for (i, (camera, sun_zenith_deg, view)) in cases.into_iter().enumerate() {
        let case = Case {
            camera,
            sun_zenith_deg,
            view,
        };
        let g = case.geometry(&params);
        let (truth, _) = exact.sky(g.camera, g.view, g.sun, &rule, i as u64);
        let (twin_truth, _) = scaled.sky(g.camera, g.view, g.sun, &rule, i as u64);
        let at = |m: &AtmosphereModel| m.sky_radiance(g.camera, g.view, g.sun).radiance;
        let (l1, l12) = (at(&twin_1), at(&twin_2));
        println!(
            "| {} | {:.1} % | {} | {} | {} | {} |",
            case.id().replace(" | ", ", "),
            100.0 * truth.rel_error(),
            percent(at(&model), truth.mean),
            percent(twin_truth.mean, truth.mean),
            percent(l1, twin_truth.orders[0]),
            percent(l12 - l1, twin_truth.orders[1]),
        );
    }
    println!();
    println!("| sun zenith | truth σ | tables vs truth | twin's sky vs truth | twin's sky + its beam's excess vs truth |");
    println!("|---|---:|---|---|---|");
    let ground = DVec3::Z * params.bottom_radius_m;
    for (i, zenith_deg) in [45.0f64, 75.0, 85.0, 89.0].into_iter().enumerate() {
        let z = zenith_deg.to_radians();
        let sun = DVec3::new(z.sin(), 0.0, z.cos());
        let stream = 1000 + i as u64;
        let (direct, sky) = exact.irradiance(ground, DVec3::Z, sun, &rule, stream);
        let (twin_direct, twin_sky) = scaled.irradiance(ground, DVec3::Z, sun, &rule, stream);
        let tables = model.sun_and_sky_irradiance(ground, DVec3::Z, sun).1;
        println!(
            "| {zenith_deg}° | {:.1} % | {} | {} | {} |",
            100.0 * sky.rel_error(),
            percent(tables, sky.mean),
            percent(twin_sky.mean, sky.mean),
            percent(twin_sky.mean + twin_direct - direct, sky.mean),
        );
    }
}
