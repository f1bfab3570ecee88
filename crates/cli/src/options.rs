//! Options shared by the subcommands: the atmosphere, orders, table sizes,
//! the cache, and the progress bar.

use anyhow::{bail, Context, Result};
use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::io::cache::{cache_dir, load_or_compute_groups_with, CacheOutcome};
use aresky_atmosphere::params::presets::preset_or_file;
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::{precompute_groups, PrecomputeSettings, Stage};
use aresky_atmosphere::spectral::luminance::luminance_model;
use aresky_atmosphere::spectral::{visible_wavelengths_nm, SpectralAtmosphere, SpectralModel};
use aresky_atmosphere::tables::{TableResolution, TableSet};
use aresky_frame::tonemap::Quantise;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

/// The colour space of EXR outputs.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColorSpace {
    /// Linear sRGB (D65), channels R G B.
    Srgb,
    /// CIE 1931 XYZ (2°), channels X Y Z (the distance, if written, as
    /// `distance`).
    Xyz,
}

/// How EXR outputs hold colour (PNG is always tone-mapped sRGB).
#[derive(Args, Debug, Clone)]
pub struct OutputColorArgs {
    /// EXR colour space: `srgb` (linear, D65) or `xyz` (CIE 1931); `xyz`
    /// needs CIE colour (`--wavelengths N`).
    #[arg(long, value_enum, default_value = "srgb")]
    pub color_space: ColorSpace,
    /// EXR values in photometric units, cd m⁻² (Y is the luminance),
    /// instead of the radiance scale; needs `--wavelengths N`.
    #[arg(long)]
    pub photometric: bool,
    /// Photographic exposure of the PNG, EV at ISO 100 (EV100): the
    /// saturating luminance is 1.2 × 2^EV100 cd m⁻² (the ISO 12232
    /// saturation-based speed with 78 / (100 × 0.65)); replaces the scene's
    /// or `--exposure`. "Sunny 16" is EV100 15 on Earth, ≈ 13.8 on Mars
    /// (43 % of the sunlight); needs CIE colour.
    #[arg(long, allow_negative_numbers = true)]
    pub ev100: Option<f64>,
    /// Round the PNG to the nearest 8-bit step, without the triangular
    /// dither that keeps smooth skies from banding (for bit-exact
    /// comparisons). The EXR is never dithered.
    #[arg(long)]
    pub no_dither: bool,
}

/// The luminance (cd m⁻²) that saturates an ISO 100 exposure of `ev100`
/// (ISO 12232 saturation-based speed: L_sat = 78 / (S q) 2^EV with
/// S = 100, q = 0.65).
pub fn saturating_luminance_cd_m2(ev100: f64) -> f64 {
    78.0 / (100.0 * 0.65) * 2f64.powf(ev100)
}

impl OutputColorArgs {
    /// How the PNG is quantised: dithered unless `--no-dither`.
    pub fn quantise(&self) -> Quantise {
        match self.no_dither {
            true => Quantise::Nearest,
            false => Quantise::Triangular,
        }
    }

    /// The PNG's exposure: from `--ev100` on CIE colour (pixel luminance ÷
    /// the saturating luminance), else `fallback`.
    pub fn png_exposure(&self, fallback: f32, wavelengths: Option<usize>) -> Result<f32> {
        let Some(ev) = self.ev100 else {
            return Ok(fallback);
        };
        if !(ev.is_finite() && (-10.0..=30.0).contains(&ev)) {
            bail!("--ev100 {ev}: must lie in [-10, 30]");
        }
        let Some(n) = wavelengths else {
            bail!(
                "--ev100: needs CIE colour (luminance), which three-wavelength radiances do not have; use --wavelengths N"
            );
        };
        let cd_per_unit = aresky_atmosphere::spectral::candela_per_unit(&visible_wavelengths_nm(n));
        Ok((cd_per_unit / saturating_luminance_cd_m2(ev)) as f32)
    }

    /// The EXR colour for a model of `wavelengths` (None: the atmosphere's
    /// own three, which have no CIE colour).
    pub fn exr_color(&self, wavelengths: Option<usize>) -> Result<crate::image_io::ExrColor> {
        let xyz = self.color_space == ColorSpace::Xyz;
        let Some(n) = wavelengths else {
            if xyz || self.photometric {
                bail!(
                    "{}: needs CIE colour, which three-wavelength radiances do not have; use --wavelengths N (e.g. 15; the earth and Mars presets have it by default)",
                    if xyz { "--color-space xyz" } else { "--photometric" }
                );
            }
            return Ok(Default::default());
        };
        let scale = if self.photometric {
            aresky_atmosphere::spectral::candela_per_unit(&visible_wavelengths_nm(n)) as f32
        } else {
            1.0
        };
        Ok(crate::image_io::ExrColor { xyz, scale })
    }
}

/// The most wavelengths `--wavelengths` takes (each 3 cost one table set).
pub const MAX_WAVELENGTHS: usize = 96;

/// The wavelengths of atmospheres with a spectral form when none are asked
/// for (Bruneton 2017's and CosmoScout VR's 15, 360–830 nm).
pub const DEFAULT_WAVELENGTHS: usize = aresky_atmosphere::spectral::SPECTRAL_WAVELENGTHS;

/// `--wavelengths`: N wavelengths from 360 to 830 nm in CIE colour, or
/// `rgb`: the atmosphere's own three, written out as R, G, B.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wavelengths {
    Rgb,
    Spectral(usize),
}

impl std::str::FromStr for Wavelengths {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        if s.eq_ignore_ascii_case("rgb") {
            return Ok(Wavelengths::Rgb);
        }
        match s.parse::<i64>() {
            Ok(n) if (3..=MAX_WAVELENGTHS as i64).contains(&n) => {
                Ok(Wavelengths::Spectral(n as usize))
            }
            Ok(n) => Err(format!("{n}: expected 3 to {MAX_WAVELENGTHS}, or rgb")),
            Err(_) => Err(format!("`{s}`: expected a number of wavelengths or rgb")),
        }
    }
}

impl std::fmt::Display for Wavelengths {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Wavelengths::Rgb => write!(f, "rgb"),
            Wavelengths::Spectral(n) => write!(f, "{n}"),
        }
    }
}

/// The wavelength count for `params`: as asked, or by default
/// [`DEFAULT_WAVELENGTHS`] for the atmospheres with a spectral form and
/// their own three (None) for the others.
pub fn wavelengths_for(asked: Option<Wavelengths>, params: &AtmosphereParameters) -> Option<usize> {
    match asked {
        Some(Wavelengths::Rgb) => None,
        Some(Wavelengths::Spectral(n)) => Some(n),
        None => {
            aresky_atmosphere::spectral::has_spectral_form(params).then_some(DEFAULT_WAVELENGTHS)
        }
    }
}

/// Parses a whole number ≥ 0 for an option that takes hyphen values (so
/// `--width -5` is answered with the range, not clap's "unexpected
/// argument '-5'").
pub fn whole_number<T: std::str::FromStr>(s: &str) -> std::result::Result<T, String> {
    if s.trim_start().starts_with('-') {
        return Err(format!("{s} is negative; expected a whole number ≥ 0"));
    }
    s.trim()
        .parse()
        .map_err(|_| format!("`{s}`: expected a whole number ≥ 0"))
}

#[derive(Args, Debug, Clone)]
pub struct AtmosphereArgs {
    /// A preset (earth, earth-rgb, mars, mars-clear, mars-dusty,
    /// mars-dust-storm, mars-collienne) or an atmosphere TOML file.
    #[arg(long)]
    pub atmosphere: String,
    /// Number of scattering orders, or `auto`: add orders until the
    /// estimated remainder is below 0.1 % of the table's sum, then add it
    /// as a geometric tail (dusty Mars needs eight or more).
    #[arg(long, default_value = "4", allow_hyphen_values = true)]
    pub orders: String,
    /// Table sizes: `default`, `small`, or R,MU,MUS,NU for the scattering
    /// table (2D tables keep their default sizes).
    #[arg(long, default_value = "default", allow_hyphen_values = true)]
    pub resolution: String,
    /// Recompute even if the cache has the tables.
    #[arg(long)]
    pub no_cache: bool,
    /// N wavelengths (360–830 nm) in CIE colour, linear sRGB out
    /// (Bruneton's precomputed luminance), or `rgb`: the atmosphere's own
    /// three as R, G, B. Default: 15 for earth and the Mars presets, rgb otherwise.
    #[arg(long, allow_hyphen_values = true)]
    pub wavelengths: Option<Wavelengths>,
    /// Start the tables at this altitude above the atmosphere's bottom
    /// (the datum), m: a site's real altitude. The density profiles keep
    /// their absolute altitudes, so the air column above the new ground is
    /// the one above that altitude (Gale's floor, −4500 m, has 1.5× the
    /// datum's). Positions stay in the planet frame.
    #[arg(long, allow_negative_numbers = true)]
    pub ground_elevation_m: Option<f64>,
    /// Where tables missing from the cache are computed: `auto` (a GPU
    /// that is not a CPU driver if there is one, else the CPU), `cpu`, or
    /// `gpu` (any Vulkan adapter, a CPU driver too). GPU tables agree with
    /// the CPU's to 0.5 % and are cached alike.
    #[arg(long, value_enum, default_value = "auto")]
    pub precompute_device: PrecomputeDevice,
}

/// Where tables are precomputed (`--precompute-device`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PrecomputeDevice {
    Auto,
    Cpu,
    Gpu,
}

/// The tables of `groups` on the GPU for `--precompute-device` (each
/// group's order chain on the GPU backend, read back), or None where the
/// CPU should compute them: `auto` without a GPU, or with only a CPU
/// driver (slower than the CPU's own kernels).
fn gpu_tables(
    device: PrecomputeDevice,
    groups: &[AtmosphereParameters],
    settings: &PrecomputeSettings,
) -> Result<Option<Vec<TableSet>>> {
    use aresky_gpu::{GpuContext, GpuPrecomputer};
    if device == PrecomputeDevice::Cpu {
        return Ok(None);
    }
    let ctx = match GpuContext::new() {
        Ok(ctx) => ctx,
        Err(_) if device == PrecomputeDevice::Auto => return Ok(None),
        Err(e) => bail!("--precompute-device gpu: {e}"),
    };
    if device == PrecomputeDevice::Auto && ctx.is_cpu_driver() {
        return Ok(None);
    }
    eprintln!("aresky: precomputing on the GPU: {}", ctx.describe());
    let gpu = GpuPrecomputer::new(&ctx.device, &ctx.queue);
    let sets = groups
        .iter()
        .map(|p| {
            gpu.precompute(p, settings)?
                .read_tables(&ctx.device, &ctx.queue)
        })
        .collect::<aresky_gpu::Result<Vec<_>>>()
        .context("GPU precomputation")?;
    Ok(Some(sets))
}

fn parse_resolution(s: &str) -> Result<TableResolution> {
    match s {
        "default" => Ok(TableResolution::default()),
        "small" => Ok(TableResolution::small()),
        _ => {
            let v: Vec<usize> = s
                .split(',')
                .map(whole_number::<usize>)
                .collect::<std::result::Result<_, _>>()
                .map_err(|e| {
                    anyhow::anyhow!(
                        "--resolution `{s}`: expected default, small or R,MU,MUS,NU: {e}"
                    )
                })?;
            if v.len() != 4 {
                bail!(
                    "--resolution `{s}`: expected 4 sizes R,MU,MUS,NU, got {}",
                    v.len()
                );
            }
            Ok(TableResolution {
                scattering_r: v[0],
                scattering_mu: v[1],
                scattering_mu_s: v[2],
                scattering_nu: v[3],
                ..TableResolution::default()
            })
        }
    }
}

impl AtmosphereArgs {
    pub fn params(&self) -> Result<AtmosphereParameters> {
        Ok(preset_or_file(&self.atmosphere)?)
    }

    /// The atmosphere file read (`--atmosphere` when it is not a preset).
    pub fn input_file(&self) -> Option<(&'static str, &std::path::Path)> {
        let presets = aresky_atmosphere::params::presets::PRESET_NAMES;
        (!presets.contains(&self.atmosphere.as_str()))
            .then(|| ("--atmosphere", std::path::Path::new(&self.atmosphere)))
    }

    pub fn settings(&self) -> Result<PrecomputeSettings> {
        let base = if self.orders == "auto" {
            PrecomputeSettings::converged_orders()
        } else {
            let n = self.orders.parse::<usize>().with_context(|| {
                format!("--orders `{}`: expected a number or `auto`", self.orders)
            })?;
            PrecomputeSettings::with_orders(n)
        };
        let s = PrecomputeSettings {
            resolution: parse_resolution(&self.resolution)?,
            ..base
        };
        s.validate()?;
        Ok(s)
    }

    /// The model of `params`: its tables, or with `--wavelengths N` the
    /// precomputed-luminance model of its spectral form (each group's
    /// tables from the cache or computed).
    pub fn model(&self, params: AtmosphereParameters) -> Result<AtmosphereModel> {
        let datum = params.bottom_radius_m;
        match self.spectral_model(&params)? {
            Some(m) => Ok(luminance_model(&m).with_datum_radius(datum)),
            None => {
                let params = self.at_ground(&params)?;
                let tables = self.tables(&params, &self.settings()?)?;
                Ok(AtmosphereModel::new(params, tables).with_datum_radius(datum))
            }
        }
    }

    /// `params` over `--ground-elevation-m`, if given.
    pub fn at_ground(&self, params: &AtmosphereParameters) -> Result<AtmosphereParameters> {
        match self.ground_elevation_m {
            None => Ok(params.clone()),
            Some(h) => params
                .with_ground_elevation(h)
                .with_context(|| format!("--ground-elevation-m {h}")),
        }
    }

    /// The wavelength count for `params` ([`wavelengths_for`]).
    pub fn wavelengths_for(&self, params: &AtmosphereParameters) -> Option<usize> {
        wavelengths_for(self.wavelengths, params)
    }

    /// With `--wavelengths N`, the spectral form of `params` with its
    /// groups' tables (from the cache or computed); None without it.
    pub fn spectral_model(&self, params: &AtmosphereParameters) -> Result<Option<SpectralModel>> {
        let settings = self.settings()?;
        let Some(n) = self.wavelengths_for(params) else {
            return Ok(None);
        };
        let mut atm = SpectralAtmosphere::of(params, visible_wavelengths_nm(n))
            .with_context(|| format!("--wavelengths {n}"))?;
        if let Some(h) = self.ground_elevation_m {
            atm = atm
                .with_ground_elevation(h)
                .with_context(|| format!("--ground-elevation-m {h}"))?;
        }
        let groups = self
            .group_tables(&atm.groups, &settings)?
            .into_iter()
            .zip(&atm.groups)
            .map(|(t, p)| AtmosphereModel::new(p.clone(), t))
            .collect();
        Ok(Some(SpectralModel::from_groups(atm, groups)))
    }

    /// The tables, from the cache or computed, with a progress bar on a terminal.
    pub fn tables(
        &self,
        params: &AtmosphereParameters,
        settings: &PrecomputeSettings,
    ) -> Result<TableSet> {
        let mut sets = self.group_tables(std::slice::from_ref(params), settings)?;
        Ok(sets.pop().expect("one group"))
    }

    /// The tables of wavelength groups of one atmosphere, from the cache or
    /// computed together, with a progress bar on a terminal.
    pub fn group_tables(
        &self,
        groups: &[AtmosphereParameters],
        settings: &PrecomputeSettings,
    ) -> Result<Vec<TableSet>> {
        let bar = ProgressBar::new(Stage::total_steps(settings.scattering_orders) as u64);
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} precompute [{bar:30}] {pos}/{len} {msg} ({elapsed})",
            )
            .expect("valid template")
            .progress_chars("=> "),
        );
        let progress = |s: Stage| {
            if s == Stage::Done {
                bar.finish_and_clear();
            } else {
                bar.set_position(s.step() as u64);
                bar.set_message(format!("{s:?}"));
            }
        };
        let sets = load_or_compute_groups_with(
            &cache_dir(),
            groups,
            settings,
            !self.no_cache,
            |missing| -> Result<Vec<TableSet>> {
                match gpu_tables(self.precompute_device, missing, settings)? {
                    Some(sets) => Ok(sets),
                    None => Ok(precompute_groups(missing, settings, &progress)?),
                }
            },
        )?;
        bar.finish_and_clear();
        let computed: Vec<(&TableSet, &String)> = sets
            .iter()
            .filter_map(|(t, o)| match o {
                CacheOutcome::Computed { reason } => Some((t, reason)),
                CacheOutcome::Loaded => None,
            })
            .collect();
        if let Some((tables, reason)) = computed.first() {
            let c = &tables.order_contributions;
            let what = match groups.len() {
                1 => String::new(),
                n => format!(", {} of {n} wavelength groups", computed.len()),
            };
            // The GPU measures the orders' shares only when it tests
            // convergence (`auto`); with fixed orders it has none to say.
            let orders = match c.last() {
                Some(last) => format!(
                    "{} orders, the last added {:.3} %, extrapolated tail {:.3} %",
                    c.len(),
                    100.0 * last,
                    100.0 * tables.extrapolated_tail
                ),
                None => format!(
                    "{} orders (their shares are not measured on the GPU with fixed orders)",
                    settings.scattering_orders
                ),
            };
            eprintln!(
                "aresky: computed tables for `{}` ({reason}{what}); {orders}",
                groups[0].name,
            );
        }
        Ok(sets.into_iter().map(|(t, _)| t).collect())
    }
}
