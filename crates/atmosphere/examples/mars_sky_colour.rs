//! The Martian sky's colour against dust load, from 15 wavelengths in CIE
//! colour: writes `docs/mars-sky-colour.md` (tables) and
//! `docs/images/mars-sky-colour.svg` (swatches and the xy path).
//!
//! For τ from 0.02 to 3 (550 nm), a camera 2 m above the ground and the sun
//! 45° up: the CIE xy of the sky at the zenith and around it, its
//! lightness, chroma and hue (CIELAB LCh against a white card on the
//! ground, lit by the same sun and sky: the "Munsell-like" terms in which
//! Bell, Savransky & Wolff 2006 describe it), and the reddening (the
//! 680/440 nm radiance ratio) away from the sun and toward the horizon that
//! Pathfinder and the MER Pancams measured.
//!
//! `cargo run --release -p aresky-atmosphere --example mars_sky_colour`

use aresky_atmosphere::physics::color::{apply, chromaticity, xyz_to_lab, XYZ_TO_LINEAR_SRGB};
use aresky_atmosphere::precompute::PrecomputeSettings;
use aresky_atmosphere::spectral::{
    visible_wavelengths_nm, SpectralAtmosphere, SpectralModel, Spectrum,
};
use aresky_atmosphere::tables::TableResolution;
use glam::DVec3;
use std::fmt::Write as _;
use std::time::Instant;

const TAUS: [f64; 8] = [0.02, 0.1, 0.3, 0.5, 1.0, 1.5, 2.0, 3.0];
const SUN_ELEVATION_DEG: f64 = 45.0;

/// A view: name, elevation and azimuth from the sun (degrees).
const VIEWS: [(&str, f64, f64); 7] = [
    ("zenith", 90.0, 0.0),
    ("30° up, 30° from the sun's azimuth", 30.0, 30.0),
    ("30° up, 90°", 30.0, 90.0),
    ("30° up, 180°", 30.0, 180.0),
    ("horizon (5° up), toward the sun", 5.0, 0.0),
    ("horizon, 90°", 5.0, 90.0),
    ("horizon, away from the sun", 5.0, 180.0),
];

fn dir(elevation_deg: f64, azimuth_deg: f64) -> DVec3 {
    let (e, a) = (elevation_deg.to_radians(), azimuth_deg.to_radians());
    DVec3::new(e.cos() * a.cos(), e.cos() * a.sin(), e.sin())
}

/// Linear interpolation of a spectrum at `nm`.
fn at(wavelengths: &[f64], spectrum: &[f64], nm: f64) -> f64 {
    let j = wavelengths
        .partition_point(|&w| w < nm)
        .clamp(1, wavelengths.len() - 1);
    let t = (nm - wavelengths[j - 1]) / (wavelengths[j] - wavelengths[j - 1]);
    spectrum[j - 1] + (spectrum[j] - spectrum[j - 1]) * t
}

struct Row {
    xy: [f64; 2],
    luminance: f64,
    lch: [f64; 3],
    red_blue: f64,
    srgb: [f64; 3],
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let started = Instant::now();
    let settings = PrecomputeSettings {
        resolution: TableResolution::small(),
        ..PrecomputeSettings::converged_orders()
    };
    let base = SpectralAtmosphere::mars("mars", 0.5, visible_wavelengths_nm(15))?;
    let w = base.wavelengths_nm.clone();
    let camera = DVec3::new(0.0, 0.0, base.groups[0].bottom_radius_m + 2.0);
    let sun = dir(SUN_ELEVATION_DEG, 0.0);
    let mut results = Vec::new();
    for &tau in &TAUS {
        let model = SpectralModel::precompute(base.with_dust_optical_depth(tau), &settings)?;
        let scale = model.candela_per_unit();
        // The white card: horizontal, lit by sun and sky; its luminance is
        // the illuminance / π.
        let (e_sun, e_sky): (Spectrum, Spectrum) = {
            let per: Vec<(DVec3, DVec3)> = model
                .groups
                .iter()
                .map(|g| g.sun_and_sky_irradiance(camera, DVec3::Z, sun))
                .collect();
            (
                model.atmosphere.spectrum(|g| per[g].0),
                model.atmosphere.spectrum(|g| per[g].1),
            )
        };
        let e = &e_sun + &e_sky;
        let card_y = model.xyz(&e)[1] / std::f64::consts::PI;
        let white = apply(
            &aresky_atmosphere::physics::color::LINEAR_SRGB_TO_XYZ,
            [card_y; 3],
        );
        let rows: Vec<Row> = VIEWS
            .iter()
            .map(|&(_, el, az)| {
                let l = model.sky_radiance(camera, dir(el, az), sun).radiance;
                let xyz = model.xyz(&l);
                let lab = xyz_to_lab(xyz, white);
                let rgb = apply(&XYZ_TO_LINEAR_SRGB, xyz.map(|v| v / card_y));
                Row {
                    xy: chromaticity(xyz),
                    luminance: xyz[1] * scale,
                    lch: [
                        lab[0],
                        lab[1].hypot(lab[2]),
                        lab[2].atan2(lab[1]).to_degrees().rem_euclid(360.0),
                    ],
                    red_blue: at(&w, &l, 680.0) / at(&w, &l, 440.0),
                    srgb: rgb,
                }
            })
            .collect();
        eprintln!("τ {tau}: {:.0} s so far", started.elapsed().as_secs_f64());
        results.push((tau, card_y * scale, rows));
    }
    write_report(&results)?;
    write_svg(&results)?;
    eprintln!("wrote docs/mars-sky-colour.md and docs/images/mars-sky-colour.svg");
    Ok(())
}

fn write_report(results: &[(f64, f64, Vec<Row>)]) -> std::io::Result<()> {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# The Martian sky's colour against dust load\n\n\
         Generated by `cargo run --release -p aresky-atmosphere --example mars_sky_colour`: the \
         `mars` preset's spectral form (15 wavelengths, 360–830 nm, CIE 1931 2°), small tables, \
         orders until converged, a camera 2 m above the ground and the sun {SUN_ELEVATION_DEG}° up. \
         Dust optical depth τ at 550 nm; the dust is Wolff et al. 2009's, r_eff 1.5 µm.\n\n\
         Lightness L*, chroma C* and hue h (CIELAB LCh) are relative to a white card on the \
         ground lit by the same sun and sky (L* = 100 is that card), the Munsell-like terms of \
         Bell, Savransky & Wolff (2006), who describe the sky going from \"bluish-black\" at \
         τ → 0 to \"dark yellowish brown\" at τ ≈ 1. Red/blue is the 680/440 nm radiance ratio \
         (Pathfinder and the MER Pancams measured it rising away from the sun and toward the \
         horizon).\n\n\
         ![swatches and xy](images/mars-sky-colour.svg)\n"
    );
    for (vi, (name, _, _)) in VIEWS.iter().enumerate() {
        let _ = writeln!(
            s,
            "\n## {name}\n\n| τ | x | y | luminance (cd m⁻²) | L* | C* | h (°) | red/blue |\n|---|---|---|---|---|---|---|---|"
        );
        for (tau, _, rows) in results {
            let r = &rows[vi];
            let _ = writeln!(
                s,
                "| {tau} | {:.4} | {:.4} | {:.0} | {:.1} | {:.1} | {:.0} | {:.2} |",
                r.xy[0], r.xy[1], r.luminance, r.lch[0], r.lch[1], r.lch[2], r.red_blue
            );
        }
    }
    let zenith = |i: usize| &results[i].2[0];
    let last = results.len() - 1;
    let _ = writeln!(
        s,
        "\n## What it shows\n\n\
         At τ {} the zenith is near black (L* {:.0}, C* {:.1}) and the sky opposite the sun \
         bluish (h {:.0}°, red/blue {:.2}); from τ {} on the sky is yellowish brown \
         (h {:.0}–{:.0}°) and its chroma grows with τ (zenith C* {:.1} at τ {} to {:.1} at τ {}). \
         Red/blue rises away from the sun and toward the horizon once dust dominates, from τ 0.1 (at τ 0.5: \
         {:.2} at the zenith, {:.2} at 30° up opposite the sun, {:.2} at the horizon there).",
        results[0].0,
        zenith(0).lch[0],
        zenith(0).lch[1],
        results[0].2[6].lch[2],
        results[0].2[6].red_blue,
        results[2].0,
        results[2..]
            .iter()
            .flat_map(|r| r.2.iter().map(|v| v.lch[2]))
            .fold(f64::INFINITY, f64::min),
        results[2..]
            .iter()
            .flat_map(|r| r.2.iter().map(|v| v.lch[2]))
            .fold(0.0, f64::max),
        zenith(2).lch[1],
        results[2].0,
        zenith(last).lch[1],
        results[last].0,
        results[3].2[0].red_blue,
        results[3].2[3].red_blue,
        results[3].2[6].red_blue,
    );
    let _ = writeln!(
        s,
        "\n## The white card\n\n| τ | luminance (cd m⁻²) |\n|---|---|"
    );
    for (tau, card, _) in results {
        let _ = writeln!(s, "| {tau} | {card:.0} |");
    }
    std::fs::write("docs/mars-sky-colour.md", s)
}

fn srgb8(rgb: [f64; 3]) -> [u8; 3] {
    // The card's white maps to 1 (the sky as it looks beside the card).
    rgb.map(|v| {
        let v = v.clamp(0.0, 1.0);
        let e = if v <= 0.003_130_8 {
            12.92 * v
        } else {
            1.055 * v.powf(1.0 / 2.4) - 0.055
        };
        (e * 255.0).round() as u8
    })
}

fn write_svg(results: &[(f64, f64, Vec<Row>)]) -> std::io::Result<()> {
    let cell = 48.0;
    let (left, top) = (70.0, 40.0);
    let width = left + VIEWS.len() as f64 * cell + 340.0;
    let height = top + results.len() as f64 * cell + 60.0;
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <text x=\"{left}\" y=\"16\">sky colour beside a white card (= 1); columns: the views of the report, top to bottom τ</text>\n"
    );
    for (i, (tau, _, rows)) in results.iter().enumerate() {
        let y = top + i as f64 * cell;
        let _ = writeln!(
            s,
            "<text x=\"8\" y=\"{}\">τ {tau}</text>",
            y + cell / 2.0 + 4.0
        );
        for (j, r) in rows.iter().enumerate() {
            let [cr, cg, cb] = srgb8(r.srgb);
            let _ = writeln!(
                s,
                "<rect x=\"{}\" y=\"{y}\" width=\"{}\" height=\"{}\" fill=\"rgb({cr},{cg},{cb})\"/>",
                left + j as f64 * cell,
                cell - 2.0,
                cell - 2.0
            );
        }
    }
    // The xy path of the zenith and the anti-sun horizon.
    let (ox, oy, size) = (left + VIEWS.len() as f64 * cell + 40.0, top, 260.0);
    let (x0, x1, y0, y1) = (0.30, 0.42, 0.31, 0.40);
    let px = |x: f64| ox + (x - x0) / (x1 - x0) * size;
    let py = |y: f64| oy + size - (y - y0) / (y1 - y0) * size;
    let _ = writeln!(
        s,
        "<rect x=\"{ox}\" y=\"{oy}\" width=\"{size}\" height=\"{size}\" fill=\"none\" stroke=\"#888\"/>\n\
         <text x=\"{ox}\" y=\"{}\">CIE x {x0}–{x1}, y {y0}–{y1}; ● zenith, ▲ horizon away from the sun; + D65</text>\n\
         <text x=\"{}\" y=\"{}\">+</text>",
        oy + size + 16.0,
        px(0.3127) - 3.0,
        py(0.3290) + 4.0
    );
    for (vi, marker) in [(0usize, "●"), (6, "▲")] {
        for (tau, _, rows) in results {
            let r = &rows[vi];
            let _ = writeln!(
                s,
                "<text x=\"{:.1}\" y=\"{:.1}\">{marker} {tau}</text>",
                px(r.xy[0]) - 4.0,
                py(r.xy[1]) + 4.0
            );
        }
    }
    s.push_str("</svg>\n");
    std::fs::write("docs/images/mars-sky-colour.svg", s)
}
