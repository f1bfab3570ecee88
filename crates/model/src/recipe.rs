//! The recipe: what a model is made of, and its parameters resolved.

use crate::{Error, Result};
use aresky_atmosphere::params::file::validate_parameters;
use aresky_atmosphere::params::presets::{preset_or_file, PRESET_NAMES};
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::PrecomputeSettings;
use aresky_atmosphere::spectral::{
    has_spectral_form, visible_wavelengths_nm, SpectralAtmosphere, SPECTRAL_WAVELENGTHS,
};
use std::path::{Path, PathBuf};

/// Where the atmosphere's parameters come from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// A preset's name, or else an atmosphere TOML file's path.
    Named(String),
    /// Parameters made in code (a binding's, a study's).
    Parameters(Box<AtmosphereParameters>),
}

impl Source {
    /// The parameters as the preset, the file or the caller gives them.
    pub fn parameters(&self) -> Result<AtmosphereParameters> {
        match self {
            Source::Named(name) => Ok(preset_or_file(name)?),
            Source::Parameters(p) => Ok((**p).clone()),
        }
    }

    /// The file this source reads, if it is one (outputs must spare it).
    pub fn input_file(&self) -> Option<&Path> {
        match self {
            Source::Named(name) if !PRESET_NAMES.contains(&name.as_str()) => Some(Path::new(name)),
            _ => None,
        }
    }
}

/// The most wavelengths a spectral recipe takes (each three cost one
/// table set): a [`aresky_atmosphere::spectral::WavelengthSet`]'s most.
pub const MAX_WAVELENGTHS: usize = aresky_atmosphere::spectral::spectrum::MAX_WAVELENGTHS;

/// At which wavelengths the tables are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Wavelengths {
    /// [`SPECTRAL_WAVELENGTHS`] for the atmospheres with a spectral form
    /// (earth and the Mars presets), their own three for the others.
    #[default]
    Default,
    /// The atmosphere's own three, as R, G, B.
    Own,
    /// N wavelengths from 360 to 830 nm, folded into CIE colour (linear
    /// sRGB; Bruneton's precomputed luminance).
    Spectral(usize),
}

impl Wavelengths {
    /// The spectral wavelength count for `params` (None: its own three).
    pub fn count_for(self, params: &AtmosphereParameters) -> Option<usize> {
        match self {
            Wavelengths::Own => None,
            Wavelengths::Spectral(n) => Some(n),
            Wavelengths::Default => has_spectral_form(params).then_some(SPECTRAL_WAVELENGTHS),
        }
    }
}

/// `rgb` (the atmosphere's own three) or a count from 3 to
/// [`MAX_WAVELENGTHS`].
impl std::str::FromStr for Wavelengths {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        if s.eq_ignore_ascii_case("rgb") {
            return Ok(Wavelengths::Own);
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
            Wavelengths::Default => write!(f, "default"),
            Wavelengths::Own => write!(f, "rgb"),
            Wavelengths::Spectral(n) => write!(f, "{n}"),
        }
    }
}

/// Where work runs, for the precomputation and the rendering alike.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
pub enum Device {
    /// A GPU adapter if there is one that is not a CPU driver (lavapipe is
    /// slower than the CPU's own code), else the CPU.
    #[default]
    Auto,
    /// Any Vulkan adapter, a CPU driver too; an error without one.
    Gpu,
    Cpu,
}

/// How the table cache is used.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CacheMode {
    /// Load what it has, store what is computed.
    #[default]
    Use,
    /// Compute everything and store it (replacing the entries).
    Refresh,
    /// Compute everything, store nothing (studies, many dust loads).
    Off,
}

/// The recipe's inputs, as errors name them (a recipe's mapping from flags
/// or keyword arguments can rename them).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    DustOpticalDepth,
    GroundElevation,
    Wavelengths,
}

impl std::fmt::Display for Field {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Field::DustOpticalDepth => "dust_optical_depth",
            Field::GroundElevation => "ground_elevation_m",
            Field::Wavelengths => "wavelengths",
        })
    }
}

/// Everything a model is made from.
#[derive(Debug, Clone, PartialEq)]
pub struct AtmosphereRecipe {
    pub source: Source,
    /// The dust's optical depth at 880 nm over the datum, replacing the
    /// atmosphere's own (an error for an atmosphere without dust).
    pub dust_optical_depth: Option<f64>,
    /// Where the tables start, m above the datum (a site's ground): the
    /// density profiles keep their absolute altitudes. None: the datum.
    pub ground_elevation_m: Option<f64>,
    pub wavelengths: Wavelengths,
    /// Orders, table sizes and quadratures.
    pub settings: PrecomputeSettings,
    /// Where tables missing from the cache are computed.
    pub device: Device,
    pub cache: CacheMode,
    /// The cache folder; None: `aresky_atmosphere::io::cache::cache_dir`
    /// (`ARESKY_CACHE_DIR`, else the user's cache).
    pub cache_root: Option<PathBuf>,
}

impl AtmosphereRecipe {
    /// `source` with the defaults: its own dust, at the datum, the default
    /// wavelengths, 4 orders and the default tables, any device, the cache.
    pub fn new(source: Source) -> Self {
        AtmosphereRecipe {
            source,
            dust_optical_depth: None,
            ground_elevation_m: None,
            wavelengths: Wavelengths::Default,
            settings: PrecomputeSettings::default(),
            device: Device::Auto,
            cache: CacheMode::Use,
            cache_root: None,
        }
    }

    /// A preset's or a file's recipe ([`Source::Named`]).
    pub fn named(name: &str) -> Self {
        Self::new(Source::Named(name.to_string()))
    }

    /// The source's parameters with the recipe's dust optical depth (the
    /// atmosphere at the datum, before the ground elevation).
    pub fn parameters(&self) -> Result<AtmosphereParameters> {
        self.parameters_from(self.source.parameters()?)
    }

    /// [`Self::parameters`] from the source's parameters already loaded
    /// (`Source::parameters`: a file read, a preset's Mie run).
    fn parameters_from(&self, params: AtmosphereParameters) -> Result<AtmosphereParameters> {
        let Some(tau) = self.dust_optical_depth else {
            return Ok(params);
        };
        let field = |reason: String| Error::Field {
            field: Field::DustOpticalDepth,
            value: format!("{tau}"),
            reason,
        };
        if params.dust.is_none() {
            return Err(field(format!("atmosphere `{}` has no [dust]", params.name)));
        }
        let params = params.with_dust_optical_depth(tau);
        validate_parameters(&params).map_err(|e| field(e.to_string()))?;
        Ok(params)
    }

    /// The parameters and what the tables are computed for; every input
    /// checked, nothing computed.
    pub fn resolve(&self) -> Result<Resolved> {
        self.resolve_from(self.source.parameters()?)
    }

    /// [`Self::resolve`] from the source's parameters, which the caller has
    /// loaded already (`Source::parameters`; loading a Mie-dust preset runs
    /// Mie theory, 0.16 s for `mars` on 2 cores).
    pub fn resolve_from(&self, source_params: AtmosphereParameters) -> Result<Resolved> {
        self.settings.validate()?;
        let params = self.parameters_from(source_params)?;
        let ground = |reason: String| Error::Field {
            field: Field::GroundElevation,
            value: format!("{}", self.ground_elevation_m.unwrap_or(0.0)),
            reason,
        };
        let form =
            match self.wavelengths.count_for(&params) {
                Some(n) => {
                    let mut atm = SpectralAtmosphere::of(&params, visible_wavelengths_nm(n))
                        .map_err(|e| Error::Field {
                            field: Field::Wavelengths,
                            value: n.to_string(),
                            reason: e.to_string(),
                        })?;
                    if let Some(h) = self.ground_elevation_m {
                        atm = atm
                            .with_ground_elevation(h)
                            .map_err(|e| ground(e.to_string()))?;
                    }
                    Form::Spectral(Box::new(atm))
                }
                None => Form::Own(Box::new(match self.ground_elevation_m {
                    Some(h) => params
                        .with_ground_elevation(h)
                        .map_err(|e| ground(e.to_string()))?,
                    None => params.clone(),
                })),
            };
        Ok(Resolved { params, form })
    }
}

/// A recipe's parameters, checked.
#[derive(Debug, Clone)]
pub struct Resolved {
    /// The source's parameters with the recipe's dust optical depth, at the
    /// datum (the ground elevation not applied).
    pub params: AtmosphereParameters,
    pub form: Form,
}

/// What the tables are computed for.
#[derive(Debug, Clone)]
pub enum Form {
    /// The atmosphere's own three wavelengths, over the recipe's ground.
    Own(Box<AtmosphereParameters>),
    /// Its spectral form over the recipe's ground, a table set per group
    /// of three wavelengths.
    Spectral(Box<SpectralAtmosphere>),
}

impl Resolved {
    /// The parameters of each table set, in order.
    pub fn groups(&self) -> &[AtmosphereParameters] {
        match &self.form {
            Form::Own(p) => std::slice::from_ref(p),
            Form::Spectral(atm) => &atm.groups,
        }
    }

    /// The spectral wavelength count (None: the atmosphere's own three).
    pub fn wavelength_count(&self) -> Option<usize> {
        match &self.form {
            Form::Own(_) => None,
            Form::Spectral(atm) => Some(atm.wavelengths_nm.len()),
        }
    }
}
