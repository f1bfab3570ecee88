//! Energy out / in of non-absorbing dust over a black ground
//! (`aresky_reference::energy`) for any optical depth, table size, density
//! quadrature and orders, for finding where the energy goes:
//!
//! `cargo run --release -p aresky-reference --example energy_balance -- TAU [R MU MUS NU [POLAR AZIMUTH]]`
//!
//! `ORDERS=n` computes n orders without a tail instead of `--orders auto`;
//! `TOL=x` sets auto's tolerance. Measured at τ 5 (default tables): auto
//! 0.985–0.987; 60 orders without a tail 0.983–0.985, so the series is
//! converged and the rest is the tables' (twice the μ texels: +0.8 %).

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_reference::energy::{global_energy_balance, non_absorbing_dust};

fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let tau = a[0];
    let mut s = match std::env::var("ORDERS") {
        Ok(n) => PrecomputeSettings::with_orders(n.parse().unwrap()),
        Err(_) => PrecomputeSettings::converged_orders(),
    };
    if let Ok(t) = std::env::var("TOL") {
        s.order_tolerance = Some(t.parse().unwrap());
    }
    let r = &mut s.resolution;
    if a.len() > 4 {
        (
            r.scattering_r,
            r.scattering_mu,
            r.scattering_mu_s,
            r.scattering_nu,
        ) = (a[1] as usize, a[2] as usize, a[3] as usize, a[4] as usize);
    }
    if a.len() > 6 {
        (
            s.density.polar,
            s.density.azimuth,
            s.density.kernel_azimuth_samples,
        ) = (a[5] as usize, a[6] as usize, 4 * a[6] as usize);
    }
    let p = non_absorbing_dust(tau);
    let t0 = std::time::Instant::now();
    let t = precompute(&p, &s, &|_| {}).unwrap();
    let n = t.order_contributions.len();
    let b = global_energy_balance(&AtmosphereModel::new(p, t));
    println!(
        "{a:?}: {n} orders, {:.0} s: {:.4} {:.4} {:.4}",
        t0.elapsed().as_secs_f64(),
        b.x,
        b.y,
        b.z
    );
}
