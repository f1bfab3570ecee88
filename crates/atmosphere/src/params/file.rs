//! The atmosphere TOML format (documented in `docs/atmosphere-format.md`).
//!
//! Parsing goes through plain serde structs that mirror the file (unknown
//! keys are errors), then [`validate`] turns them into
//! [`AtmosphereParameters`], naming the key of any bad value.

use super::dust::{DustComponent, RefractiveIndexTable};
use super::limits::*;
use super::{
    AbsorptionComponent, AtmosphereParameters, DensityLayer, DensityProfile, MieComponent,
    RayleighComponent,
};
use crate::error::{Error, Result};
use crate::physics::mie::SizeDistribution;
use crate::physics::phase::PhaseFunction;
use crate::physics::phase::TabulatedPhase;
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::sync::Arc;

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct AtmosphereFile {
    name: String,
    bottom_radius: f64,
    top_radius: f64,
    wavelengths: Vec<f64>,
    solar_irradiance: Vec<f64>,
    sun_angular_radius: f64,
    max_sun_zenith_angle: f64,
    ground_albedo: Vec<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    rayleigh: Option<RayleighFile>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mie: Option<MieFile>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    absorption: Option<AbsorptionFile>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    dust: Option<DustFile>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct DustFile {
    optical_depth: f64,
    reference_wavelength: f64,
    size_distribution: SizeDistributionFile,
    refractive_index: RefractiveIndexFile,
    density: Vec<LayerFile>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
enum SizeDistributionFile {
    ModifiedGamma { r_eff: f64, v_eff: f64 },
    LogNormal { r_eff: f64, v_eff: f64 },
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(untagged)]
enum RefractiveIndexFile {
    Named(String),
    Table {
        wavelengths: Vec<f64>,
        n: Vec<f64>,
        k: Vec<f64>,
    },
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RayleighFile {
    scattering: Vec<f64>,
    density: Vec<LayerFile>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MieFile {
    scattering: Vec<f64>,
    extinction: Vec<f64>,
    phase: PhaseFile,
    density: Vec<LayerFile>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct AbsorptionFile {
    extinction: Vec<f64>,
    density: Vec<LayerFile>,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct LayerFile {
    #[serde(default, skip_serializing_if = "is_zero")]
    width: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    exp_term: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    exp_scale: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    linear_term: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    constant_term: f64,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(untagged)]
enum OneOrMany {
    One(f64),
    Many(Vec<f64>),
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
enum PhaseFile {
    CornetteShanks {
        g: OneOrMany,
    },
    HenyeyGreenstein {
        g: OneOrMany,
    },
    /// α HG(g1) + (1 − α) HG(g2).
    TwoTermHenyeyGreenstein {
        g1: OneOrMany,
        g2: OneOrMany,
        alpha: OneOrMany,
    },
    /// `angles` in degrees from 0 to 180, `values` one [r, g, b] per angle.
    Tabulated {
        angles: Vec<f64>,
        values: Vec<Vec<f64>>,
    },
}

/// Parses an atmosphere from TOML text; `source_name` (a path or preset name)
/// prefixes error messages.
pub fn parse_atmosphere_toml(text: &str, source_name: &str) -> Result<AtmosphereParameters> {
    let file: AtmosphereFile = toml::from_str(text).map_err(|e| Error::Parse {
        source_name: source_name.to_string(),
        message: e.to_string().trim_end().to_string(),
    })?;
    validate(file).map_err(|e| match e {
        Error::InvalidParameter { field, reason } => Error::InvalidParameter {
            field: format!("{source_name}: {field}"),
            reason,
        },
        other => other,
    })
}

/// Reads and parses an atmosphere TOML file.
pub fn load_atmosphere_file(path: &Path) -> Result<AtmosphereParameters> {
    let text = crate::io::input::read_text(path)?;
    parse_atmosphere_toml(&text, &path.display().to_string())
}

/// Writes the parameters in the TOML format (round-trips through
/// [`parse_atmosphere_toml`]).
pub fn to_toml_string(p: &AtmosphereParameters) -> String {
    let layers = |d: &DensityProfile| -> Vec<LayerFile> {
        d.layers
            .iter()
            .map(|l| LayerFile {
                width: l.width_m,
                exp_term: l.exp_term,
                exp_scale: l.exp_scale_per_m,
                linear_term: l.linear_term_per_m,
                constant_term: l.constant_term,
            })
            .collect()
    };
    let g_file = |g: DVec3| {
        if g.x == g.y && g.y == g.z {
            OneOrMany::One(g.x)
        } else {
            OneOrMany::Many(g.to_array().to_vec())
        }
    };
    let file = AtmosphereFile {
        name: p.name.clone(),
        bottom_radius: p.bottom_radius_m,
        top_radius: p.top_radius_m,
        wavelengths: p.wavelengths_nm.to_array().to_vec(),
        solar_irradiance: p.solar_irradiance.to_array().to_vec(),
        sun_angular_radius: p.sun_angular_radius_rad,
        max_sun_zenith_angle: p.max_sun_zenith_angle_deg,
        ground_albedo: p.ground_albedo.to_array().to_vec(),
        rayleigh: p.rayleigh.as_ref().map(|c| RayleighFile {
            scattering: c.scattering_per_m.to_array().to_vec(),
            density: layers(&c.density),
        }),
        mie: p
            .mie
            .as_ref()
            .filter(|_| p.dust.is_none())
            .map(|c| MieFile {
                scattering: c.scattering_per_m.to_array().to_vec(),
                extinction: c.extinction_per_m.to_array().to_vec(),
                phase: match &c.phase {
                    PhaseFunction::CornetteShanks { g } => {
                        PhaseFile::CornetteShanks { g: g_file(*g) }
                    }
                    PhaseFunction::HenyeyGreenstein { g } => {
                        PhaseFile::HenyeyGreenstein { g: g_file(*g) }
                    }
                    PhaseFunction::TwoTermHenyeyGreenstein { g1, g2, alpha } => {
                        PhaseFile::TwoTermHenyeyGreenstein {
                            g1: g_file(*g1),
                            g2: g_file(*g2),
                            alpha: g_file(*alpha),
                        }
                    }
                    PhaseFunction::Tabulated(t) => PhaseFile::Tabulated {
                        angles: t.angles_deg.clone(),
                        values: t.values.iter().map(|v| v.to_vec()).collect(),
                    },
                },
                density: layers(&c.density),
            }),
        absorption: p.absorption.as_ref().map(|c| AbsorptionFile {
            extinction: c.extinction_per_m.to_array().to_vec(),
            density: layers(&c.density),
        }),
        dust: p.dust.as_ref().map(|d| DustFile {
            optical_depth: d.optical_depth,
            reference_wavelength: d.reference_wavelength_nm,
            size_distribution: match d.size_distribution {
                SizeDistribution::ModifiedGamma { r_eff_m, v_eff } => {
                    SizeDistributionFile::ModifiedGamma {
                        r_eff: r_eff_m,
                        v_eff,
                    }
                }
                SizeDistribution::LogNormal { r_eff_m, v_eff } => SizeDistributionFile::LogNormal {
                    r_eff: r_eff_m,
                    v_eff,
                },
            },
            refractive_index: match &d.refractive_index.name {
                Some(name) => RefractiveIndexFile::Named(name.clone()),
                None => RefractiveIndexFile::Table {
                    wavelengths: d.refractive_index.wavelengths_nm.clone(),
                    n: d.refractive_index.n.clone(),
                    k: d.refractive_index.k.clone(),
                },
            },
            density: layers(&d.density),
        }),
    };
    toml::to_string(&file).expect("atmosphere parameters always serialise")
}

fn finite(field: &str, x: f64) -> Result<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(Error::invalid(
            field,
            format!("must be a finite number, got {x}"),
        ))
    }
}

fn channels(field: &str, v: &[f64]) -> Result<DVec3> {
    if v.len() != 3 {
        return Err(Error::invalid(
            field,
            format!(
                "expected 3 values (one per entry of `wavelengths`), got {}",
                v.len()
            ),
        ));
    }
    for (i, &x) in v.iter().enumerate() {
        finite(&format!("{field}[{i}]"), x)?;
    }
    Ok(DVec3::new(v[0], v[1], v[2]))
}

fn non_negative_channels(field: &str, v: &[f64]) -> Result<DVec3> {
    let c = channels(field, v)?;
    for (i, x) in c.to_array().into_iter().enumerate() {
        if x < 0.0 {
            return Err(Error::invalid(
                format!("{field}[{i}]"),
                format!("must be ≥ 0, got {x}"),
            ));
        }
    }
    Ok(c)
}

/// Channels in [0, `max`] (`unit` names the unit in the message).
fn bounded_channels(field: &str, v: &[f64], max: f64, unit: &str) -> Result<DVec3> {
    let c = non_negative_channels(field, v)?;
    for (i, x) in c.to_array().into_iter().enumerate() {
        if x > max {
            return Err(Error::invalid(
                format!("{field}[{i}]"),
                format!("must be ≤ {max:e} {unit}, got {x:e}"),
            ));
        }
    }
    Ok(c)
}

/// Scattering, extinction or absorption coefficients: [0, 1] m⁻¹.
fn coefficients(field: &str, v: &[f64]) -> Result<DVec3> {
    bounded_channels(field, v, MAX_COEFFICIENT_PER_M, "m⁻¹")
}

fn profile(field: &str, layers: &[LayerFile]) -> Result<DensityProfile> {
    if layers.is_empty() {
        return Err(Error::invalid(field, "needs at least one layer"));
    }
    if layers.len() > MAX_DENSITY_LAYERS {
        return Err(Error::invalid(
            field,
            format!(
                "has {} layers; at most {MAX_DENSITY_LAYERS} are taken (the GPU's precomputation takes 4)",
                layers.len()
            ),
        ));
    }
    let mut out = Vec::with_capacity(layers.len());
    for (i, l) in layers.iter().enumerate() {
        let f = |name: &str, x: f64| finite(&format!("{field}[{i}].{name}"), x);
        let layer = DensityLayer {
            width_m: f("width", l.width)?,
            exp_term: f("exp_term", l.exp_term)?,
            exp_scale_per_m: f("exp_scale", l.exp_scale)?,
            linear_term_per_m: f("linear_term", l.linear_term)?,
            constant_term: f("constant_term", l.constant_term)?,
        };
        if layer.width_m < 0.0 {
            return Err(Error::invalid(
                format!("{field}[{i}].width"),
                format!("must be ≥ 0 metres, got {}", layer.width_m),
            ));
        }
        out.push(layer);
    }
    Ok(DensityProfile::new(out))
}

fn asymmetry(field: &str, g: &OneOrMany) -> Result<DVec3> {
    let g = match g {
        OneOrMany::One(x) => DVec3::splat(finite(field, *x)?),
        OneOrMany::Many(v) => channels(field, v)?,
    };
    for x in g.to_array() {
        if !(x > -1.0 && x < 1.0) {
            return Err(Error::invalid(
                field,
                format!("asymmetry parameter must lie in (−1, 1), got {x}"),
            ));
        }
    }
    Ok(g)
}

/// The first lobe's weight α of a two-term phase function, in [0, 1] (a
/// weight outside it can make the phase function negative).
fn lobe_weight(field: &str, alpha: &OneOrMany) -> Result<DVec3> {
    let a = match alpha {
        OneOrMany::One(x) => DVec3::splat(finite(field, *x)?),
        OneOrMany::Many(v) => channels(field, v)?,
    };
    for x in a.to_array() {
        if !(0.0..=1.0).contains(&x) {
            return Err(Error::invalid(
                field,
                format!("lobe weight must lie in [0, 1], got {x}"),
            ));
        }
    }
    Ok(a)
}

fn validate(f: AtmosphereFile) -> Result<AtmosphereParameters> {
    let bottom = finite("bottom_radius", f.bottom_radius)?;
    if !(MIN_RADIUS_M..=MAX_RADIUS_M).contains(&bottom) {
        return Err(Error::invalid(
            "bottom_radius",
            format!("must lie in [{MIN_RADIUS_M:e}, {MAX_RADIUS_M:e}] metres, got {bottom:e} m"),
        ));
    }
    let top = finite("top_radius", f.top_radius)?;
    if top <= bottom {
        return Err(Error::invalid(
            "top_radius",
            format!("must be greater than bottom_radius ({bottom} m), got {top} m"),
        ));
    }
    if top > MAX_RADIUS_M {
        return Err(Error::invalid(
            "top_radius",
            format!("must be at most {MAX_RADIUS_M:e} metres, got {top:e} m"),
        ));
    }
    let thickness = top - bottom;
    if !(MIN_THICKNESS_M..=bottom).contains(&thickness) {
        return Err(Error::invalid(
            "top_radius",
            format!(
                "the atmosphere's thickness (top_radius − bottom_radius = {thickness} m) must lie in [{MIN_THICKNESS_M}, bottom_radius = {bottom}] metres"
            ),
        ));
    }
    let wavelengths = channels("wavelengths", &f.wavelengths)?;
    if wavelengths.min_element() <= 0.0 {
        return Err(Error::invalid("wavelengths", "must be > 0 nm"));
    }
    let solar = bounded_channels(
        "solar_irradiance",
        &f.solar_irradiance,
        MAX_SOLAR_IRRADIANCE,
        "W m⁻² nm⁻¹",
    )?;
    let alpha = finite("sun_angular_radius", f.sun_angular_radius)?;
    if !(MIN_SUN_ANGULAR_RADIUS_RAD..0.5).contains(&alpha) {
        return Err(Error::invalid(
            "sun_angular_radius",
            format!("must lie in [{MIN_SUN_ANGULAR_RADIUS_RAD:e}, 0.5) radians, got {alpha}"),
        ));
    }
    let max_sza = finite("max_sun_zenith_angle", f.max_sun_zenith_angle)?;
    if !(max_sza > 90.0 && max_sza <= 180.0) {
        return Err(Error::invalid(
            "max_sun_zenith_angle",
            format!("must lie in (90, 180] degrees, got {max_sza}"),
        ));
    }
    let albedo = non_negative_channels("ground_albedo", &f.ground_albedo)?;
    if albedo.max_element() > 1.0 {
        return Err(Error::invalid("ground_albedo", "must lie in [0, 1]"));
    }
    let rayleigh = match &f.rayleigh {
        None => None,
        Some(r) => Some(RayleighComponent {
            scattering_per_m: coefficients("rayleigh.scattering", &r.scattering)?,
            density: profile("rayleigh.density", &r.density)?,
        }),
    };
    let mie = match &f.mie {
        None => None,
        Some(m) => {
            let scattering = coefficients("mie.scattering", &m.scattering)?;
            let extinction = coefficients("mie.extinction", &m.extinction)?;
            for i in 0..3 {
                // Tolerate rounding in files that give both to a few digits.
                if scattering[i] > extinction[i] * (1.0 + 1e-9) {
                    return Err(Error::invalid(
                        format!("mie.extinction[{i}]"),
                        format!(
                            "must be ≥ mie.scattering[{i}] ({}), got {} (single-scattering albedo > 1)",
                            scattering[i], extinction[i]
                        ),
                    ));
                }
            }
            let phase = match &m.phase {
                PhaseFile::CornetteShanks { g } => PhaseFunction::CornetteShanks {
                    g: asymmetry("mie.phase.g", g)?,
                },
                PhaseFile::HenyeyGreenstein { g } => PhaseFunction::HenyeyGreenstein {
                    g: asymmetry("mie.phase.g", g)?,
                },
                PhaseFile::TwoTermHenyeyGreenstein { g1, g2, alpha } => {
                    PhaseFunction::TwoTermHenyeyGreenstein {
                        g1: asymmetry("mie.phase.g1", g1)?,
                        g2: asymmetry("mie.phase.g2", g2)?,
                        alpha: lobe_weight("mie.phase.alpha", alpha)?,
                    }
                }
                PhaseFile::Tabulated { angles, values } => tabulated_phase(angles, values)?,
            };
            Some(MieComponent {
                scattering_per_m: scattering,
                extinction_per_m: extinction,
                phase,
                density: profile("mie.density", &m.density)?,
            })
        }
    };
    if f.dust.is_some() && f.mie.is_some() {
        return Err(Error::invalid(
            "dust",
            "give either [mie] (coefficients) or [dust] (Mie theory), not both",
        ));
    }
    let dust = match &f.dust {
        None => None,
        Some(d) => Some(dust_component(d, wavelengths, top - bottom)?),
    };
    let mie = match &dust {
        Some(d) => {
            let m = d.mie_component();
            if m.extinction_per_m.max_element() > MAX_COEFFICIENT_PER_M {
                return Err(Error::invalid(
                    "dust.optical_depth",
                    format!(
                        "{} gives a dust extinction of {:e} m⁻¹ at density 1, more than {MAX_COEFFICIENT_PER_M} m⁻¹",
                        d.optical_depth,
                        m.extinction_per_m.max_element()
                    ),
                ));
            }
            Some(m)
        }
        None => mie,
    };
    let absorption = match &f.absorption {
        None => None,
        Some(a) => Some(AbsorptionComponent {
            extinction_per_m: coefficients("absorption.extinction", &a.extinction)?,
            density: profile("absorption.density", &a.density)?,
        }),
    };
    Ok(AtmosphereParameters {
        name: f.name,
        bottom_radius_m: bottom,
        top_radius_m: top,
        wavelengths_nm: wavelengths,
        solar_irradiance: solar,
        sun_angular_radius_rad: alpha,
        max_sun_zenith_angle_deg: max_sza,
        ground_albedo: albedo,
        rayleigh,
        mie,
        absorption,
        dust,
    })
}

/// Also false for NaN entries.
fn strictly_increasing(v: &[f64]) -> bool {
    v.windows(2)
        .all(|w| w[1].partial_cmp(&w[0]) == Some(std::cmp::Ordering::Greater))
}

fn tabulated_phase(angles: &[f64], values: &[Vec<f64>]) -> Result<PhaseFunction> {
    let field = "mie.phase";
    if angles.len() < 2 || angles.len() != values.len() {
        return Err(Error::invalid(
            field,
            format!(
                "needs at least 2 angles and one [r, g, b] row per angle, got {} angles and {} rows",
                angles.len(),
                values.len()
            ),
        ));
    }
    if angles[0] != 0.0 || *angles.last().unwrap() != 180.0 {
        return Err(Error::invalid(
            format!("{field}.angles"),
            "must run from 0 to 180 degrees",
        ));
    }
    if !strictly_increasing(angles) {
        return Err(Error::invalid(
            format!("{field}.angles"),
            "must increase strictly",
        ));
    }
    let mut rows = Vec::with_capacity(values.len());
    for (i, v) in values.iter().enumerate() {
        let c = channels(&format!("{field}.values[{i}]"), v)?;
        if c.min_element() <= 0.0 {
            return Err(Error::invalid(
                format!("{field}.values[{i}]"),
                "must be > 0",
            ));
        }
        rows.push(c.to_array());
    }
    Ok(PhaseFunction::Tabulated(Arc::new(TabulatedPhase::new(
        angles.to_vec(),
        rows,
    ))))
}

fn dust_component(d: &DustFile, wavelengths: DVec3, thickness_m: f64) -> Result<DustComponent> {
    let tau = finite("dust.optical_depth", d.optical_depth)?;
    if !(0.0..=MAX_DUST_OPTICAL_DEPTH).contains(&tau) {
        return Err(Error::invalid(
            "dust.optical_depth",
            format!("must lie in [0, {MAX_DUST_OPTICAL_DEPTH}], got {tau}"),
        ));
    }
    let reference = finite("dust.reference_wavelength", d.reference_wavelength)?;
    if reference <= 0.0 {
        return Err(Error::invalid(
            "dust.reference_wavelength",
            "must be > 0 nm",
        ));
    }
    let (r_eff, v_eff, gamma) = match d.size_distribution {
        SizeDistributionFile::ModifiedGamma { r_eff, v_eff } => (r_eff, v_eff, true),
        SizeDistributionFile::LogNormal { r_eff, v_eff } => (r_eff, v_eff, false),
    };
    let r_eff = finite("dust.size_distribution.r_eff", r_eff)?;
    if !(r_eff > 0.0 && r_eff < 1e-3) {
        return Err(Error::invalid(
            "dust.size_distribution.r_eff",
            format!("must lie in (0, 1e-3) metres, got {r_eff}"),
        ));
    }
    let v_eff = finite("dust.size_distribution.v_eff", v_eff)?;
    let v_max = if gamma { 0.5 } else { 3.0 };
    if !(v_eff > 0.0 && v_eff < v_max) {
        return Err(Error::invalid(
            "dust.size_distribution.v_eff",
            format!("must lie in (0, {v_max}), got {v_eff}"),
        ));
    }
    let size_distribution = if gamma {
        SizeDistribution::ModifiedGamma {
            r_eff_m: r_eff,
            v_eff,
        }
    } else {
        SizeDistribution::LogNormal {
            r_eff_m: r_eff,
            v_eff,
        }
    };
    let index = match &d.refractive_index {
        RefractiveIndexFile::Named(name) => RefractiveIndexTable::named(name).ok_or_else(|| {
            Error::invalid(
                "dust.refractive_index",
                format!("unknown table `{name}` (built in: wolff-2009)"),
            )
        })?,
        RefractiveIndexFile::Table { wavelengths, n, k } => {
            let field = "dust.refractive_index";
            if wavelengths.len() < 2 || n.len() != wavelengths.len() || k.len() != wavelengths.len()
            {
                return Err(Error::invalid(
                    field,
                    "needs ≥ 2 wavelengths and as many n and k values",
                ));
            }
            if !strictly_increasing(wavelengths) {
                return Err(Error::invalid(
                    format!("{field}.wavelengths"),
                    "must increase strictly",
                ));
            }
            for (i, (&ni, &ki)) in n.iter().zip(k).enumerate() {
                if !(ni.is_finite() && ni > 0.0 && ni <= MAX_REAL_INDEX) {
                    return Err(Error::invalid(
                        format!("{field}.n[{i}]"),
                        format!("must be in (0, {MAX_REAL_INDEX}], got {ni}"),
                    ));
                }
                if !(ki.is_finite() && (0.0..=MAX_IMAGINARY_INDEX).contains(&ki)) {
                    return Err(Error::invalid(
                        format!("{field}.k[{i}]"),
                        format!("must be in [0, {MAX_IMAGINARY_INDEX}] (Mie theory's cost grows with k), got {ki}"),
                    ));
                }
            }
            RefractiveIndexTable {
                name: None,
                wavelengths_nm: wavelengths.clone(),
                n: n.clone(),
                k: k.clone(),
            }
        }
    };
    for w in [wavelengths.x, wavelengths.y, wavelengths.z, reference] {
        if index.at(w).is_none() {
            return Err(Error::invalid(
                "dust.refractive_index",
                format!(
                    "does not cover {w} nm (table spans {}–{} nm)",
                    index.wavelengths_nm[0],
                    index.wavelengths_nm.last().unwrap()
                ),
            ));
        }
    }
    let density = profile("dust.density", &d.density)?;
    Ok(DustComponent::new(
        tau,
        reference,
        size_distribution,
        index,
        density,
        wavelengths,
        thickness_m,
    ))
}

/// Validates parameters built in code (presets, tests) with the same rules
/// as files, by round-tripping through the file format. Dust is checked
/// through the aerosol coefficients it produced (a negative or NaN optical
/// depth shows there), so Mie theory is not rerun.
pub fn validate_parameters(p: &AtmosphereParameters) -> Result<()> {
    let mut q = p.clone();
    if let Some(d) = q.dust.take() {
        if !(0.0..=MAX_DUST_OPTICAL_DEPTH).contains(&d.optical_depth) {
            return Err(Error::invalid(
                format!("{}: dust.optical_depth", p.name),
                format!(
                    "must lie in [0, {MAX_DUST_OPTICAL_DEPTH}], got {}",
                    d.optical_depth
                ),
            ));
        }
    }
    parse_atmosphere_toml(&to_toml_string(&q), &p.name).map(|_| ())
}
