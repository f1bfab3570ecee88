//! Where the truth's variance lives: how much of a sky estimate its largest
//! paths hold. An estimate whose top 0.1 % of paths hold most of the sum
//! rests on rare events; its mean and σ are likely low until far more
//! paths have run (`Estimate::outlier_dominated`).
//!
//! ```text
//! cargo run --release -p aresky-reference --example truth_tails -- \
//!     ATMOSPHERE PATHS SUN_ZENITH_DEG
//! ```
//!
//! The view is 30° from the sun beside it, from 2 m (the storm's worst
//! case under a sun 85° before its truths were rerun longer).

use anyhow::{Context, Result};
use aresky_atmosphere::params::presets::preset_or_file;
use aresky_reference::medium::Medium;
use aresky_reference::paths::{Start, Tracer};
use aresky_reference::sampling::Rng;
use glam::DVec3;

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [name, paths, sun_zenith] = &args[..] else {
        anyhow::bail!("usage: truth_tails ATMOSPHERE PATHS SUN_ZENITH_DEG");
    };
    let params = preset_or_file(name)?;
    let paths: u64 = paths.parse().context("PATHS")?;
    anyhow::ensure!(paths > 0, "PATHS must be at least 1");
    let zenith = sun_zenith
        .parse::<f64>()
        .context("SUN_ZENITH_DEG")?
        .to_radians();
    let sun = DVec3::new(zenith.sin(), 0.0, zenith.cos());
    let off = 30f64.to_radians();
    let view = (sun * off.cos() + DVec3::Y * off.sin()).normalize();
    let camera = DVec3::new(0.0, 0.0, params.bottom_radius_m + 2.0);
    let tracer = Tracer::new(Medium::new(params));
    let start = Start::ViewSegment {
        length_m: tracer.medium.exit(camera, view).0,
    };
    // Path i as `aresky truth` would draw it for line 1, seed 1.
    let totals: Vec<DVec3> = (0..paths)
        .map(|i| {
            let mut rng = Rng::new(1, 1, i);
            tracer.trace(&mut rng, camera, view, sun, start).total
        })
        .collect();
    let sum: DVec3 = totals.iter().copied().sum();
    let mean = sum / paths as f64;
    println!("mean (R G B) {:.4e} {:.4e} {:.4e}", mean.x, mean.y, mean.z);
    for (c, channel) in ["R", "G", "B"].iter().enumerate() {
        let mut v: Vec<f64> = totals.iter().map(|t| t[c]).collect();
        v.sort_by(|a, b| b.total_cmp(a));
        let shares: Vec<String> = [1e-5, 1e-4, 1e-3, 1e-2]
            .iter()
            .map(|f| {
                let k = ((f * paths as f64) as usize).max(1);
                let top: f64 = v[..k].iter().sum();
                format!("top {:.3} %: {:.1} %", 100.0 * f, 100.0 * top / sum[c])
            })
            .collect();
        println!("{channel}: {}", shares.join(", "));
    }
    Ok(())
}
