//! Options shared by the subcommands: the atmosphere, orders, table sizes,
//! the cache, and the progress bar.

use anyhow::{bail, Context, Result};
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::{PrecomputeSettings, Stage};
use aresky_atmosphere::spectral::visible_wavelengths_nm;
use aresky_atmosphere::tables::TableResolution;
use aresky_frame::tonemap::Quantise;
use aresky_model::{AtmosphereRecipe, Built, CacheMode, Field, Source};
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

pub use aresky_model::recipe::MAX_WAVELENGTHS;
pub use aresky_model::{Device, Wavelengths};

/// The wavelength count for `params` of `--wavelengths` (None: the
/// atmosphere's own three; [`Wavelengths::count_for`]).
pub fn wavelengths_for(asked: Option<Wavelengths>, params: &AtmosphereParameters) -> Option<usize> {
    asked.unwrap_or_default().count_for(params)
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

/// How the tables are made, for every command that has them: the part of
/// a recipe that a scene does not say.
#[derive(Args, Debug, Clone)]
pub struct TableArgs {
    /// Table sizes: `default`, `small`, or R,MU,MUS,NU for the scattering
    /// table (2D tables keep their default sizes).
    #[arg(long, default_value = "default", allow_hyphen_values = true)]
    pub resolution: String,
    /// Recompute the tables even if the cache has them (and store them).
    #[arg(long)]
    pub no_cache: bool,
    /// N wavelengths (360–830 nm) in CIE colour, linear sRGB out
    /// (Bruneton's precomputed luminance), or `rgb`: the atmosphere's own
    /// three as R, G, B. Default: 15 for earth and the Mars presets, rgb otherwise.
    #[arg(long, allow_hyphen_values = true)]
    pub wavelengths: Option<Wavelengths>,
    /// Where tables missing from the cache are computed: `auto` (a GPU
    /// that is not a CPU driver if there is one, else the CPU), `cpu`, or
    /// `gpu` (any Vulkan adapter, a CPU driver too). GPU tables agree with
    /// the CPU's to 0.5 % and are cached alike.
    #[arg(long, value_enum, default_value = "auto")]
    pub precompute_device: Device,
}

impl TableArgs {
    /// The recipe of `source` with these tables and `orders`' orders.
    pub fn recipe(&self, source: Source, orders: PrecomputeSettings) -> Result<AtmosphereRecipe> {
        let settings = PrecomputeSettings {
            resolution: parse_resolution(&self.resolution)?,
            ..orders
        };
        settings.validate()?;
        Ok(AtmosphereRecipe {
            wavelengths: self.wavelengths.unwrap_or_default(),
            settings,
            device: self.precompute_device,
            cache: match self.no_cache {
                true => CacheMode::Refresh,
                false => CacheMode::Use,
            },
            ..AtmosphereRecipe::new(source)
        })
    }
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
    /// Start the tables at this altitude above the atmosphere's bottom
    /// (the datum), m: a site's real altitude. The density profiles keep
    /// their absolute altitudes, so the air column above the new ground is
    /// the one above that altitude (Gale's floor, −4500 m, has 1.5× the
    /// datum's). Positions stay in the planet frame.
    #[arg(long, allow_negative_numbers = true)]
    pub ground_elevation_m: Option<f64>,
    #[command(flatten)]
    pub tables: TableArgs,
}

/// `--orders`: a count or `auto`.
pub fn parse_orders(orders: &str) -> Result<PrecomputeSettings> {
    if orders == "auto" {
        return Ok(PrecomputeSettings::converged_orders());
    }
    let n = orders
        .parse::<usize>()
        .with_context(|| format!("--orders `{orders}`: expected a number or `auto`"))?;
    Ok(PrecomputeSettings::with_orders(n))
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
    /// The recipe the flags describe.
    pub fn recipe(&self) -> Result<AtmosphereRecipe> {
        let source = Source::Named(self.atmosphere.clone());
        let recipe = self.tables.recipe(source, parse_orders(&self.orders)?)?;
        Ok(AtmosphereRecipe {
            ground_elevation_m: self.ground_elevation_m,
            ..recipe
        })
    }

    /// The atmosphere's parameters as its preset or file gives them.
    pub fn params(&self) -> Result<AtmosphereParameters> {
        Ok(aresky_atmosphere::params::presets::preset_or_file(
            &self.atmosphere,
        )?)
    }

    /// The atmosphere file read (`--atmosphere` when it is not a preset).
    pub fn input_file(&self) -> Option<(&'static str, &std::path::Path)> {
        Source::Named(self.atmosphere.clone())
            .input_file()
            .map(|_| ("--atmosphere", std::path::Path::new(&self.atmosphere)))
    }

    /// The wavelength count for `params` ([`wavelengths_for`]).
    pub fn wavelengths_for(&self, params: &AtmosphereParameters) -> Option<usize> {
        wavelengths_for(self.tables.wavelengths, params)
    }

    /// The recipe built ([`build`]), its errors in the flags' names.
    pub fn build(&self) -> Result<Built> {
        self.build_from(self.params()?)
    }

    /// [`Self::build`] from the atmosphere's parameters as [`Self::params`]
    /// gave them (loaded once: a Mie-dust preset runs Mie theory).
    pub fn build_from(&self, params: AtmosphereParameters) -> Result<Built> {
        build(&self.recipe()?, params).map_err(|e| match e.downcast::<aresky_model::Error>() {
            Ok(aresky_model::Error::Field {
                field,
                value,
                reason,
            }) => {
                let flag = match field {
                    Field::GroundElevation => "--ground-elevation-m",
                    Field::Wavelengths => "--wavelengths",
                    Field::DustOpticalDepth => "dust_optical_depth",
                };
                anyhow::anyhow!("{flag} {value}: {reason}")
            }
            Ok(e) => e.into(),
            Err(e) => e,
        })
    }
}

/// Builds `recipe` (`aresky_model`) from its source's parameters
/// (`Source::parameters`, loaded by the caller), with a progress bar on a
/// terminal, and says on stderr what was computed rather than loaded.
pub fn build(recipe: &AtmosphereRecipe, source_params: AtmosphereParameters) -> Result<Built> {
    let resolved = recipe.resolve_from(source_params)?;
    let bar = ProgressBar::new(Stage::total_steps(recipe.settings.scattering_orders) as u64);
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
    let built = recipe.build_resolved(resolved, &progress);
    bar.finish_and_clear();
    let built = built?;
    if let Some(c) = &built.computed {
        eprintln!("aresky: {c}");
    }
    Ok(built)
}
