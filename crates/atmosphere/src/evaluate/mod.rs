//! Evaluation from the tables (Bruneton 2017's public functions): sky
//! radiance along a ray and to a point, sun and sky irradiance, transmittance
//! between points, solar radiance. Positions are in metres with the planet
//! centre at the origin; directions need not be normalised.

pub mod query;
pub mod single;
pub mod sky;

pub use sky::SkySample;

use crate::params::AtmosphereParameters;
use crate::precompute::path::ExtinctionEnvelope;
use crate::precompute::quadrature::RayQuadrature;
use crate::tables::parameterization::{IrradianceGrid, ScatteringGrid, TransmittanceGrid};
use crate::tables::TableSet;

/// Floor added before taking logarithms of radiance tables, W m⁻² sr⁻¹ nm⁻¹
/// (far below anything visible; keeps ln finite in the planet's shadow).
pub const LOG_FLOOR: f64 = 1e-30;

/// An atmosphere with its tables, ready to answer queries.
///
/// The 4D tables are interpolated geometrically in μs and ν under a low
/// sun (see [`crate::tables::Table4D::sample_in_mu_s_nu`]): no banding in
/// twilight skies, where radiance falls by about e per μs texel, and no
/// overshoot where it falls steeply with the sun's azimuth.
#[derive(Debug, Clone)]
pub struct AtmosphereModel {
    pub params: AtmosphereParameters,
    pub tables: TableSet,
    /// The planet's datum radius, m, that terrain heights are measured
    /// from: the atmosphere's bottom unless the tables start at a site's
    /// altitude (`AtmosphereParameters::with_ground_elevation`).
    pub datum_radius_m: f64,
    tgrid: TransmittanceGrid,
    sgrid: ScatteringGrid,
    igrid: IrradianceGrid,
    /// Nodes of the single-scattering integral ([`single`]), the
    /// precomputation's own rule and ladder.
    quad: RayQuadrature,
    envelope: ExtinctionEnvelope,
}

impl AtmosphereModel {
    /// The grids the tables are read on (shared with the GPU's twins).
    pub fn transmittance_grid(&self) -> &TransmittanceGrid {
        &self.tgrid
    }

    pub fn scattering_grid(&self) -> &ScatteringGrid {
        &self.sgrid
    }

    pub fn irradiance_grid(&self) -> &IrradianceGrid {
        &self.igrid
    }

    pub fn new(params: AtmosphereParameters, tables: TableSet) -> Self {
        let sgrid = crate::precompute::scattering_grid(&params, &tables.resolution);
        let shell = params.shell();
        AtmosphereModel {
            tgrid: TransmittanceGrid { shell },
            igrid: IrradianceGrid { shell },
            sgrid,
            quad: RayQuadrature::new(
                &params,
                crate::precompute::PrecomputeSettings::default().scattering_gauss_order,
            ),
            envelope: ExtinctionEnvelope::of(&[&params]),
            datum_radius_m: params.bottom_radius_m,
            params,
            tables,
        }
    }

    /// The model with `datum_radius_m` (m) as the planet's datum.
    pub fn with_datum_radius(mut self, datum_radius_m: f64) -> Self {
        self.datum_radius_m = datum_radius_m;
        self
    }
}
