//! How sky radiance changes from scattering order to order.
//!
//! `cargo run --release -p aresky-atmosphere --example order_convergence -- <preset|file> [max_orders]`
//!
//! Prints, for a few views from the ground at a high and a low sun, the
//! relative change of radiance (green channel) that each added order brings.

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::presets::preset_or_file;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use glam::DVec3;

fn direction(zenith_deg: f64, azimuth_deg: f64) -> DVec3 {
    let (z, a) = (zenith_deg.to_radians(), azimuth_deg.to_radians());
    DVec3::new(z.sin() * a.cos(), z.sin() * a.sin(), z.cos())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let params = preset_or_file(&args.next().unwrap_or_else(|| "mars-collienne".into()))?;
    let max_orders: usize = args.next().map(|s| s.parse()).transpose()?.unwrap_or(8);
    let cam = DVec3::new(0.0, 0.0, params.bottom_radius_m + 2.0);
    let cases = [
        ("zenith, sun 30°", direction(0.0, 0.0), direction(30.0, 0.0)),
        (
            "horizon away, sun 30°",
            direction(85.0, 180.0),
            direction(30.0, 0.0),
        ),
        ("zenith, sun 85°", direction(0.0, 0.0), direction(85.0, 0.0)),
        (
            "horizon toward sun 85°",
            direction(85.0, 0.0),
            direction(85.0, 0.0),
        ),
        (
            "horizon away, sun 85°",
            direction(85.0, 180.0),
            direction(85.0, 0.0),
        ),
    ];
    let mut previous: Option<Vec<DVec3>> = None;
    println!(
        "{}: relative change of radiance added by each order (green channel)",
        params.name
    );
    for orders in 1..=max_orders {
        let tables = precompute(&params, &PrecomputeSettings::with_orders(orders), &|_| {})?;
        let model = AtmosphereModel::new(params.clone(), tables);
        let now: Vec<DVec3> = cases
            .iter()
            .map(|(_, v, s)| model.sky_radiance(cam, *v, *s).radiance)
            .collect();
        let row: Vec<String> = match &previous {
            None => now.iter().map(|l| format!("{:.3e}", l.y)).collect(),
            Some(prev) => now
                .iter()
                .zip(prev)
                .map(|(l, p)| format!("{:+.2}%", 100.0 * (l.y - p.y) / l.y))
                .collect(),
        };
        println!("order {orders}: {}", row.join("  "));
        previous = Some(now);
    }
    println!(
        "columns: {}",
        cases.iter().map(|c| c.0).collect::<Vec<_>>().join(" | ")
    );
    Ok(())
}
