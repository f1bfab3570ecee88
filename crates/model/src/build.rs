//! Building a recipe: its tables from the cache, the missing ones computed
//! on the CPU or a GPU, then the model (a spectral atmosphere's groups
//! folded into precomputed luminance).

use crate::recipe::{AtmosphereRecipe, CacheMode, Device, Form, Resolved};
use crate::{Error, Result};
use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::io::cache::{cache_dir, load_or_compute_groups_with, CacheOutcome};
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::multiple::add_multiple_scattering;
use aresky_atmosphere::precompute::{PrecomputeSettings, Precomputer as CpuPrecomputer, Progress};
use aresky_atmosphere::spectral::luminance::luminance_model;
use aresky_atmosphere::spectral::SpectralModel;
use aresky_atmosphere::tables::TableSet;
use aresky_gpu::{GpuContext, GpuPrecomputer};
use std::cell::RefCell;

/// Where a recipe's missing tables are computed, when the caller holds the
/// device (a viewer computes on the device it draws with).
pub enum Precomputer<'a> {
    Cpu,
    Gpu(&'a GpuPrecomputer),
}

/// What was computed rather than loaded, for the caller to report.
#[derive(Debug, Clone, PartialEq)]
pub struct Computed {
    /// The atmosphere's name.
    pub name: String,
    /// Table sets computed, of `of` (wavelength groups).
    pub groups: usize,
    pub of: usize,
    /// Why the cache was not used (the first computed group's reason).
    pub reason: String,
    /// The device, in words ("the CPU", or "the GPU: " and the adapter).
    pub on: String,
    /// Each order's share of the sum (empty where the GPU ran fixed orders:
    /// it measures them only to test convergence).
    pub order_contributions: Vec<f64>,
    /// The tail added past the last order, as a share of the sum.
    pub extrapolated_tail: f64,
    /// The orders asked for.
    pub orders: usize,
}

impl std::fmt::Display for Computed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "computed tables for `{}` ({}", self.name, self.reason)?;
        if self.of > 1 {
            write!(f, ", {} of {} wavelength groups", self.groups, self.of)?;
        }
        write!(f, ") on {}; ", self.on)?;
        match self.order_contributions.last() {
            Some(last) => write!(
                f,
                "{} orders, the last added {:.3} %, extrapolated tail {:.3} %",
                self.order_contributions.len(),
                100.0 * last,
                100.0 * self.extrapolated_tail
            ),
            None => write!(
                f,
                "{} orders (their shares are not measured on the GPU with fixed orders)",
                self.orders
            ),
        }
    }
}

/// A recipe built.
#[derive(Debug, Clone)]
pub struct Built {
    /// The source's parameters with the recipe's dust optical depth, at
    /// the datum ([`Resolved::params`]).
    pub params: AtmosphereParameters,
    /// What renders: the tables over the recipe's ground (a spectral
    /// atmosphere's folded into linear sRGB), its datum the atmosphere's.
    pub model: AtmosphereModel,
    /// A spectral atmosphere's groups, each with its tables.
    pub spectral: Option<SpectralModel>,
    /// What was computed (None: everything came from the cache).
    pub computed: Option<Computed>,
}

impl AtmosphereRecipe {
    /// The model: tables from the cache where it has them, the others
    /// computed on the recipe's [`Device`]. `progress` is told the CPU
    /// chain's stages (the GPU's, one per group) and may cancel.
    pub fn build(&self, progress: &dyn Progress) -> Result<Built> {
        self.build_resolved(self.resolve()?, progress)
    }

    /// [`Self::build`] computing on `on` instead of the recipe's device.
    pub fn build_on(&self, on: Precomputer<'_>, progress: &dyn Progress) -> Result<Built> {
        self.build_resolved_on(self.resolve()?, Some(on), progress)
    }

    /// [`Self::build`] of the recipe resolved already
    /// ([`AtmosphereRecipe::resolve_from`]).
    pub fn build_resolved(&self, resolved: Resolved, progress: &dyn Progress) -> Result<Built> {
        self.build_resolved_on(resolved, None, progress)
    }

    fn build_resolved_on(
        &self,
        resolved: Resolved,
        on: Option<Precomputer<'_>>,
        progress: &dyn Progress,
    ) -> Result<Built> {
        let groups = resolved.groups();
        let (sets, computed) = self.tables(groups, on, progress)?;
        let datum = resolved.params.bottom_radius_m;
        let (model, spectral) = match resolved.form {
            Form::Own(p) => {
                let tables = sets.into_iter().next().expect("one table set");
                (
                    AtmosphereModel::new(*p, tables).with_datum_radius(datum),
                    None,
                )
            }
            Form::Spectral(atm) => {
                let models = sets
                    .into_iter()
                    .zip(&atm.groups)
                    .map(|(t, p)| AtmosphereModel::new(p.clone(), t))
                    .collect();
                let spectral = SpectralModel::from_groups(*atm, models);
                let model = luminance_model(&spectral).with_datum_radius(datum);
                (model, Some(spectral))
            }
        };
        Ok(Built {
            params: resolved.params,
            model,
            spectral,
            computed,
        })
    }

    /// The table sets of `groups`, through the cache as the recipe says.
    fn tables(
        &self,
        groups: &[AtmosphereParameters],
        on: Option<Precomputer<'_>>,
        progress: &dyn Progress,
    ) -> Result<(Vec<TableSet>, Option<Computed>)> {
        let settings = &self.settings;
        let device = RefCell::new(String::new());
        let compute = |missing: &[AtmosphereParameters]| -> Result<Vec<TableSet>> {
            let (sets, described) = match &on {
                Some(p) => compute_on(p, missing, settings, progress)?,
                None => compute_on_device(self.device, missing, settings, progress)?,
            };
            *device.borrow_mut() = described;
            Ok(sets)
        };
        let loaded: Vec<(TableSet, CacheOutcome)> = match self.cache {
            CacheMode::Off => compute(groups)?
                .into_iter()
                .map(|t| {
                    let reason = "the cache is off".to_string();
                    (t, CacheOutcome::Computed { reason })
                })
                .collect(),
            CacheMode::Use | CacheMode::Refresh => {
                let root = self.cache_root.clone().unwrap_or_else(cache_dir);
                let use_cache = self.cache == CacheMode::Use;
                load_or_compute_groups_with(&root, groups, settings, use_cache, compute)?
            }
        };
        let computed: Vec<(&TableSet, &String)> = loaded
            .iter()
            .filter_map(|(t, o)| match o {
                CacheOutcome::Computed { reason } => Some((t, reason)),
                CacheOutcome::Loaded => None,
            })
            .collect();
        let report = computed.first().map(|(t, reason)| Computed {
            name: groups[0].name.clone(),
            groups: computed.len(),
            of: groups.len(),
            reason: reason.to_string(),
            on: device.borrow().clone(),
            order_contributions: t.order_contributions.clone(),
            extrapolated_tail: t.extrapolated_tail,
            orders: settings.scattering_orders,
        });
        Ok((loaded.into_iter().map(|(t, _)| t).collect(), report))
    }
}

/// `groups` computed on `device`, and the device in words. `Auto` takes a
/// GPU only where it is not a CPU driver (slower than the CPU's kernels).
fn compute_on_device(
    device: Device,
    groups: &[AtmosphereParameters],
    settings: &PrecomputeSettings,
    progress: &dyn Progress,
) -> Result<(Vec<TableSet>, String)> {
    let ctx = match device {
        Device::Cpu => None,
        Device::Auto => GpuContext::new().ok().filter(|c| !c.is_cpu_driver()),
        Device::Gpu => Some(
            GpuContext::new()
                .map_err(|e| Error::Device(format!("no GPU to precompute on: {e}")))?,
        ),
    };
    match ctx {
        None => compute_on(&Precomputer::Cpu, groups, settings, progress),
        Some(ctx) => {
            let gpu = GpuPrecomputer::new(&ctx.device, &ctx.queue);
            let (sets, _) = compute_on(&Precomputer::Gpu(&gpu), groups, settings, progress)?;
            Ok((sets, format!("the GPU: {}", ctx.describe())))
        }
    }
}

/// `groups` computed on `on` (read back from a GPU), and the device in
/// words.
fn compute_on(
    on: &Precomputer<'_>,
    groups: &[AtmosphereParameters],
    settings: &PrecomputeSettings,
    progress: &dyn Progress,
) -> Result<(Vec<TableSet>, String)> {
    let (mut sets, on) = match on {
        Precomputer::Cpu => (
            CpuPrecomputer::default().precompute_groups_with(groups, settings, progress)?,
            "the CPU",
        ),
        Precomputer::Gpu(gpu) => (
            gpu.precompute_groups_read_back(groups, settings, progress)?,
            "the GPU",
        ),
    };
    // The table of multiple scattering, so that models integrate single
    // scattering along each ray (on the CPU, from either device's tables).
    add_multiple_scattering(groups, &mut sets, settings)?;
    Ok((sets, on.to_string()))
}
