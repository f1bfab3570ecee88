//! A spectral atmosphere's tables on the GPU: each group of three
//! wavelengths is one run of the order chain (`compute_orders`, the CPU's
//! chain on the GPU backend), read back into the same [`SpectralModel`]
//! the CPU builds, so that its precomputed-luminance fold
//! (`spectral::luminance::luminance_model`) is the CPU's code too.
//!
//! With `--orders auto` each group stops at its own converged order (the
//! CPU's `precompute_groups` stops all groups at the slowest one's): both
//! end within the tolerance of the converged sum.

use super::GpuPrecomputer;
use crate::Result;
use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::PrecomputeSettings;
use aresky_atmosphere::spectral::{SpectralAtmosphere, SpectralModel};
use aresky_atmosphere::tables::TableSet;

impl GpuPrecomputer {
    /// Every group of `atmosphere` on the GPU, in group order, read back.
    pub fn precompute_spectral(
        &self,
        atmosphere: SpectralAtmosphere,
        settings: &PrecomputeSettings,
    ) -> Result<SpectralModel> {
        let groups = atmosphere
            .groups
            .iter()
            .map(|p| {
                let tables = self.precompute_read_back(p, &atmosphere.groups, settings)?;
                Ok(AtmosphereModel::new(p.clone(), tables))
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(SpectralModel::from_groups(atmosphere, groups))
    }

    /// The tables of `params`, one of the wavelength groups `groups` of an
    /// atmosphere (its rays cut as the CPU cuts those of all groups at
    /// once), computed on the GPU and read back.
    pub fn precompute_read_back(
        &self,
        params: &AtmosphereParameters,
        groups: &[AtmosphereParameters],
        settings: &PrecomputeSettings,
    ) -> Result<TableSet> {
        let all: Vec<&AtmosphereParameters> = groups.iter().collect();
        self.precompute_group(params, &all, settings, None)?
            .read_tables(&self.device, &self.queue)
    }
}
