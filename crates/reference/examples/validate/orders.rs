//! Where the error lives, order by order (issue 25): for the worst cases
//! of an atmosphere, the tables' orders 1, 2, 3 and ≥ 4 beside the truth's,
//! and the truth's peak-only light (orders ≥ 2 scattered only inside the
//! forward peak the tables truncate, which δ-M counts as the direct beam).
//!
//! The tables' orders come from chains cut after 1, 2 and 3 orders,
//! differenced: each is what the chain adds at that step. They are read
//! as the report's tables are (the recipe's): single scattering
//! integrated per ray, the Mie part of orders ≥ 2 apart (`tables::MieQuotient`). Where δ-M
//! scales the aerosol (dust) these are not the truth's orders one for
//! one: a deflection inside the peak is no scattering to the chain, so
//! its order n holds light the truth counts at n and above, and its
//! order 2 also holds the single scattering of the δ-M beam's excess.
//! Their sums over all orders are the same light.

use anyhow::Result;
use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::multiple::with_multiple_scattering;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_reference::estimate::OUTLIER_SHARE_OF_ERROR;
use aresky_reference::validation::{Case, Compared};
use aresky_reference::Estimate;
use glam::DVec3;
use std::fmt::Write as _;

/// Orders shown one by one; the rest are summed.
const SEPARATE: usize = 3;

/// One case's radiance by order, in the channel of its largest error.
pub struct OrderBreakdown {
    pub case: Case,
    pub channel: usize,
    /// Orders 1, 2, 3 and ≥ 4 (W m⁻² sr⁻¹ nm⁻¹).
    pub tables: [f64; SEPARATE + 1],
    pub truth: [f64; SEPARATE + 1],
    /// σ of the truth's orders 1–3, and of its total for ≥ 4.
    pub truth_standard_error: [f64; SEPARATE + 1],
    pub truth_total: f64,
    pub peak: f64,
    /// The truth's largest path, its share of the channel's sum, and
    /// whether it makes the estimate outlier-dominated (any channel).
    pub largest_share: f64,
    pub outlier_dominated: bool,
}

/// Tables of `settings` cut after 1, 2 and 3 orders (no convergence test),
/// with their multiple-scattering pair (`precompute::multiple`).
pub fn truncated_models(
    params: &AtmosphereParameters,
    settings: &PrecomputeSettings,
) -> Result<Vec<AtmosphereModel>> {
    (1..=SEPARATE)
        .map(|n| {
            let cut = PrecomputeSettings {
                scattering_orders: n,
                order_tolerance: None,
                ..*settings
            };
            let tables = precompute(params, &cut, &|_| {})?;
            let tables = with_multiple_scattering(params, tables, &cut)?;
            Ok(AtmosphereModel::new(params.clone(), tables))
        })
        .collect()
}

/// The `count` rows of largest error whose truth is above `floor`.
pub fn worst_rows(rows: &[Compared], floor: f64, count: usize) -> Vec<usize> {
    worst_rows_where(rows, floor, count, |_| true)
}

/// [`worst_rows`] among the rows that `keep` keeps.
pub fn worst_rows_where(
    rows: &[Compared],
    floor: f64,
    count: usize,
    keep: impl Fn(&Compared) -> bool,
) -> Vec<usize> {
    let mut worst: Vec<usize> = (0..rows.len())
        .filter(|&i| rows[i].truth.min_element() > floor && keep(&rows[i]))
        .collect();
    worst.sort_by(|&a, &b| rows[b].worst_error().total_cmp(&rows[a].worst_error()));
    worst.truncate(count);
    worst
}

/// The breakdown of rows `which`: `truth` gives a case's detailed
/// estimate, which also replaces the row's truth (the same paths).
pub fn breakdown(
    which: &[usize],
    rows: &mut [Compared],
    params: &AtmosphereParameters,
    cut: &[AtmosphereModel],
    mut truth: impl FnMut(&Case) -> Estimate,
) -> Vec<OrderBreakdown> {
    which
        .iter()
        .map(|&i| {
            let e = truth(&rows[i].case);
            let row = &mut rows[i];
            (row.truth, row.truth_standard_error) = (e.mean, e.standard_error);
            let g = row.case.geometry(params);
            let cumulative: Vec<DVec3> = cut
                .iter()
                .map(|m| m.sky_radiance(g.camera, g.view, g.sun).radiance)
                .chain([row.tables])
                .collect();
            let err = row.relative_error().abs();
            let channel = (0..3)
                .max_by(|&a, &b| err[a].total_cmp(&err[b]))
                .unwrap_or(0);
            let tables = std::array::from_fn(|k| {
                let below = if k == 0 {
                    0.0
                } else {
                    cumulative[k - 1][channel]
                };
                cumulative[k][channel] - below
            });
            let separate: f64 = (0..SEPARATE).map(|k| e.orders[k][channel]).sum();
            let truth = std::array::from_fn(|k| match k {
                SEPARATE => e.mean[channel] - separate,
                _ => e.orders[k][channel],
            });
            let truth_standard_error = std::array::from_fn(|k| match k {
                SEPARATE => e.standard_error[channel],
                _ => e.orders_standard_error[k][channel],
            });
            OrderBreakdown {
                case: row.case.clone(),
                channel,
                tables,
                truth,
                truth_standard_error,
                truth_total: e.mean[channel],
                peak: e.peak[channel],
                largest_share: e.largest_path_share()[channel],
                outlier_dominated: e.outlier_dominated(),
            }
        })
        .collect()
}

/// The report's section: one row per case of every atmosphere.
pub fn write_section(
    md: &mut String,
    atmospheres: &[(&str, &[OrderBreakdown], DVec3)],
) -> std::fmt::Result {
    writeln!(md, "## The worst cases, order by order\n")?;
    writeln!(
        md,
        "Each atmosphere's five worst cases (above), in the channel of the \
         largest error. An order's cell: its share of the error, (tables − \
         truth) / the truth's total, ± the truth's σ for that order (for ≥ 4, \
         the σ of the total), all in % of the total; then the order's share of \
         the truth. The four shares of the error add up to the case's error. \
         The tables' orders are those of chains cut after 1, 2 and 3 orders, \
         differenced; where δ-M truncates the dust peak (θ_c per channel) a \
         deflection inside it is no scattering to the chain, so its order n \
         holds light the truth counts at n and above (and its order 2 the \
         single scattering of the δ-M beam's excess). Peak-only: the truth's \
         share of light scattered two or more times, every time within θ_c, \
         never by the ground: light that δ-M counts as the direct beam and \
         leaves out of the sky. One path: the truth's largest single path, in \
         % of its sum; † where in some channel it exceeds {:.0} % of the \
         relative σ: a few rare paths make that truth, and its mean and σ \
         are likely low.\n",
        100.0 * OUTLIER_SHARE_OF_ERROR
    )?;
    writeln!(
        md,
        "| atmosphere | case | channel | order 1 | order 2 | order 3 | orders ≥ 4 | peak-only | one path |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|---|")?;
    for (name, rows, theta_c) in atmospheres {
        for b in rows.iter() {
            let total = b.truth_total;
            let cells: Vec<String> = (0..=SEPARATE)
                .map(|k| {
                    format!(
                        "{:+.1} ± {:.1} · {:.0} %",
                        100.0 * (b.tables[k] - b.truth[k]) / total,
                        100.0 * b.truth_standard_error[k] / total,
                        100.0 * b.truth[k] / total
                    )
                })
                .collect();
            let deg = theta_c[b.channel].to_degrees();
            let peak = match deg > 0.0 {
                true => format!("{:.1} % (θ_c {deg:.1}°)", 100.0 * b.peak / b.truth_total),
                false => "– (no δ-M)".into(),
            };
            let dagger = if b.outlier_dominated { " †" } else { "" };
            writeln!(
                md,
                "| {name} | {} | {} | {} | {peak} | {:.2} %{dagger} |",
                b.case.id(),
                ["R", "G", "B"][b.channel],
                cells.join(" | "),
                100.0 * b.largest_share
            )?;
        }
    }
    writeln!(md)
}
