//! The precomputed tables, their resolutions, the mapping between texture
//! coordinates and ray geometry ([`parameterization`]), and lookups with
//! interpolation ([`lookup`]).

pub mod grid;
pub mod lookup;
pub mod parameterization;

pub use grid::{Bilinear, Table2D, Table4D, Table4DChannels};

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Table sizes. Defaults are Bruneton 2017's — irradiance 64 (μs) × 16 (r),
/// scattering 32 (r) × 128 (μ) × 32 (μs) — except transmittance, 512 (μ) × 128 (r)
/// instead of 256 × 64 (near the horizon at low altitude the 1.2 km aerosol
/// layer needs it for 0.1 %; 0.39 % at 256 × 64; still under 1 MB), and the
/// scattering table's 10 sun azimuths instead of 8 (see `Default`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct TableResolution {
    pub transmittance_mu: usize,
    pub transmittance_r: usize,
    pub irradiance_mu_s: usize,
    pub irradiance_r: usize,
    pub scattering_r: usize,
    pub scattering_mu: usize,
    pub scattering_mu_s: usize,
    pub scattering_nu: usize,
}

impl Default for TableResolution {
    fn default() -> Self {
        TableResolution {
            transmittance_mu: 512,
            transmittance_r: 128,
            irradiance_mu_s: 64,
            irradiance_r: 16,
            // 24 radii × 14 sun azimuths, not 32 × 10 (+5 % memory): with
            // the tables read geometrically in ν under a low sun, the
            // azimuth axis decides twilight and low-sun horizon views
            // (docs/validation/resolution-study.md: Earth's twilight
            // maximum 62 → 52 %, the paper's Mars 17.8 → 14.8 %, no day band
            // worse), while 24 radii keep single scattering at 500 m–1 km
            // within 1 % of a direct integral (16 or 20 radii: 2.0–2.3 %).
            // 38 sun zenith angles (not 32): a quarter of the μs map is
            // uniform in the angle (`parameterization::MU_S_ANGLE_WEIGHT`),
            // and 38 keep the horizon band's texels (+25 % memory in all
            // against 32 × 128 × 32 × 10).
            scattering_r: 24,
            scattering_mu: 128,
            scattering_mu_s: 38,
            scattering_nu: 14,
        }
    }
}

/// Largest scattering table accepted, in texels (16 Mi texels: 192 MiB per
/// f32 RGB table; precomputation holds about six such tables).
pub const MAX_SCATTERING_TEXELS: usize = 1 << 24;

/// The largest scattering table per axis (r, μ, μs, ν): 10.7×, 8×, 13.5×
/// and 9.1× the default sizes.
pub const MAX_SCATTERING_AXES: [usize; 4] = [256, 1024, 512, 128];
/// Largest 2D table accepted, in texels.
pub const MAX_2D_TEXELS: usize = 1 << 22;

impl TableResolution {
    /// Reduced sizes for fast tests and previews (about 1/16 of the texels).
    pub fn small() -> Self {
        TableResolution {
            transmittance_mu: 128,
            transmittance_r: 32,
            irradiance_mu_s: 32,
            irradiance_r: 8,
            scattering_r: 16,
            scattering_mu: 64,
            scattering_mu_s: 16,
            scattering_nu: 8,
        }
    }

    /// Texels of a scattering table (saturating at `usize::MAX`: sizes
    /// are validated before anything is allocated).
    pub fn scattering_texels(&self) -> usize {
        self.checked_scattering_texels().unwrap_or(usize::MAX)
    }

    fn checked_scattering_texels(&self) -> Option<usize> {
        self.scattering_r
            .checked_mul(self.scattering_mu)?
            .checked_mul(self.scattering_mu_s)?
            .checked_mul(self.scattering_nu)
    }

    /// Bytes the CPU precomputation holds at its peak: about eight f32 RGB
    /// scattering tables (sums, single Rayleigh and Mie, the δ-M chain's,
    /// density and the order in flight) and the 2D tables.
    pub fn precompute_bytes(&self) -> Option<u64> {
        let t4 = self.checked_scattering_texels()? as u64;
        let t2 = (self.transmittance_mu as u64).checked_mul(self.transmittance_r as u64)?
            + (self.irradiance_mu_s as u64).checked_mul(self.irradiance_r as u64)?;
        t4.checked_mul(8 * 12)?.checked_add(t2.checked_mul(4 * 12)?)
    }

    /// Rejects zero, degenerate and absurd sizes, naming the dimension.
    pub fn validate(&self) -> Result<()> {
        // Each axis is bounded, not only the product: the work per texel
        // of a long axis is not the same (65536 radii and 32 texels in
        // all once ran for minutes).
        let dims = [
            ("transmittance_mu", self.transmittance_mu, 8192),
            ("transmittance_r", self.transmittance_r, 4096),
            ("irradiance_mu_s", self.irradiance_mu_s, 4096),
            ("irradiance_r", self.irradiance_r, 4096),
            ("scattering_r", self.scattering_r, MAX_SCATTERING_AXES[0]),
            ("scattering_mu", self.scattering_mu, MAX_SCATTERING_AXES[1]),
            (
                "scattering_mu_s",
                self.scattering_mu_s,
                MAX_SCATTERING_AXES[2],
            ),
            ("scattering_nu", self.scattering_nu, MAX_SCATTERING_AXES[3]),
        ];
        for (name, n, max) in dims {
            if n < 2 {
                return Err(Error::invalid(
                    format!("resolution.{name}"),
                    format!("must be at least 2, got {n}"),
                ));
            }
            if n > max {
                return Err(Error::invalid(
                    format!("resolution.{name}"),
                    format!("{n} is too large (at most {max})"),
                ));
            }
        }
        if self.scattering_mu < 4 || !self.scattering_mu.is_multiple_of(2) {
            return Err(Error::invalid(
                "resolution.scattering_mu",
                format!(
                    "must be even and at least 4 (half for rays that meet the ground), got {}",
                    self.scattering_mu
                ),
            ));
        }
        let Some(texels) = self.checked_scattering_texels() else {
            return Err(Error::invalid(
                "resolution.scattering",
                format!(
                    "{}×{}×{}×{} texels overflows (the limit is {MAX_SCATTERING_TEXELS} texels)",
                    self.scattering_r, self.scattering_mu, self.scattering_mu_s, self.scattering_nu
                ),
            ));
        };
        if texels > MAX_SCATTERING_TEXELS {
            return Err(Error::invalid(
                "resolution.scattering",
                format!(
                    "{texels} texels ({} MiB per table) exceeds the limit of {MAX_SCATTERING_TEXELS} texels",
                    (texels * 12) >> 20
                ),
            ));
        }
        for (name, n) in [
            (
                "transmittance",
                self.transmittance_mu * self.transmittance_r,
            ),
            ("irradiance", self.irradiance_mu_s * self.irradiance_r),
        ] {
            if n > MAX_2D_TEXELS {
                return Err(Error::invalid(
                    format!("resolution.{name}"),
                    format!("{n} texels exceeds the limit of {MAX_2D_TEXELS}"),
                ));
            }
        }
        Ok(())
    }
}

impl TableSet {
    /// Fails, naming the table, if any texel is NaN or infinite (f32
    /// overflow from extreme coefficients, densities or irradiance): such
    /// tables are never stored or used.
    pub fn check_finite(&self) -> Result<()> {
        let m = self.multiple_scattering.as_ref();
        let two = self.mie_quotient.as_ref();
        let tables: [(&str, &[f32]); 7] = [
            ("optical_depth", &self.optical_depth.data),
            ("irradiance", &self.irradiance.data),
            ("scattering", &self.scattering.data),
            ("single_mie_scattering", &self.single_mie_scattering.data),
            ("multiple_scattering", m.map_or(&[], |m| &m.rayleigh.data)),
            ("multiple_mie_scattering", m.map_or(&[], |m| &m.mie.data)),
            ("mie_quotient", two.map_or(&[], |t| &t.quotient.data)),
        ];
        for (name, data) in tables {
            if let Some(i) = data.iter().position(|v| !v.is_finite()) {
                return Err(Error::invalid(
                    format!("tables.{name}"),
                    format!(
                        "texel value {} at index {i}: the atmosphere's coefficients × densities, or its solar irradiance, overflow 32-bit floats",
                        data[i]
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// The Mie part of orders ≥ 2, kept apart by the order chain: the radiance
/// that each order's density's Mie part gives, divided by K(ν) = p ⊛ p of
/// the chain's aerosol phase (`precompute::phase_convolution`) at each
/// texel's ν and summed over the orders computed (the tail's stays in
/// `scattering`), on the scattering grid (W m⁻² sr⁻¹ nm⁻¹ · sr). That
/// radiance follows the aerosol phase's peaks and backscatter more
/// narrowly than the ν texels are spaced; the quotient much less, so read
/// × K at a ray's own ν it needs no texels across them (order 2 alone,
/// the resolution study's ninth round: +15 / −11 % between texels as a
/// radiance ÷ p_R, −0.1…+0.5 % as this quotient). The whole radiance is
/// also in `TableSet::scattering` (÷ p_R, the classic lookups); the
/// multiple-scattering pair leaves this part out of its Rayleigh table and
/// reads it here.
#[derive(Debug, Clone, PartialEq)]
pub struct MieQuotient {
    /// Σ_n L_n,M ÷ K per channel.
    pub quotient: Table4D,
    /// K(ν), sr⁻¹ per channel.
    pub shape: crate::precompute::phase_convolution::PhaseConvolution,
}

/// The light scattered more than once, in the form of the two classic
/// tables: every order ≥ 2 and the δ-M beam's excess single scattering.
#[derive(Debug, Clone, PartialEq)]
pub struct MultipleScattering {
    /// `scattering` less the exact single Rayleigh scattering (÷ p_R).
    pub rayleigh: Table4D,
    /// `single_mie_scattering` less the exact single Mie scattering
    /// (without phase: the δ-M beam's excess; 0 without δ-M).
    pub mie: Table4D,
}

/// The complete table set of one atmosphere, in f32 RGB (channel order of the
/// atmosphere's wavelengths).
#[derive(Debug, Clone, PartialEq)]
pub struct TableSet {
    pub resolution: TableResolution,
    /// Optical depth τ to the top boundary, indexed [r][μ] (dimensionless;
    /// transmittance is exp(−τ)).
    pub optical_depth: Table2D,
    /// Indirect (sky) irradiance on a horizontal surface, [r][μs], W m⁻² nm⁻¹.
    pub irradiance: Table2D,
    /// Single Rayleigh scattering plus all higher orders divided by the
    /// Rayleigh phase function, [r][μ][μs][ν], W m⁻² sr⁻¹ nm⁻¹ · sr.
    pub scattering: Table4D,
    /// Single Mie scattering without its phase function, per channel.
    pub single_mie_scattering: Table4D,
    /// The light scattered more than once (`precompute::multiple`). Where
    /// present, evaluation integrates single scattering along each ray
    /// (`evaluate::single`) and reads these tables instead of the two
    /// above; None: the classic lookups (the GPU's pass, table files
    /// without them).
    pub multiple_scattering: Option<MultipleScattering>,
    /// The Mie part of orders ≥ 2 ÷ its shape (None with one order).
    pub mie_quotient: Option<MieQuotient>,
    /// For each order computed (1, 2, …), the fraction of the radiance
    /// accumulated up to it that it added (summed over the table; 1 for
    /// order 1). Its length is the number of orders in the tables.
    pub order_contributions: Vec<f64>,
    /// Fraction of the accumulated radiance added at the end as the
    /// geometric tail of the orders not computed (0 if none).
    pub extrapolated_tail: f64,
}
