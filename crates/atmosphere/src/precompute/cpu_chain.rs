//! The CPU backend of the order chain (`order_chain`): the rayon kernels of
//! this module's siblings, in f64 with f32 tables, run on all wavelength
//! groups of an atmosphere at once (one group for a plain precomputation).

use super::medium::CpuMedium;
use super::order_chain::{Ground, OrderBackend, OrderRadiance, Source};
use super::path::ExtinctionEnvelope;
use super::radiance::PreviousOrder;
use super::scattering_density::{DensityGroup, GroundIrradiance, PhaseKernels, ScatteringDensity};
use super::single_scattering::SingleScattering;
use super::{
    delta_m_single, irradiance, multiple_scattering, scattering_density, single_scattering,
    PrecomputeSettings, Precomputer,
};
use crate::error::Error;
use crate::params::AtmosphereParameters;
use crate::physics::phase::rayleigh_phase;
use crate::tables::parameterization::{IrradianceGrid, ScatteringGrid};
use crate::tables::{Table2D, Table4D};
use glam::DVec3;
use rayon::prelude::*;
use std::sync::Arc;

pub(super) struct CpuChain<'a> {
    pub cache: &'a Precomputer,
    pub settings: &'a PrecomputeSettings,
    pub grid: ScatteringGrid,
    /// The ν of each texel of `grid` (`precompute::texel_nus`).
    pub texel_nus: Vec<f64>,
    pub igrid: IrradianceGrid,
    /// Number of wavelength groups.
    pub groups: usize,
    /// What the scattering integrals cut their rays by (every group's).
    pub envelope: ExtinctionEnvelope,
}

/// Group g's radiance of an order.
fn previous<'t>(s: Source<'t, CpuChain<'_>>, g: usize) -> PreviousOrder<'t> {
    match s {
        Source::Single(s) => PreviousOrder::Single {
            rayleigh: &s[g].rayleigh,
            mie: &s[g].mie,
        },
        Source::Multiple(t) => PreviousOrder::Multiple(&t[g]),
    }
}

/// Group `g`'s per-channel factors of an accumulation (3 per group, or 3
/// for all).
fn group_scale(scale: &[f32], g: usize) -> [f32; 3] {
    let g = g.min(scale.len() / 3 - 1);
    [scale[3 * g], scale[3 * g + 1], scale[3 * g + 2]]
}

/// sum += scale ⊙ delta, texel by texel (RGB-interleaved data).
fn add_scaled(sum: &mut [f32], delta: &[f32], scale: [f32; 3]) {
    sum.par_chunks_mut(3)
        .zip(delta.par_chunks(3))
        .for_each(|(sum, delta)| {
            for c in 0..3 {
                sum[c] += delta[c] * scale[c];
            }
        });
}

/// A table's sum per channel.
fn total_of(t: &Table4D) -> DVec3 {
    let mut sum = [0.0f64; 3];
    for texel in t.data.chunks_exact(3) {
        for c in 0..3 {
            sum[c] += texel[c] as f64;
        }
    }
    DVec3::from_array(sum)
}

impl OrderBackend for CpuChain<'_> {
    type Error = Error;
    type Params = Vec<AtmosphereParameters>;
    type Medium = Vec<CpuMedium>;
    type Single = Vec<SingleScattering>;
    type Radiance = Vec<Table4D>;
    type Irradiance = Vec<Table2D>;
    type Density = ScatteringDensity;
    type Kernels = Vec<Arc<PhaseKernels>>;
    const CHEAP_TOTALS: bool = true;

    fn medium(&mut self, groups: &Vec<AtmosphereParameters>) -> Result<Vec<CpuMedium>, Error> {
        Ok(groups
            .iter()
            .map(|p| CpuMedium::new(p, self.settings))
            .collect())
    }

    fn single_scattering(&mut self, m: &Vec<CpuMedium>) -> Result<Vec<SingleScattering>, Error> {
        let media: Vec<&CpuMedium> = m.iter().collect();
        Ok(single_scattering::compute_single_scattering(
            &media,
            &self.grid,
            &self.envelope,
        ))
    }

    fn single_scattering_pair(
        &mut self,
        a: &Vec<CpuMedium>,
        b: &Vec<CpuMedium>,
    ) -> Result<(Vec<SingleScattering>, Vec<SingleScattering>), Error> {
        // One pass: the δ-M twin has the atmosphere's geometry.
        let media: Vec<&CpuMedium> = a.iter().chain(b).collect();
        let mut s =
            single_scattering::compute_single_scattering(&media, &self.grid, &self.envelope);
        let s_b = s.split_off(a.len());
        Ok((s, s_b))
    }

    fn phase_kernels(&mut self, chain: &Vec<CpuMedium>) -> Result<Vec<Arc<PhaseKernels>>, Error> {
        let params: Vec<&AtmosphereParameters> = chain.iter().map(|m| &m.params).collect();
        Ok(self.cache.kernels(&params, self.settings))
    }

    fn delta_m_single(
        &mut self,
        exact: (&Vec<CpuMedium>, Vec<SingleScattering>),
        chain: (&Vec<CpuMedium>, &Vec<SingleScattering>),
    ) -> Result<Vec<SingleScattering>, Error> {
        Ok(exact
            .1
            .into_iter()
            .enumerate()
            .map(|(g, s)| {
                delta_m_single(
                    &exact.0[g].params,
                    &chain.0[g].params,
                    s,
                    &chain.1[g],
                    &self.texel_nus,
                )
            })
            .collect())
    }

    fn scattering_density(
        &mut self,
        m: &Vec<CpuMedium>,
        kernels: &Vec<Arc<PhaseKernels>>,
        source: Source<'_, Self>,
        ground: Ground<'_, Self>,
    ) -> Result<ScatteringDensity, Error> {
        let groups: Vec<DensityGroup> = m
            .iter()
            .enumerate()
            .map(|(g, m)| DensityGroup {
                params: &m.params,
                kernels: &kernels[g],
                optical_depth: &m.optical_depth,
                previous: previous(source, g),
                ground: match ground {
                    Ground::Direct => GroundIrradiance::Direct,
                    Ground::Table(t) => GroundIrradiance::Table(&t[g]),
                },
            })
            .collect();
        Ok(scattering_density::compute_scattering_density(
            &groups,
            &self.grid,
            &self.settings.density,
        ))
    }

    fn indirect_irradiance(
        &mut self,
        m: &Vec<CpuMedium>,
        source: Source<'_, Self>,
    ) -> Result<Vec<Table2D>, Error> {
        let s = self.settings;
        Ok(m.iter()
            .enumerate()
            .map(|(g, m)| {
                irradiance::compute_indirect_irradiance(
                    &m.params,
                    &self.grid,
                    &self.igrid,
                    &previous(source, g),
                    s.resolution.irradiance_mu_s,
                    s.resolution.irradiance_r,
                    s.irradiance_polar,
                    s.irradiance_azimuth,
                )
            })
            .collect())
    }

    fn multiple_scattering(
        &mut self,
        m: &Vec<CpuMedium>,
        density: &ScatteringDensity,
    ) -> Result<OrderRadiance<Vec<Table4D>>, Error> {
        let (whole, mie_quotient) = multiple_scattering::compute_multiple_scattering(
            m,
            &self.grid,
            density,
            &self.envelope,
        );
        Ok(OrderRadiance {
            whole,
            mie_quotient,
        })
    }

    fn total(&mut self, t: Source<'_, Self>) -> Result<Vec<DVec3>, Error> {
        Ok(match t {
            Source::Single(s) => s
                .iter()
                .map(|s| total_of(&s.rayleigh) + total_of(&s.mie))
                .collect(),
            Source::Multiple(t) => t.iter().map(total_of).collect(),
        })
    }

    fn scattering_sum(&mut self, single: &Vec<SingleScattering>) -> Result<Vec<Table4D>, Error> {
        Ok(single.iter().map(|s| s.rayleigh.clone()).collect())
    }

    fn irradiance_sum(&mut self) -> Result<Vec<Table2D>, Error> {
        let r = &self.settings.resolution;
        Ok(vec![
            Table2D::new(r.irradiance_mu_s, r.irradiance_r);
            self.groups
        ])
    }

    fn accumulate_scattering(
        &mut self,
        sum: &mut Vec<Table4D>,
        delta: &Vec<Table4D>,
        scale: &[f32],
    ) -> Result<(), Error> {
        let row = self.grid.dims[2] * self.grid.dims[3];
        for (g, (sum, delta)) in sum.iter_mut().zip(delta).enumerate() {
            let scale = group_scale(scale, g);
            sum.data
                .par_chunks_mut(3 * row)
                .zip(delta.data.par_chunks(3 * row))
                .zip(self.texel_nus.par_chunks(row))
                .for_each(|((sum, delta), nus)| {
                    for ((sum, delta), &nu) in
                        sum.chunks_exact_mut(3).zip(delta.chunks_exact(3)).zip(nus)
                    {
                        let f = 1.0 / rayleigh_phase(nu) as f32;
                        for c in 0..3 {
                            sum[c] += delta[c] * (scale[c] * f);
                        }
                    }
                });
        }
        Ok(())
    }

    fn accumulate_mie_quotient(
        &mut self,
        sum: &mut Vec<Table4D>,
        delta: &Vec<Table4D>,
        scale: &[f32],
    ) -> Result<(), Error> {
        for (g, (sum, delta)) in sum.iter_mut().zip(delta).enumerate() {
            add_scaled(&mut sum.data, &delta.data, group_scale(scale, g));
        }
        Ok(())
    }

    fn accumulate_irradiance(
        &mut self,
        sum: &mut Vec<Table2D>,
        e: &Vec<Table2D>,
        scale: &[f32],
    ) -> Result<(), Error> {
        for (g, (sum, e)) in sum.iter_mut().zip(e).enumerate() {
            add_scaled(&mut sum.data, &e.data, group_scale(scale, g));
        }
        Ok(())
    }
}
