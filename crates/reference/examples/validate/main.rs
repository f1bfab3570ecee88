//! Issue 9's validation report: `aresky query`'s tables (CPU; and the GPU's
//! where `--gpu` is given and an adapter exists) against `aresky truth` on
//! the grid of [`aresky_reference::validation`], written to
//! `docs/validation.md` with plots in `docs/images/validation/`.
//!
//! The truth does not depend on the tables, so its answers are kept in a
//! cache ([`cache`]): after a change to the tables the report reruns in
//! minutes. It also breaks the worst cases down by order ([`orders`]) and
//! measures energy conservation ([`energy`]).
//!
//! ```text
//! cargo run --release -p aresky-reference --example validate -- \
//!     [--rel-error 0.01] [--max-seconds 3] [--atmospheres earth,mars] [--gpu]
//!     [--resolution R,MU,MUS,NU --report other.md --images other/] [--no-energy]
//!     [--worst-seconds 20]
//! ```

mod cache;
mod energy;
mod orders;
mod plot;

use anyhow::{bail, Context, Result};
use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::file::to_toml_string;
use aresky_atmosphere::params::presets::{mars_with_dust, preset};
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::delta_scaling::truncation_angles;
use aresky_atmosphere::precompute::{PrecomputeSettings, Stage};
use aresky_model::{AtmosphereRecipe, CacheMode, Device, Source, Wavelengths};
use aresky_reference::validation::{
    band_statistics, grid, truth_of, Camera, Case, Compared, SunBand, View,
};
use aresky_reference::{Reference, StopRule};
use cache::TruthCache;
use glam::DVec3;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

const ATMOSPHERES: [&str; 6] = [
    "earth",
    "mars-collienne",
    "mars",
    "mars-dusty",
    "mars-tau2",
    "mars-dust-storm",
];

fn atmosphere(name: &str) -> Result<AtmosphereParameters> {
    if name == "mars-tau2" {
        return Ok(mars_with_dust("mars-tau2", 2.0));
    }
    preset(name).with_context(|| format!("unknown atmosphere `{name}`"))
}

struct Args {
    atmospheres: Vec<String>,
    rule: StopRule,
    cache: PathBuf,
    report: PathBuf,
    images: PathBuf,
    gpu: bool,
    /// Scattering texels (r, μ, μs, ν) instead of the default: a
    /// resolution study (write its report elsewhere with `--report`).
    scattering: Option<[usize; 4]>,
    /// `--density POLAR,AZIMUTH`: the density's sphere quadrature (the
    /// kernels' ψ samples at 4 per azimuth).
    density: Option<[usize; 2]>,
    /// The energy table (`--no-energy` leaves it out).
    energy: bool,
    /// The time limit of a rerun truth (seconds a query).
    worst_seconds: f64,
}

impl Args {
    /// The stop rule of a rerun truth: the grid's, with `--worst-seconds`
    /// (never less than the grid's own limit).
    fn worst_rule(&self) -> StopRule {
        StopRule {
            max_seconds: self.worst_seconds.max(self.rule.max_seconds),
            ..self.rule
        }
    }
}

fn parse_args() -> Result<Args> {
    let mut a = Args {
        atmospheres: ATMOSPHERES.iter().map(|s| s.to_string()).collect(),
        rule: StopRule {
            rel_error: 0.01,
            max_seconds: 3.0,
            ..StopRule::default()
        },
        cache: "docs/validation/truth.json".into(),
        report: "docs/validation.md".into(),
        images: "docs/images/validation".into(),
        gpu: false,
        scattering: None,
        density: None,
        energy: true,
        worst_seconds: 20.0,
    };
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        let mut value = || it.next().with_context(|| format!("{k} needs a value"));
        match k.as_str() {
            "--atmospheres" => {
                a.atmospheres = value()?.split(',').map(str::to_string).collect();
            }
            "--rel-error" => a.rule.rel_error = value()?.parse().context("--rel-error")?,
            "--max-seconds" => a.rule.max_seconds = value()?.parse().context("--max-seconds")?,
            "--cache" => a.cache = value()?.into(),
            "--report" => a.report = value()?.into(),
            "--images" => a.images = value()?.into(),
            "--gpu" => a.gpu = true,
            "--no-energy" => a.energy = false,
            "--worst-seconds" => {
                a.worst_seconds = value()?.parse().context("--worst-seconds")?;
            }
            "--resolution" => a.scattering = Some(sizes(&value()?, "--resolution: R,MU,MUS,NU")?),
            "--density" => a.density = Some(sizes(&value()?, "--density: POLAR,AZIMUTH")?),
            _ => bail!("unknown argument `{k}`"),
        }
    }
    Ok(a)
}

/// N comma-separated sizes (`what` names the flag and its form).
fn sizes<const N: usize>(v: &str, what: &str) -> Result<[usize; N]> {
    let v: Vec<usize> = v
        .split(',')
        .map(|x| x.trim().parse().context(what.to_string()))
        .collect::<Result<_>>()?;
    v.try_into()
        .map_err(|_| anyhow::anyhow!("{what}: expected {N} sizes"))
}

/// FNV-1a: a stable stream number and fingerprint.
fn fnv(s: &str) -> u64 {
    s.bytes().fold(0xcbf29ce484222325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x100000001b3)
    })
}

/// The almucantar of the sun from 2 m: azimuths from the sun's (degrees).
const ALMUCANTAR_AZIMUTHS: [f64; 11] = [
    2.0, 5.0, 10.0, 20.0, 40.0, 60.0, 90.0, 120.0, 150.0, 170.0, 180.0,
];
const ALMUCANTAR_SUNS: [f64; 2] = [75.0, 85.0];

fn almucantar(sun_zenith_deg: f64) -> Vec<Case> {
    ALMUCANTAR_AZIMUTHS
        .iter()
        .map(|&az| Case {
            camera: Camera::Ground { altitude_m: 2.0 },
            sun_zenith_deg,
            view: View::Horizon {
                elevation_deg: 90.0 - sun_zenith_deg,
                azimuth_deg: az,
            },
        })
        .collect()
}

/// `sky_to_point` cases: sun zenith angles, lengths of level segments from
/// a camera 50 m up to a point 50 m up (metres, along the ground; 50 m
/// keeps a 20 km chord above the ground sphere, where the truth would end
/// it), and their azimuths from the sun's.
const SEGMENT_SUNS: [f64; 2] = [45.0, 85.0];
const SEGMENT_LENGTHS_M: [f64; 3] = [1_000.0, 5_000.0, 20_000.0];
const SEGMENT_AZIMUTHS: [f64; 2] = [0.0, 180.0];

/// Ground irradiance (normal up) cases: sun zenith angles.
const IRRADIANCE_SUNS: [f64; 5] = [0.0, 45.0, 75.0, 85.0, 89.0];
/// The truth's time limit for an irradiance query (seconds).
const IRRADIANCE_SECONDS: f64 = 30.0;

struct AtmosphereResult {
    name: String,
    rows: Vec<Compared>,
    /// The GPU's tables, of the CPU's settings (`--orders auto`).
    gpu_rows: Option<Vec<Compared>>,
    almucantar: Vec<(f64, Vec<Compared>)>,
    irradiance: Vec<(f64, DVec3, DVec3, DVec3)>,
    /// `sky_to_point`: (case label, truth, its σ, tables).
    segments: Vec<(String, DVec3, DVec3, DVec3)>,
    /// The worst cases order by order.
    by_order: Vec<orders::OrderBreakdown>,
    /// The forward peak's angle per channel (radians; 0: no δ-M).
    peak_angles: DVec3,
    floor: f64,
    orders: usize,
    precompute_s: f64,
}

/// The tables' settings: `--orders auto`, and the study's sizes if given.
fn table_settings(args: &Args) -> Result<PrecomputeSettings> {
    let mut settings = PrecomputeSettings::converged_orders();
    if let Some([r, mu, mu_s, nu]) = args.scattering {
        let res = &mut settings.resolution;
        (res.scattering_r, res.scattering_mu) = (r, mu);
        (res.scattering_mu_s, res.scattering_nu) = (mu_s, nu);
        res.validate()?;
    }
    if let Some([polar, azimuth]) = args.density {
        let q = &mut settings.density;
        (q.polar, q.azimuth, q.kernel_azimuth_samples) = (polar, azimuth, 4 * azimuth);
        settings.validate()?;
    }
    Ok(settings)
}

fn run_atmosphere(name: &str, args: &Args, cache: &mut TruthCache) -> Result<AtmosphereResult> {
    let params = atmosphere(name)?;
    let fingerprint = format!("{:016x}", fnv(&to_toml_string(&params)));
    let settings = table_settings(args)?;
    // The peak as these tables truncate it.
    let peak_angles = truncation_angles(&params, &settings.density);
    let reference = Reference::with_peak_angles(params.clone(), peak_angles);
    let rule = &args.rule;
    let cases = grid(&params);
    let started = Instant::now();
    let truth = |case: &Case, cache: &mut TruthCache| {
        let key = truth_key(name, &fingerprint, case, rule);
        cache.get_or(&key, || {
            let e = truth_of(&reference, case, rule, fnv(&key));
            (e.mean, e.standard_error, e.paths)
        })
    };
    let truths: Vec<(DVec3, DVec3)> = cases.iter().map(|c| truth(c, cache)).collect();
    let alm_truths: Vec<Vec<(DVec3, DVec3)>> = ALMUCANTAR_SUNS
        .iter()
        .map(|&s| almucantar(s).iter().map(|c| truth(c, cache)).collect())
        .collect();
    let bottom = DVec3::Z * params.bottom_radius_m;
    let mut irr_truth = Vec::new();
    // Few queries, and under a low sun in dust the slowest to converge:
    // at 3 s the storm's truth at 89° had σ 14 %.
    let irr_rule = StopRule {
        max_seconds: rule.max_seconds.max(IRRADIANCE_SECONDS),
        ..*rule
    };
    for &z in &IRRADIANCE_SUNS {
        let sun = DVec3::new(z.to_radians().sin(), 0.0, z.to_radians().cos());
        let key = format!(
            "{name} | {fingerprint} | irradiance up, sun {z}° | {} | {} s",
            irr_rule.rel_error, irr_rule.max_seconds
        );
        let (m, s) = cache.get_or(&key, || {
            let (_, e) = reference.irradiance(bottom, DVec3::Z, sun, &irr_rule, fnv(&key));
            (e.mean, e.standard_error, e.paths)
        });
        irr_truth.push((z, sun, m, s));
    }
    let mut segment_truth = Vec::new();
    for &z in &SEGMENT_SUNS {
        for &len in &SEGMENT_LENGTHS_M {
            for &az in &SEGMENT_AZIMUTHS {
                let (camera, point, sun) = segment_case(&params, z, len, az);
                let label = format!("sun {z}°, {} km, {az}° az", len / 1000.0);
                let key = format!(
                    "{name} | {fingerprint} | sky_to_point {label} | {}",
                    rule.rel_error
                );
                let (m, s) = cache.get_or(&key, || {
                    let (e, _) = reference.sky_to_point(camera, point, sun, rule, fnv(&key));
                    (e.mean, e.standard_error, e.paths)
                });
                segment_truth.push((label, (camera, point, sun), m, s));
            }
        }
    }
    cache.save()?;
    eprintln!("{name}: truth in {:.0} s", started.elapsed().as_secs_f64());

    let t0 = Instant::now();
    let model = recipe(&params, &settings, Device::Cpu)
        .build(&|_: Stage| {})?
        .model;
    let precompute_s = t0.elapsed().as_secs_f64();
    let orders = model.tables.order_contributions.len();
    let answer = |m: &AtmosphereModel, case: &Case, t: (DVec3, DVec3)| {
        let g = case.geometry(&params);
        Compared {
            case: case.clone(),
            truth: t.0,
            truth_standard_error: t.1,
            tables: m.sky_radiance(g.camera, g.view, g.sun).radiance,
        }
    };
    let mut rows: Vec<Compared> = cases
        .iter()
        .zip(&truths)
        .map(|(c, t)| answer(&model, c, *t))
        .collect();
    let almucantar_rows = ALMUCANTAR_SUNS
        .iter()
        .zip(&alm_truths)
        .map(|(&s, ts)| {
            let r = almucantar(s)
                .iter()
                .zip(ts)
                .map(|(c, t)| answer(&model, c, *t))
                .collect();
            (s, r)
        })
        .collect();
    let irradiance = irr_truth
        .iter()
        .map(|&(z, sun, m, s)| {
            (
                z,
                m,
                s,
                model.sun_and_sky_irradiance(bottom, DVec3::Z, sun).1,
            )
        })
        .collect();
    let segments = segment_truth
        .into_iter()
        .map(|(label, (camera, point, sun), m, s)| {
            let t = model.sky_radiance_to_point(camera, point, sun).radiance;
            (label, m, s, t)
        })
        .collect();
    // The GPU's tables of the same settings: the same order chain, its
    // convergence test included.
    let gpu_rows = match args
        .gpu
        .then(|| gpu_tables(&params, &settings))
        .transpose()?
    {
        Some(Some(m)) => Some(
            cases
                .iter()
                .zip(&truths)
                .map(|(c, t)| answer(&m, c, *t))
                .collect(),
        ),
        _ => None,
    };
    let noon = Case {
        camera: Camera::Ground { altitude_m: 2.0 },
        sun_zenith_deg: 0.0,
        view: View::Zenith,
    };
    let floor = 1e-4
        * rows
            .iter()
            .find(|r| r.case == noon)
            .map(|r| r.truth.min_element())
            .unwrap_or(0.0);
    // The largest errors of each band and the worst cases, their truths
    // rerun longer and in detail (replacing the grid's); again for the
    // cases that then rise among them until none does, so that a band's
    // p95 and max rest on the longer truths.
    let started = Instant::now();
    let cut = orders::truncated_models(&params, &settings)?;
    let worst_rule = args.worst_rule();
    let detailed = |case: &Case, cache: &mut TruthCache| {
        let key = truth_key(name, &fingerprint, case, rule);
        cache.detailed_or(&key, peak_angles, || {
            truth_of(&reference, case, &worst_rule, fnv(&key))
        })
    };
    let mut rerun = std::collections::HashSet::new();
    for _ in 0..RERUN_ROUNDS {
        let todo: Vec<usize> = SunBand::ALL
            .iter()
            .flat_map(|&b| {
                orders::worst_rows_where(&rows, floor, RERUN_PER_BAND, |r| {
                    SunBand::of(r.case.sun_zenith_deg) == b
                })
            })
            .chain(orders::worst_rows(&rows, floor, WORST_CASES))
            .filter(|i| !rerun.contains(i))
            .collect();
        if todo.is_empty() {
            break;
        }
        for i in todo {
            let e = detailed(&rows[i].case, cache);
            (rows[i].truth, rows[i].truth_standard_error) = (e.mean, e.standard_error);
            rerun.insert(i);
        }
    }
    let worst = orders::worst_rows(&rows, floor, WORST_CASES);
    let by_order = orders::breakdown(&worst, &mut rows, &params, &cut, |case| {
        detailed(case, cache)
    });
    cache.save()?;
    eprintln!(
        "{name}: orders of the worst cases in {:.0} s",
        started.elapsed().as_secs_f64()
    );
    Ok(AtmosphereResult {
        name: name.into(),
        rows,
        gpu_rows,
        almucantar: almucantar_rows,
        irradiance,
        segments,
        by_order,
        peak_angles,
        floor,
        orders,
        precompute_s,
    })
}

/// The worst cases shown (and broken down by order) per atmosphere.
const WORST_CASES: usize = 5;
/// Cases of largest error per sun band whose truths are rerun for
/// `--worst-seconds` (a band's p95 and max), and at most how many times
/// the cases that then rise among them are rerun in turn (a rerun truth
/// is cached, so a later report goes on where this one stopped).
const RERUN_PER_BAND: usize = 4;
const RERUN_ROUNDS: usize = 10;

/// A sky case's key in the truth cache.
fn truth_key(name: &str, fingerprint: &str, case: &Case, rule: &StopRule) -> String {
    format!(
        "{name} | {fingerprint} | {} | {}",
        case.id(),
        rule.rel_error
    )
}

/// The recipe of the report's tables: `params` at their own three
/// wavelengths, computed on `device`, not cached.
fn recipe(
    params: &AtmosphereParameters,
    settings: &PrecomputeSettings,
    device: Device,
) -> AtmosphereRecipe {
    AtmosphereRecipe {
        wavelengths: Wavelengths::Own,
        settings: *settings,
        device,
        cache: CacheMode::Off,
        ..AtmosphereRecipe::new(Source::Parameters(Box::new(params.clone())))
    }
}

/// The GPU's tables of `settings`, read back, or None without an adapter.
fn gpu_tables(
    params: &AtmosphereParameters,
    settings: &PrecomputeSettings,
) -> Result<Option<AtmosphereModel>> {
    match recipe(params, settings, Device::Gpu).build(&|_: Stage| {}) {
        Ok(built) => Ok(Some(built.model)),
        Err(aresky_model::Error::Device(e)) => {
            eprintln!("{e}: the report has no GPU column");
            Ok(None)
        }
        Err(e) => Err(e.into()),
    }
}

/// Camera 50 m up at the north pole, a point 50 m up `length_m` along the
/// ground at azimuth `az_deg` from the sun's, and the sun at `zenith_deg`.
fn segment_case(
    params: &AtmosphereParameters,
    zenith_deg: f64,
    length_m: f64,
    az_deg: f64,
) -> (DVec3, DVec3, DVec3) {
    let r = params.bottom_radius_m + 50.0;
    let (z, az) = (zenith_deg.to_radians(), az_deg.to_radians());
    let sun = DVec3::new(z.sin(), 0.0, z.cos());
    let arc = length_m / params.bottom_radius_m;
    let point = r * DVec3::new(arc.sin() * az.cos(), arc.sin() * az.sin(), arc.cos());
    (DVec3::Z * r, point, sun)
}

fn pct(x: f64) -> String {
    format!("{:.1} %", 100.0 * x)
}

/// A target as the issue writes it (1.5 %, 3 %).
fn pct_target(x: f64) -> String {
    format!("{} %", (1000.0 * x).round() / 10.0)
}

fn band_rows(
    rows: &[Compared],
    band: SunBand,
    camera: Option<fn(&Camera) -> bool>,
) -> Vec<&Compared> {
    rows.iter()
        .filter(|r| SunBand::of(r.case.sun_zenith_deg) == band)
        .filter(|r| camera.is_none_or(|f| f(&r.case.camera)))
        .collect()
}

fn stats_cell(rows: &[&Compared], floor: f64, band: SunBand) -> String {
    match band_statistics(rows, floor, Compared::excess_error) {
        None => "–".into(),
        Some((p95, max, n)) => {
            let (tp, tm) = band.targets();
            let mark = if p95 <= tp && max <= tm { "" } else { " ✗" };
            format!("{} / {} ({n}){mark}", pct(p95), pct(max))
        }
    }
}

/// The band columns' header cells.
fn band_labels() -> String {
    SunBand::ALL.map(|b| b.label()).join(" | ")
}

/// One row's band cells: `rows` of each band (of the cameras `camera`
/// keeps, or all).
fn band_cells(rows: &[Compared], floor: f64, camera: Option<fn(&Camera) -> bool>) -> String {
    SunBand::ALL
        .map(|b| stats_cell(&band_rows(rows, b, camera), floor, b))
        .join(" | ")
}

fn write_report(
    args: &Args,
    results: &[AtmosphereResult],
    energy: Option<&[energy::EnergyRow]>,
) -> Result<()> {
    let mut md = String::new();
    let r = &args.rule;
    writeln!(md, "# Validation: the tables against `aresky truth`\n")?;
    writeln!(
        md,
        "Written by `cargo run --release -p aresky-reference --example validate` \
         (do not edit by hand). Tables: default size, `--orders auto` \
         (`PrecomputeSettings::converged_orders`), evaluated as `aresky query` \
         does. Truth: `aresky truth` at {} relative standard error (or {} s per \
         query), all orders, cached in `docs/validation/truth.json`; the {} \
         largest errors of each sun band and each atmosphere's worst cases are \
         rerun for up to {} s (the same paths and more), and again for those \
         that then rise among them until none does ({} rounds at most).\n",
        pct(r.rel_error),
        r.max_seconds,
        RERUN_PER_BAND,
        args.worst_rule().max_seconds,
        RERUN_ROUNDS
    )?;
    writeln!(
        md,
        "Grid (`aresky_reference::validation`): cameras 2 m and 10 km (views: \
         the zenith; 2° above the horizon every 30° of azimuth from the sun's, \
         0–180°, the sky being mirror-symmetric; 1, 3, 10 and 30° from the sun \
         above it and beside it; views below 0.5° elevation left out) and orbit \
         at 400 km (every 30° of azimuth: the limb, the ray grazing 10 km, and \
         the ground seen at the nadir angle of that ray's depression, 26.2° \
         on Mars, 19.6° on Earth); sun zenith \
         {}. The error of a case is the largest \
         |tables − truth| / truth over the three channels less twice the \
         truth's relative standard error (at least 0): only what the truth's \
         noise cannot explain (at 95 %) counts against a target. The worst \
         cases below show the raw error and the truth's σ. Twilight counts cases where the truth exceeds 1e-4 of \
         the noon zenith radiance (2 m). ✗ marks a missed target. Cells: p95 / \
         max (cases).\n",
        aresky_reference::validation::sun_zeniths_text()
    )?;
    writeln!(md, "## Sky radiance, all cameras\n")?;
    writeln!(
        md,
        "| atmosphere | orders | precompute | {} |",
        band_labels()
    )?;
    writeln!(md, "|---|---|---|---|---|---|")?;
    let targets = SunBand::ALL.map(|b| {
        let (p95, max) = b.targets();
        format!("≤ {} / ≤ {}", pct_target(p95), pct_target(max))
    });
    writeln!(md, "| *target* | | | {} |", targets.join(" | "))?;
    for a in results {
        writeln!(
            md,
            "| {} | {} | {:.1} s | {} |",
            a.name,
            a.orders,
            a.precompute_s,
            band_cells(&a.rows, a.floor, None)
        )?;
    }
    writeln!(md, "\nPrecompute times: this machine's 2 cores, one run each (the criterion benchmarks are the reference).\n")?;
    for (title, f) in [
        (
            "near the ground (2 m and 10 km)",
            (|c: &Camera| matches!(c, Camera::Ground { .. })) as fn(&Camera) -> bool,
        ),
        (
            "from orbit (400 km, the limb and the ground)",
            |c: &Camera| matches!(c, Camera::Orbit { .. }),
        ),
    ] {
        writeln!(md, "### Sky radiance {title}\n")?;
        writeln!(md, "| atmosphere | {} |", band_labels())?;
        writeln!(md, "|---|---|---|---|")?;
        for a in results {
            writeln!(
                md,
                "| {} | {} |",
                a.name,
                band_cells(&a.rows, a.floor, Some(f))
            )?;
        }
        writeln!(md)?;
    }
    if results.iter().any(|a| a.gpu_rows.is_some()) {
        writeln!(
            md,
            "## GPU tables (`--orders auto`, the CPU's order chain and convergence test; GPU − CPU against the CPU tables above)\n"
        )?;
        writeln!(md, "| atmosphere | {} | largest GPU − CPU |", band_labels())?;
        writeln!(md, "|---|---|---|---|---|")?;
        for a in results {
            let Some(g) = &a.gpu_rows else {
                continue;
            };
            let d = g
                .iter()
                .zip(&a.rows)
                .filter(|(x, _)| x.truth.min_element() > a.floor)
                .map(|(x, y)| ((x.tables - y.tables) / y.tables).abs().max_element())
                .fold(0.0, f64::max);
            writeln!(
                md,
                "| {} | {} | {:.2} % |",
                a.name,
                band_cells(g, a.floor, None),
                100.0 * d
            )?;
        }
        writeln!(md)?;
    } else {
        writeln!(
            md,
            "No GPU column: run with `--gpu` on a machine with an adapter.\n"
        )?;
    }
    writeln!(md, "## Sky irradiance on level ground\n")?;
    writeln!(
        md,
        "Target ≤ 2 %. Per sun zenith angle: tables vs truth (largest channel error, raw), and in brackets the truth's largest relative σ (its limit here is {IRRADIANCE_SECONDS} s a query): an error under 2σ is the truth's noise.\n"
    )?;
    writeln!(
        md,
        "| atmosphere | {} |",
        IRRADIANCE_SUNS.map(|z| format!("{z}°")).join(" | ")
    )?;
    writeln!(md, "|---|{}", "---|".repeat(IRRADIANCE_SUNS.len()))?;
    for a in results {
        let cells: Vec<String> = a
            .irradiance
            .iter()
            .map(|(_, m, s, t)| {
                format!(
                    "{:+.1} % (± {:.1})",
                    100.0
                        * ((*t - *m) / *m)
                            .to_array()
                            .into_iter()
                            .fold(0.0f64, |w, e| if e.abs() > w.abs() { e } else { w }),
                    100.0 * (*s / *m).max_element()
                )
            })
            .collect();
        writeln!(md, "| {} | {} |", a.name, cells.join(" | "))?;
    }
    writeln!(md, "\n## Aerial perspective (`sky_to_point`)\n")?;
    writeln!(
        md,
        "Target ≤ 2 % for segments longer than 1 km. Level segments from a camera 50 m up to a point 50 m up, toward the sun's azimuth (0°) or away (180°): tables vs truth, the largest channel error less twice the truth's relative σ (at least 0); worst case in brackets.\n"
    )?;
    writeln!(md, "| atmosphere | sun 45° | sun 85° | worst |")?;
    writeln!(md, "|---|---|---|---|")?;
    for a in results {
        let net = |(_, m, s, t): &(String, DVec3, DVec3, DVec3)| {
            ((*t - *m) / *m)
                .abs()
                .to_array()
                .into_iter()
                .zip((*s / *m).to_array())
                .map(|(e, r)| (e - 2.0 * r).max(0.0))
                .fold(0.0, f64::max)
        };
        let band = |z: f64| {
            a.segments
                .iter()
                .filter(|c| c.0.starts_with(&format!("sun {z}°")))
                .map(net)
                .fold(0.0, f64::max)
        };
        let worst = a
            .segments
            .iter()
            .max_by(|x, y| net(x).total_cmp(&net(y)))
            .map_or(String::new(), |c| {
                let e = (c.3 - c.1) / c.1;
                format!(
                    "{}: {:+.1} {:+.1} {:+.1} % (± {:.1} %)",
                    c.0,
                    100.0 * e.x,
                    100.0 * e.y,
                    100.0 * e.z,
                    100.0 * (c.2 / c.1).max_element()
                )
            });
        writeln!(
            md,
            "| {} | {} | {} | {} |",
            a.name,
            pct(band(45.0)),
            pct(band(85.0)),
            worst
        )?;
    }
    writeln!(md, "\n## The worst cases\n")?;
    writeln!(md, "| atmosphere | case | tables (R G B) | truth | error |")?;
    writeln!(md, "|---|---|---|---|---|")?;
    for a in results {
        for i in orders::worst_rows(&a.rows, a.floor, WORST_CASES) {
            let w = &a.rows[i];
            let e = w.relative_error() * 100.0;
            writeln!(md, "| {} | {} | {:.3e} {:.3e} {:.3e} | {:.3e} {:.3e} {:.3e} ± {:.1} % | {:+.1} {:+.1} {:+.1} % |",
                a.name, w.case.id(), w.tables.x, w.tables.y, w.tables.z, w.truth.x, w.truth.y, w.truth.z,
                100.0 * w.truth_rel_error(), e.x, e.y, e.z)?;
        }
    }
    writeln!(md)?;
    let by_order: Vec<(&str, &[orders::OrderBreakdown], DVec3)> = results
        .iter()
        .map(|a| (a.name.as_str(), a.by_order.as_slice(), a.peak_angles))
        .collect();
    orders::write_section(&mut md, &by_order)?;
    if let Some(rows) = energy {
        energy::write_section(&mut md, rows)?;
    }
    // Why the misses happen: measured diagnostics, kept beside the generator.
    md.push_str(include_str!("missed.md"));
    writeln!(md, "\n## Plots\n")?;
    writeln!(md, "Error against the angle from the sun: x degrees (0–180), y error in % of the green channel (−20 to 20); one colour per sun zenith angle in the order {} (blue, orange, green, red, purple, brown, pink, cyan, olive). Almucantar: radiance (green channel, log₁₀ W m⁻² sr⁻¹ nm⁻¹) against azimuth from the sun, from 2 m at the sun's elevation; lines aresky, dots the truth; blue sun zenith 75°, orange 85°.\n", aresky_reference::validation::sun_zeniths_text())?;
    std::fs::create_dir_all(&args.images)?;
    for a in results {
        let f = format!("{}-error.png", a.name);
        plot_errors(a, &args.images.join(&f))?;
        let g = format!("{}-almucantar.png", a.name);
        plot_almucantar(a, &args.images.join(&g))?;
        let rel = |f: &str| format!("images/validation/{f}");
        writeln!(
            md,
            "**{}**\n\n![{} error]({}) ![{} almucantar]({})\n",
            a.name,
            a.name,
            rel(&f),
            a.name,
            rel(&g)
        )?;
    }
    // Every case, for whoever wants to look further.
    let mut csv = String::from("atmosphere,case,tables_r,tables_g,tables_b,truth_r,truth_g,truth_b,truth_rel_se,error_max\n");
    for a in results {
        for r in &a.rows {
            writeln!(
                csv,
                "{},\"{}\",{:.5e},{:.5e},{:.5e},{:.5e},{:.5e},{:.5e},{:.4},{:.4}",
                a.name,
                r.case.id(),
                r.tables.x,
                r.tables.y,
                r.tables.z,
                r.truth.x,
                r.truth.y,
                r.truth.z,
                r.truth_rel_error(),
                r.worst_error()
            )?;
        }
    }
    let cases = args.cache.with_file_name("cases.csv");
    std::fs::write(&cases, csv)?;
    writeln!(md, "Every case: `docs/validation/cases.csv`.")?;
    let tmp = args.report.with_extension("md.tmp");
    std::fs::write(&tmp, md)?;
    std::fs::rename(&tmp, &args.report)?;
    Ok(())
}

fn plot_errors(a: &AtmosphereResult, path: &Path) -> Result<()> {
    let mut c = plot::Canvas::new((0.0, 180.0), (-20.0, 20.0), false);
    c.axes(
        &[0.0, 30.0, 60.0, 90.0, 120.0, 150.0, 180.0],
        &[-20.0, -10.0, -5.0, 0.0, 5.0, 10.0, 20.0],
    );
    let params = atmosphere(&a.name)?;
    for r in &a.rows {
        if r.truth.min_element() <= a.floor {
            continue;
        }
        let i = aresky_reference::validation::SUN_ZENITHS_DEG
            .iter()
            .position(|&z| z == r.case.sun_zenith_deg)
            .unwrap_or(0);
        let x = r.case.geometry(&params).sun_distance_deg();
        c.dot(x, 100.0 * r.relative_error().y, plot::colour(i));
    }
    c.save(path)
}

fn plot_almucantar(a: &AtmosphereResult, path: &Path) -> Result<()> {
    let all: Vec<f64> = a
        .almucantar
        .iter()
        .flat_map(|(_, r)| r.iter().flat_map(|x| [x.truth.y, x.tables.y]))
        .filter(|v| *v > 0.0)
        .collect();
    let lo = all
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
        .log10()
        .floor();
    let hi = all.iter().copied().fold(0.0, f64::max).log10().ceil();
    let mut c = plot::Canvas::new(
        (0.0, 180.0),
        (10f64.powf(lo), 10f64.powf(hi.max(lo + 1.0))),
        true,
    );
    let ticks: Vec<f64> = (lo as i32..=hi as i32).map(|e| 10f64.powi(e)).collect();
    c.axes(&[0.0, 30.0, 60.0, 90.0, 120.0, 150.0, 180.0], &ticks);
    for (i, (_, rows)) in a.almucantar.iter().enumerate() {
        let az = |r: &Compared| match r.case.view {
            View::Horizon { azimuth_deg, .. } => azimuth_deg,
            _ => 0.0,
        };
        let line: Vec<(f64, f64)> = rows.iter().map(|r| (az(r), r.tables.y)).collect();
        c.line(&line, plot::colour(i));
        for r in rows {
            c.dot(az(r), r.truth.y, plot::colour(i));
        }
    }
    c.save(path)
}

fn main() -> Result<()> {
    let args = parse_args()?;
    let mut cache = TruthCache::load(&args.cache)?;
    let mut results = Vec::new();
    for name in &args.atmospheres {
        results.push(run_atmosphere(name, &args, &mut cache)?);
    }
    let energy = match args.energy {
        true => Some(energy::energy_rows(&table_settings(&args)?)?),
        false => None,
    };
    write_report(&args, &results, energy.as_deref())?;
    eprintln!("wrote {}", args.report.display());
    Ok(())
}
