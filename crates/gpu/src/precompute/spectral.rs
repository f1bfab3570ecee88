//! A spectral atmosphere's tables on the GPU: its groups of three
//! wavelengths are one run of the order chain (`compute_orders`, the CPU's
//! chain on the GPU backend, which takes the CPU's parameters), read back
//! into the same [`SpectralModel`] the CPU builds, so that its
//! precomputed-luminance fold (`spectral::luminance::luminance_model`) is
//! the CPU's code too. With `--orders auto` all groups stop at the order
//! the slowest needs, on either device.

use super::GpuPrecomputer;
use crate::Result;
use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::{PrecomputeSettings, Progress, Stage};
use aresky_atmosphere::spectral::{SpectralAtmosphere, SpectralModel};
use aresky_atmosphere::tables::TableSet;

impl GpuPrecomputer {
    /// Every group of `atmosphere` on the GPU (one chain), read back.
    pub fn precompute_spectral(
        &self,
        atmosphere: SpectralAtmosphere,
        settings: &PrecomputeSettings,
    ) -> Result<SpectralModel> {
        let tables =
            self.precompute_groups_read_back(&atmosphere.groups, settings, &|_: Stage| {})?;
        let groups = atmosphere
            .groups
            .iter()
            .zip(tables)
            .map(|(p, t)| AtmosphereModel::new(p.clone(), t))
            .collect();
        Ok(SpectralModel::from_groups(atmosphere, groups))
    }

    /// [`Self::precompute_groups`], read back.
    pub fn precompute_groups_read_back(
        &self,
        groups: &[AtmosphereParameters],
        settings: &PrecomputeSettings,
        progress: &dyn Progress,
    ) -> Result<Vec<TableSet>> {
        self.precompute_groups(groups, settings, None, progress)?
            .iter()
            .map(|a| a.read_tables(&self.device, &self.queue))
            .collect()
    }
}
