//! Writing and reading a table folder (`manifest.json` + `.npy` files).

use super::fnv1a64;
use super::input::{read_regular, MAX_TEXT_BYTES};
use super::npy::{decode_f32, encode_f32};
use super::output::OutputSet;
use crate::error::{Error, Result};
use crate::params::file::to_toml_string;
use crate::params::AtmosphereParameters;
use crate::precompute::phase_convolution::PhaseConvolution;
use crate::precompute::PrecomputeSettings;
use crate::tables::{MieQuotient, MultipleScattering, Table2D, Table4D, TableSet};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Version of the table folder layout; bump when files change meaning
/// (2: the scattering tables' 4th axis is the sun's azimuth, not ν; 3: the
/// sky half of μ is remapped by `unit_from_sky_distance`; 4: under a low sun
/// the tables are read geometrically in ν as well as μs, and the orders were
/// computed so; 5: the μs map is blended with one uniform in the sun's
/// zenith angle, `parameterization::MU_S_ANGLE_WEIGHT`; 6: with δ-M, the
/// single tables hold the single scattering of the chain's stronger beam
/// too, phaseless, `precompute::delta_m_single`, not the scattering table;
/// 7: the same layout, but the scattering integrals cut their rays by
/// optical depth, `precompute::path::scattering_segments`, so the tables of
/// thick atmospheres differ and caches of 6 must not serve them; 8: the
/// same layout, but `--orders auto` adds each channel's own tail with its
/// ratios extrapolated, `order_chain::tail_factor`, so dusty tables
/// differ; 9: `multiple_scattering.npy` and `multiple_mie_scattering.npy`
/// where the recipe derives them, `precompute::multiple`; 10: the same
/// layout, but the scattering density lies on its own μ axis, uniform in
/// the view angle, `ScatteringGrid::density_texel_mu`, so the orders ≥ 2
/// of dusty tables differ; 11: the same layout, but order 2's density
/// holds its Mie part ÷ p ⊛ p, `ScatteringDensity::mie_shape`, so the
/// orders ≥ 2 of dusty tables differ; 12: `mie_quotient.npy` and
/// `mie_quotient_shape.npy`, the Mie part of orders ≥ 2 ÷ p ⊛ p and that shape,
/// `tables::MieQuotient`, and the multiple-scattering pair's Rayleigh table
/// without that part; 13: the same layout, but δ-M truncates a thin
/// column at 1.8° on 128 polar cells and a thick one at 5.6° whatever the
/// cells, `DensityQuadrature::truncation_angle`, so dusty tables differ).
pub const FORMAT_VERSION: u32 = 13;
pub const MANIFEST: &str = "manifest.json";

/// The most a `.npy` header may add to its data (the format pads it to
/// 64 bytes; 64 KiB is far beyond any shape).
const NPY_HEADER_MAX_BYTES: u64 = 64 << 10;

/// The most angles a `mie_quotient_shape.npy` may hold (the chain
/// writes `MIE_SHAPE_POINTS`).
const MAX_SHAPE_ANGLES: usize = 1 << 16;

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct TableEntry {
    pub file: String,
    pub shape: Vec<usize>,
    pub axes: Vec<String>,
    pub units: String,
    pub description: String,
    /// `fnv1a64:` + hex digest of the whole `.npy` file.
    pub checksum: String,
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Manifest {
    pub format: String,
    pub version: u32,
    /// Cache key: a hash of the format version, parameters and settings.
    pub key: String,
    pub wavelengths_nm: [f64; 3],
    pub bottom_radius_m: f64,
    pub top_radius_m: f64,
    pub mu_s_min: f64,
    pub parameterization: String,
    pub settings: PrecomputeSettings,
    /// The atmosphere in its TOML format.
    pub atmosphere_toml: String,
    /// Per order computed, the fraction of radiance it added (see
    /// `TableSet::order_contributions`).
    pub order_contributions: Vec<f64>,
    /// Geometric tail added for the orders not computed.
    pub extrapolated_tail: f64,
    /// What the three channels hold when they are not `wavelengths_nm`:
    /// `precompute --wavelengths N`'s folded luminance (linear sRGB).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub channels: Option<String>,
    pub tables: BTreeMap<String, TableEntry>,
}

/// The cache key of a parameter set and settings.
pub fn cache_key(params: &AtmosphereParameters, settings: &PrecomputeSettings) -> String {
    let text = format!(
        "aresky-tables v{FORMAT_VERSION}\n{}\n{}",
        to_toml_string(params),
        serde_json::to_string(settings).expect("settings serialise")
    );
    format!("{:016x}", fnv1a64(text.as_bytes()))
}

fn checksum(bytes: &[u8]) -> String {
    format!("fnv1a64:{:016x}", fnv1a64(bytes))
}

struct TableSpec<'a> {
    name: &'static str,
    shape: Vec<usize>,
    axes: &'static [&'static str],
    units: &'static str,
    description: &'static str,
    data: std::borrow::Cow<'a, [f32]>,
}

fn specs(t: &TableSet) -> Vec<TableSpec<'_>> {
    let sd = t.scattering.dims;
    // The 4D tables: one shape and one set of axes.
    let scattering = |name, units, description, data| TableSpec {
        name,
        shape: vec![sd[0], sd[1], sd[2], sd[3], 3],
        axes: &["r", "mu", "mu_s", "nu", "channel"],
        units,
        description,
        data: std::borrow::Cow::Borrowed(data),
    };
    const TIMES_RAYLEIGH: &str =
        "W m^-2 nm^-1 (radiance x sr: multiply by the Rayleigh phase function in sr^-1)";
    const TIMES_MIE: &str = "W m^-2 nm^-1 (multiply by the Mie phase function in sr^-1)";
    let mut specs = vec![
        TableSpec {
            name: "optical_depth",
            shape: vec![t.optical_depth.height, t.optical_depth.width, 3],
            axes: &["r", "mu", "channel"],
            units: "dimensionless",
            description: "optical depth from (r, mu) to the top of the atmosphere; transmittance = exp(-value)",
            data: (&t.optical_depth.data[..]).into(),
        },
        TableSpec {
            name: "irradiance",
            shape: vec![t.irradiance.height, t.irradiance.width, 3],
            axes: &["r", "mu_s", "channel"],
            units: "W m^-2 nm^-1",
            description: "indirect (sky) irradiance on a horizontal surface, orders >= 2",
            data: (&t.irradiance.data[..]).into(),
        },
        scattering(
            "scattering",
            TIMES_RAYLEIGH,
            "single Rayleigh scattering + all higher orders divided by the Rayleigh phase function",
            &t.scattering.data,
        ),
        scattering(
            "single_mie_scattering",
            TIMES_MIE,
            "single Mie scattering without its phase function, per channel",
            &t.single_mie_scattering.data,
        ),
    ];
    if let Some(m) = &t.multiple_scattering {
        specs.push(scattering(
            "multiple_scattering",
            TIMES_RAYLEIGH,
            "scattering less the exact single Rayleigh scattering and less mie_quotient x its shape: orders >= 2 divided by the Rayleigh phase function",
            &m.rayleigh.data,
        ));
        specs.push(scattering(
            "multiple_mie_scattering",
            TIMES_MIE,
            "single_mie_scattering less the exact single Mie scattering (the delta-M beam's excess), without phase function",
            &m.mie.data,
        ));
    }
    if let Some(q) = &t.mie_quotient {
        specs.push(scattering(
            "mie_quotient",
            "W m^-2 nm^-1 (multiply by mie_quotient_shape in sr^-1)",
            "the Mie part of orders >= 2 divided by its shape (p * p of the chain's aerosol phase), also in scattering",
            &q.quotient.data,
        ));
        let values = q.shape.values();
        specs.push(TableSpec {
            name: "mie_quotient_shape",
            shape: vec![values.len(), 3],
            axes: &["scattering_angle", "channel"],
            units: "sr^-1",
            description: "mie_quotient's shape at scattering angles pi i / (n - 1), read linearly in the angle",
            data: values
                .iter()
                .flat_map(|v| v.as_vec3().to_array())
                .collect::<Vec<f32>>()
                .into(),
        });
    }
    specs
}

/// The files a table folder may hold: one `.npy` per table (the last,
/// multiple-scattering pair, where the set has it), then the manifest.
pub const TABLE_FOLDER_FILES: [&str; 9] = [
    "optical_depth.npy",
    "irradiance.npy",
    "scattering.npy",
    "single_mie_scattering.npy",
    "multiple_scattering.npy",
    "multiple_mie_scattering.npy",
    "mie_quotient.npy",
    "mie_quotient_shape.npy",
    MANIFEST,
];

/// Writes the table set to `dir` (created if missing).
pub fn write_tables(
    dir: &Path,
    params: &AtmosphereParameters,
    settings: &PrecomputeSettings,
    tables: &TableSet,
) -> Result<Manifest> {
    // Staged together, the manifest last: a file that cannot be written
    // leaves none of the set behind, and a folder with a manifest is whole.
    let mut outputs = OutputSet::default();
    let manifest = stage_tables(&mut outputs, dir, params, settings, tables, None)?;
    outputs.commit()?;
    Ok(manifest)
}

/// Stages the table set's files for `dir` (created if missing) in
/// `outputs`, the manifest last; `channels` says what the three channels
/// are when they are not `params`' wavelengths (folded luminance).
pub fn stage_tables(
    outputs: &mut OutputSet,
    dir: &Path,
    params: &AtmosphereParameters,
    settings: &PrecomputeSettings,
    tables: &TableSet,
    channels: Option<String>,
) -> Result<Manifest> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let mut entries = BTreeMap::new();
    for s in specs(tables) {
        let bytes = encode_f32(&s.shape, &s.data);
        let file = format!("{}.npy", s.name);
        outputs.stage(&dir.join(&file), &bytes)?;
        entries.insert(
            s.name.to_string(),
            TableEntry {
                file,
                shape: s.shape,
                axes: s.axes.iter().map(|a| a.to_string()).collect(),
                units: s.units.to_string(),
                description: s.description.to_string(),
                checksum: checksum(&bytes),
            },
        );
    }
    let manifest = Manifest {
        format: "aresky-tables".into(),
        version: FORMAT_VERSION,
        key: cache_key(params, settings),
        wavelengths_nm: params.wavelengths_nm.to_array(),
        bottom_radius_m: params.bottom_radius_m,
        top_radius_m: params.top_radius_m,
        mu_s_min: params.mu_s_min(),
        parameterization: "bruneton-2017; see docs/tables.md".into(),
        settings: *settings,
        atmosphere_toml: to_toml_string(params),
        order_contributions: tables.order_contributions.clone(),
        extrapolated_tail: tables.extrapolated_tail,
        channels,
        tables: entries,
    };
    let json = serde_json::to_string_pretty(&manifest).expect("manifest serialises");
    outputs.stage(&dir.join(MANIFEST), json.as_bytes())?;
    Ok(manifest)
}

/// Reads the manifest of a table folder.
pub fn read_manifest(dir: &Path) -> Result<Manifest> {
    let path = dir.join(MANIFEST);
    let bytes = read_regular(&path, MAX_TEXT_BYTES)?;
    let text = String::from_utf8(bytes).map_err(|_| Error::TableFile {
        path: path.clone(),
        reason: "not UTF-8 text".into(),
    })?;
    parse_manifest(&text, &path)
}

/// Parses manifest text (`path` names it in errors) and checks its format
/// and version.
pub fn parse_manifest(text: &str, path: &Path) -> Result<Manifest> {
    let path = path.to_path_buf();
    let m: Manifest = serde_json::from_str(text).map_err(|e| Error::TableFile {
        path: path.clone(),
        reason: format!("malformed manifest: {e}"),
    })?;
    if m.format != "aresky-tables" || m.version != FORMAT_VERSION {
        return Err(Error::TableFile {
            path,
            reason: format!(
                "format {} v{} is not aresky-tables v{FORMAT_VERSION}",
                m.format, m.version
            ),
        });
    }
    Ok(m)
}

fn load_table(dir: &Path, m: &Manifest, name: &str, expected_shape: &[usize]) -> Result<Vec<f32>> {
    let entry = m.tables.get(name).ok_or_else(|| Error::TableFile {
        path: dir.join(MANIFEST),
        reason: format!("no table `{name}`"),
    })?;
    let path: PathBuf = dir.join(&entry.file);
    let bad = |reason: String| Error::TableFile {
        path: path.clone(),
        reason,
    };
    // The manifest's claim is checked before the file is read.
    if entry.shape != expected_shape {
        return Err(bad(format!(
            "the manifest claims shape {:?}, expected {expected_shape:?}",
            entry.shape
        )));
    }
    let data_bytes = expected_shape.iter().product::<usize>() as u64 * 4;
    let bytes = read_regular(&path, data_bytes + NPY_HEADER_MAX_BYTES)?;
    if checksum(&bytes) != entry.checksum {
        return Err(bad(
            "checksum does not match the manifest (corrupt file)".into()
        ));
    }
    let (shape, data) = decode_f32(&bytes, &path)?;
    if shape != expected_shape {
        return Err(bad(format!("shape {shape:?}, expected {expected_shape:?}")));
    }
    if data.iter().any(|v| !v.is_finite()) {
        return Err(bad("contains non-finite values".into()));
    }
    Ok(data)
}

/// Reads a table folder written for `params` and `settings`; a folder made
/// for other parameters, or with a corrupt file, is an error.
pub fn read_tables(
    dir: &Path,
    params: &AtmosphereParameters,
    settings: &PrecomputeSettings,
) -> Result<TableSet> {
    let m = read_manifest(dir)?;
    let key = cache_key(params, settings);
    if m.key != key || m.settings != *settings || m.atmosphere_toml != to_toml_string(params) {
        return Err(Error::TableFile {
            path: dir.join(MANIFEST),
            reason: format!("made for other parameters (key {}, expected {key})", m.key),
        });
    }
    let res = settings.resolution;
    let sd = [
        res.scattering_r,
        res.scattering_mu,
        res.scattering_mu_s,
        res.scattering_nu,
    ];
    let t = load_table(
        dir,
        &m,
        "optical_depth",
        &[res.transmittance_r, res.transmittance_mu, 3],
    )?;
    let e = load_table(
        dir,
        &m,
        "irradiance",
        &[res.irradiance_r, res.irradiance_mu_s, 3],
    )?;
    let s4 = [sd[0], sd[1], sd[2], sd[3], 3];
    let table = |name: &str| -> Result<Table4D> {
        Ok(Table4D {
            dims: sd,
            data: load_table(dir, &m, name, &s4)?,
        })
    };
    let scattering = table("scattering")?;
    let single_mie_scattering = table("single_mie_scattering")?;
    let multiple_scattering = if m.tables.contains_key("multiple_scattering") {
        Some(MultipleScattering {
            rayleigh: table("multiple_scattering")?,
            mie: table("multiple_mie_scattering")?,
        })
    } else {
        None
    };
    let mie_quotient = match m.tables.get("mie_quotient_shape") {
        Some(entry) => {
            // The manifest's count, bounded before anything is sized by it.
            let n = entry.shape.first().copied().unwrap_or(0);
            if n > MAX_SHAPE_ANGLES {
                return Err(Error::TableFile {
                    path: dir.join(MANIFEST),
                    reason: format!(
                        "mie_quotient_shape claims {n} angles, more than {MAX_SHAPE_ANGLES}"
                    ),
                });
            }
            let values = load_table(dir, &m, "mie_quotient_shape", &[n, 3])?;
            let shape = PhaseConvolution::from_values(
                values
                    .chunks_exact(3)
                    .map(|v| glam::Vec3::from_slice(v).as_dvec3())
                    .collect(),
            )
            .ok_or_else(|| Error::TableFile {
                path: dir.join(MANIFEST),
                reason: format!("mie_quotient_shape has {n} angles, at least 2 expected"),
            })?;
            Some(MieQuotient {
                quotient: table("mie_quotient")?,
                shape,
            })
        }
        None => None,
    };
    let tables = TableSet {
        resolution: res,
        optical_depth: Table2D {
            width: res.transmittance_mu,
            height: res.transmittance_r,
            data: t,
        },
        irradiance: Table2D {
            width: res.irradiance_mu_s,
            height: res.irradiance_r,
            data: e,
        },
        scattering,
        single_mie_scattering,
        multiple_scattering,
        mie_quotient,
        order_contributions: m.order_contributions,
        extrapolated_tail: m.extrapolated_tail,
    };
    tables.check_finite().map_err(|e| Error::TableFile {
        path: dir.to_path_buf(),
        reason: e.to_string(),
    })?;
    Ok(tables)
}
