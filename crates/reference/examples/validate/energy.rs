//! The report's energy table: out / in of non-absorbing dust over a black
//! ground (`aresky_reference::energy`) with the report's tables, at the
//! optical depths of issue 25's targets.

use anyhow::Result;
use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_reference::energy::{global_energy_balance, non_absorbing_dust};
use glam::DVec3;
use std::fmt::Write as _;

/// Optical depths and their targets (|out / in − 1|).
const CASES: [(f64, f64); 3] = [(0.5, 0.005), (2.0, 0.005), (5.0, 0.01)];

pub struct EnergyRow {
    tau: f64,
    target: f64,
    orders: usize,
    balance: DVec3,
}

pub fn energy_rows(settings: &PrecomputeSettings) -> Result<Vec<EnergyRow>> {
    CASES
        .iter()
        .map(|&(tau, target)| {
            let p = non_absorbing_dust(tau);
            let tables = precompute(&p, settings, &|_| {})?;
            let orders = tables.order_contributions.len();
            let balance = global_energy_balance(&AtmosphereModel::new(p, tables));
            eprintln!("energy at τ {tau}: {balance:?}");
            Ok(EnergyRow {
                tau,
                target,
                orders,
                balance,
            })
        })
        .collect()
}

pub fn write_section(md: &mut String, rows: &[EnergyRow]) -> std::fmt::Result {
    writeln!(md, "## Energy out / in\n")?;
    writeln!(
        md,
        "`mars`'s dust made non-absorbing (imaginary index 0), alone over a \
         black ground, the report's tables (`--orders auto`): (power out \
         through the top + the direct beam past the limb + power absorbed by \
         the ground) / power in (`aresky_reference::energy`). Exact tables \
         give 1.\n"
    )?;
    writeln!(md, "| dust τ | orders | R | G | B | target |")?;
    writeln!(md, "|---|---|---|---|---|---|")?;
    for r in rows {
        let miss = (r.balance - DVec3::ONE).abs().max_element() > r.target;
        writeln!(
            md,
            "| {} | {} | {:.4} | {:.4} | {:.4} | 1 ± {}{} |",
            r.tau,
            r.orders,
            r.balance.x,
            r.balance.y,
            r.balance.z,
            r.target,
            if miss { " ✗" } else { "" }
        )?;
    }
    writeln!(md)
}
