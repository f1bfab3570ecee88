//! The CPU backend of the order chain (`order_chain`): the rayon kernels of
//! this module's siblings, in f64 with f32 tables.

use super::order_chain::{Ground, OrderBackend, Source};
use super::quadrature::RayQuadrature;
use super::radiance::PreviousOrder;
use super::scattering_density::{GroundIrradiance, PhaseKernels, ScatteringDensity};
use super::single_scattering::SingleScattering;
use super::{
    delta_m_single_correction, for_each_texel_nu, irradiance, multiple_scattering,
    scattering_density, single_scattering, transmittance, PrecomputeSettings, Precomputer,
};
use crate::error::Error;
use crate::params::AtmosphereParameters;
use crate::physics::phase::rayleigh_phase;
use crate::tables::parameterization::{IrradianceGrid, ScatteringGrid};
use crate::tables::{Table2D, Table4D};
use std::sync::Arc;

/// An atmosphere with its optical depth and scattering quadrature.
pub struct CpuMedium {
    pub params: AtmosphereParameters,
    pub optical_depth: Table2D,
    quad: RayQuadrature,
}

pub(super) struct CpuChain<'a> {
    pub cache: &'a Precomputer,
    pub settings: &'a PrecomputeSettings,
    pub grid: ScatteringGrid,
    pub igrid: IrradianceGrid,
}

fn previous<'t>(s: Source<'t, CpuChain<'_>>) -> PreviousOrder<'t> {
    match s {
        Source::Single(s) => PreviousOrder::Single {
            rayleigh: &s.rayleigh,
            mie: &s.mie,
        },
        Source::Multiple(t) => PreviousOrder::Multiple(t),
    }
}

fn total_of(t: &Table4D) -> f64 {
    t.data.iter().map(|&v| v as f64).sum()
}

impl OrderBackend for CpuChain<'_> {
    type Error = Error;
    type Medium = CpuMedium;
    type Single = SingleScattering;
    type Radiance = Table4D;
    type Irradiance = Table2D;
    type Density = ScatteringDensity;
    type Kernels = Arc<PhaseKernels>;
    const CHEAP_TOTALS: bool = true;

    fn medium(&mut self, params: &AtmosphereParameters) -> Result<CpuMedium, Error> {
        let s = self.settings;
        let t_quad = RayQuadrature::new(params, s.transmittance_gauss_order);
        Ok(CpuMedium {
            params: params.clone(),
            optical_depth: transmittance::compute_optical_depth_table(
                params,
                &t_quad,
                &s.resolution,
            ),
            quad: RayQuadrature::new(params, s.scattering_gauss_order),
        })
    }

    fn single_scattering(&mut self, m: &CpuMedium) -> Result<SingleScattering, Error> {
        Ok(single_scattering::compute_single_scattering(
            &m.params,
            &m.quad,
            &self.grid,
            &m.optical_depth,
        ))
    }

    fn phase_kernels(&mut self, chain: &CpuMedium) -> Result<Arc<PhaseKernels>, Error> {
        Ok(self
            .cache
            .kernels(&chain.params, &self.grid, &self.settings.density))
    }

    fn delta_m_single_correction(
        &mut self,
        exact: (&CpuMedium, &SingleScattering),
        chain: (&CpuMedium, &SingleScattering),
    ) -> Result<Table4D, Error> {
        Ok(delta_m_single_correction(
            &exact.0.params,
            &chain.0.params,
            exact.1,
            chain.1,
            &self.grid,
        ))
    }

    fn scattering_density(
        &mut self,
        m: &CpuMedium,
        kernels: &Arc<PhaseKernels>,
        source: Source<'_, Self>,
        ground: Ground<'_, Self>,
    ) -> Result<ScatteringDensity, Error> {
        let ground = match ground {
            Ground::Direct => GroundIrradiance::Direct,
            Ground::Table(t) => GroundIrradiance::Table(t),
        };
        Ok(scattering_density::compute_scattering_density(
            &m.params,
            &self.grid,
            &self.settings.density,
            kernels,
            &m.optical_depth,
            &previous(source),
            &ground,
        ))
    }

    fn indirect_irradiance(
        &mut self,
        m: &CpuMedium,
        source: Source<'_, Self>,
    ) -> Result<Table2D, Error> {
        let s = self.settings;
        Ok(irradiance::compute_indirect_irradiance(
            &m.params,
            &self.grid,
            &self.igrid,
            &previous(source),
            s.resolution.irradiance_mu_s,
            s.resolution.irradiance_r,
            s.irradiance_polar,
            s.irradiance_azimuth,
        ))
    }

    fn multiple_scattering(
        &mut self,
        m: &CpuMedium,
        density: &ScatteringDensity,
    ) -> Result<Table4D, Error> {
        Ok(multiple_scattering::compute_multiple_scattering(
            &m.params, &m.quad, &self.grid, density,
        ))
    }

    fn total(&mut self, t: Source<'_, Self>) -> Result<f64, Error> {
        Ok(match t {
            Source::Single(s) => total_of(&s.rayleigh) + total_of(&s.mie),
            Source::Multiple(t) => total_of(t),
        })
    }

    fn scattering_sum(&mut self, single: &SingleScattering) -> Result<Table4D, Error> {
        Ok(single.rayleigh.clone())
    }

    fn irradiance_sum(&mut self) -> Result<Table2D, Error> {
        let r = &self.settings.resolution;
        Ok(Table2D::new(r.irradiance_mu_s, r.irradiance_r))
    }

    fn accumulate_scattering(
        &mut self,
        sum: &mut Table4D,
        delta: &Table4D,
        scale: f32,
    ) -> Result<(), Error> {
        for_each_texel_nu(&self.grid, |texel, nu| {
            let f = scale / rayleigh_phase(nu) as f32;
            let o = 3 * texel;
            for c in 0..3 {
                sum.data[o + c] += delta.data[o + c] * f;
            }
        });
        Ok(())
    }

    fn accumulate_irradiance(
        &mut self,
        sum: &mut Table2D,
        e: &Table2D,
        scale: f32,
    ) -> Result<(), Error> {
        for (a, b) in sum.data.iter_mut().zip(&e.data) {
            *a += *b * scale;
        }
        Ok(())
    }
}
