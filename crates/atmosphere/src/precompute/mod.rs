//! Precomputation of the table set on the CPU (rayon, all cores). The
//! chain of orders (transmittance, single scattering, then for each order
//! n ≥ 2 its scattering density, sky irradiance and radiance, after
//! Bruneton 2017's `Model::Init`) is `order_chain`, written once for the
//! CPU backend here (`cpu_chain`) and the GPU's in `aresky-gpu`; this
//! module holds the settings, the CPU kernels' shared helpers and the
//! phase-kernel cache.

mod cpu_chain;
pub mod delta_scaling;
pub mod irradiance;
pub mod medium;
pub mod multiple;
pub mod multiple_scattering;
pub mod order_chain;
pub mod path;
pub mod phase_convolution;
pub mod quadrature;
pub mod radiance;
pub mod scattering_density;
pub mod single_scattering;
pub mod transmittance;

use crate::error::{Error, Result};
use crate::params::file::validate_parameters;
use crate::params::AtmosphereParameters;
use crate::tables::parameterization::{IrradianceGrid, ScatteringGrid};
use crate::tables::{MieQuotient, TableResolution, TableSet};
use rayon::prelude::*;
use scattering_density::{DensityQuadrature, PhaseKernels};
use serde::{Deserialize, Serialize};

/// Quality settings of the precomputation. Changing any of them changes the
/// tables (and the cache key).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PrecomputeSettings {
    pub resolution: TableResolution,
    /// Number of scattering orders (1 = single scattering only); with
    /// `order_tolerance`, the most orders computed.
    pub scattering_orders: usize,
    /// Stop adding orders once the orders still missing are estimated to
    /// add less than this fraction of the radiance accumulated so far
    /// (summed over the scattering table): with r the ratio of the last two
    /// orders, the rest is a geometric tail Δ_N r / (1 − r); once r is
    /// steady that tail is added to the tables and the loop stops.
    pub order_tolerance: Option<f64>,
    /// Gauss–Legendre points per ray piece for transmittance.
    pub transmittance_gauss_order: usize,
    /// Gauss–Legendre points per ray piece for single and multiple scattering.
    pub scattering_gauss_order: usize,
    /// Sphere sampling of the scattering density.
    pub density: DensityQuadrature,
    /// Zenith-angle cells of the indirect-irradiance hemisphere integral.
    pub irradiance_polar: usize,
    /// Azimuths of the indirect-irradiance integral over 2π (even).
    pub irradiance_azimuth: usize,
}

impl Default for PrecomputeSettings {
    fn default() -> Self {
        PrecomputeSettings {
            resolution: TableResolution::default(),
            scattering_orders: 4,
            order_tolerance: None,
            transmittance_gauss_order: 6,
            scattering_gauss_order: 4,
            density: DensityQuadrature::default(),
            irradiance_polar: 16,
            irradiance_azimuth: 32,
        }
    }
}

/// Most scattering orders accepted.
pub const MAX_SCATTERING_ORDERS: usize = 100;

impl PrecomputeSettings {
    /// Default quality with another number of orders.
    pub fn with_orders(orders: usize) -> Self {
        PrecomputeSettings {
            scattering_orders: orders,
            ..Default::default()
        }
    }

    /// Orders added until the estimated remainder is below 0.1 % (at most 60).
    pub fn converged_orders() -> Self {
        PrecomputeSettings {
            scattering_orders: 60,
            order_tolerance: Some(1e-3),
            ..Default::default()
        }
    }

    pub fn validate(&self) -> Result<()> {
        self.resolution.validate()?;
        let check = |name: &str, v: usize, lo: usize, hi: usize| {
            if v < lo || v > hi {
                Err(Error::invalid(
                    name,
                    format!("must lie in [{lo}, {hi}], got {v}"),
                ))
            } else {
                Ok(())
            }
        };
        check("orders", self.scattering_orders, 1, MAX_SCATTERING_ORDERS)?;
        if let Some(t) = self.order_tolerance {
            if !(t > 0.0 && t < 1.0) {
                return Err(Error::invalid(
                    "order_tolerance",
                    format!("must lie in (0, 1), got {t}"),
                ));
            }
        }
        check(
            "transmittance_gauss_order",
            self.transmittance_gauss_order,
            1,
            64,
        )?;
        check("scattering_gauss_order", self.scattering_gauss_order, 1, 64)?;
        check("density.polar", self.density.polar, 2, 512)?;
        check("density.azimuth", self.density.azimuth, 4, 1024)?;
        check(
            "density.kernel_polar_subsamples",
            self.density.kernel_polar_subsamples,
            1,
            64,
        )?;
        check(
            "density.kernel_azimuth_samples",
            self.density.kernel_azimuth_samples,
            4,
            16384,
        )?;
        check("irradiance_polar", self.irradiance_polar, 2, 512)?;
        check("irradiance_azimuth", self.irradiance_azimuth, 4, 1024)?;
        for (name, v) in [
            ("density.azimuth", self.density.azimuth),
            ("irradiance_azimuth", self.irradiance_azimuth),
        ] {
            if !v.is_multiple_of(2) {
                return Err(Error::invalid(name, format!("must be even, got {v}")));
            }
        }
        Ok(())
    }
}

/// A step of the precomputation, reported to the progress callback.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    Transmittance,
    SingleScattering,
    PhaseKernels,
    /// Scattering order n (≥ 2) of `total`.
    Order {
        n: usize,
        total: usize,
    },
    Done,
}

impl Stage {
    /// Steps completed before this stage, out of [`Stage::total_steps`].
    pub fn step(&self) -> usize {
        match *self {
            Stage::Transmittance => 0,
            Stage::SingleScattering => 1,
            Stage::PhaseKernels => 2,
            Stage::Order { n, .. } => n + 1,
            Stage::Done => usize::MAX,
        }
    }

    pub fn total_steps(orders: usize) -> usize {
        orders + 2
    }
}

/// What a precomputation tells its caller, and how the caller stops it:
/// each [`Stage`] is reported as it starts, and a `false` answer ends the
/// run there with [`crate::error::Error::Cancelled`] (Ctrl-C in a binding,
/// a newer request in a viewer). Any `Fn(Stage)` is a progress that never
/// cancels.
pub trait Progress: Sync {
    /// Told `stage` as it starts; `false` cancels the run.
    fn stage(&self, stage: Stage) -> bool;
}

impl<F: Fn(Stage) + Sync> Progress for F {
    fn stage(&self, stage: Stage) -> bool {
        self(stage);
        true
    }
}

/// The scattering table's grid for an atmosphere and a resolution.
pub fn scattering_grid(params: &AtmosphereParameters, res: &TableResolution) -> ScatteringGrid {
    ScatteringGrid {
        shell: params.shell(),
        mu_s_min: params.mu_s_min(),
        dims: [
            res.scattering_r,
            res.scattering_mu,
            res.scattering_mu_s,
            res.scattering_nu,
        ],
    }
}

/// The ν every texel of the scattering grid stands for, in table order
/// (rows in parallel).
fn texel_nus(grid: &ScatteringGrid) -> Vec<f64> {
    let [_, n_mu, n_mus, n_nu] = grid.dims;
    let mu_s: Vec<f64> = (0..n_mus).map(|i| grid.texel_mu_s(i)).collect();
    let mut out = vec![0.0; grid.dims.iter().product()];
    out.par_chunks_mut(n_mus * n_nu)
        .enumerate()
        .for_each(|(i, row)| {
            let r = grid.texel_r(i / n_mu);
            let (mu, _) = grid.texel_mu(r, i % n_mu);
            for (j, nu) in row.iter_mut().enumerate() {
                *nu = grid.texel_nu(j % n_nu, mu, mu_s[j / n_nu]);
            }
        });
    out
}

/// The exact single scattering with the single scattering of the δ-M
/// chain's stronger direct beam folded in, still without phase functions:
///
/// S'_R = S*_R,  S'_M = S_M + (S*_M − (1 − f) S_M) min(p, c) / ((1 − f) p),
///
/// with S the tables without phase (exact, and * of the chain), (1 − f) =
/// β*_s / β_s, p the exact Mie phase function at the texel's ν and c =
/// (1 − f) p*(0°) the truncation's cap. Times p at lookup this is S_M p +
/// (S*_M − (1 − f) S_M) p*: the chain's every order plus the exact single
/// scattering of the truncated peak (light scattered once forward into
/// the peak and then out of it is otherwise in neither; 8 % of the blue sky
/// 14° from a sun 53° up). The Mie part is kept apart from its phase
/// function, as the exact one is, so the scattering table (summed with
/// the orders ≥ 2) holds no aureole that its ν texels would have to
/// resolve: with the correction as a radiance there, the horizon 120–180°
/// from a low sun was 8–23 % off between texels.
fn delta_m_single(
    params: &AtmosphereParameters,
    chain: &AtmosphereParameters,
    exact: single_scattering::SingleScattering,
    scaled: &single_scattering::SingleScattering,
    nus: &[f64],
) -> single_scattering::SingleScattering {
    let kept = delta_scaling::kept_fraction(params, chain);
    let cap = kept * chain.mie_phase(1.0);
    let mut mie = exact.mie;
    mie.data
        .par_chunks_mut(3)
        .zip(scaled.mie.data.par_chunks(3))
        .zip(nus.par_iter())
        .for_each(|((out, s_star), &nu)| {
            let p = params.mie_phase(nu);
            for c in 0..3 {
                let share = if p[c] > 0.0 {
                    p[c].min(cap[c]) / (kept[c] * p[c])
                } else {
                    0.0
                };
                let s = out[c] as f64;
                out[c] = (s + (s_star[c] as f64 - kept[c] * s) * share) as f32;
            }
        });
    single_scattering::SingleScattering {
        rayleigh: scaled.rayleigh.clone(),
        mie,
    }
}

/// Computes the table set. `progress` is told each stage as it starts.
pub fn precompute(
    params: &AtmosphereParameters,
    settings: &PrecomputeSettings,
    progress: &(dyn Fn(Stage) + Sync),
) -> Result<TableSet> {
    Precomputer::default().precompute(params, settings, progress)
}

/// Computes the table sets of an atmosphere's wavelength groups together
/// (same geometry and density profiles; `spectral::SpectralAtmosphere`'s
/// groups), in group order: each equals its group's [`precompute`], bit for
/// bit, at a fraction of the cost of computing them one by one.
pub fn precompute_groups(
    groups: &[AtmosphereParameters],
    settings: &PrecomputeSettings,
    progress: &(dyn Fn(Stage) + Sync),
) -> Result<Vec<TableSet>> {
    Precomputer::default().precompute_groups(groups, settings, progress)
}

/// What the phase kernels depend on: the sphere quadrature, the phase
/// functions and the number of μ texels (the kernels' views) — not the
/// rest of the table grid nor the amounts of gas and dust. (Also the GPU's
/// cache key.)
#[derive(Debug, Clone, PartialEq)]
pub struct KernelKey {
    density: DensityQuadrature,
    views: usize,
    mie_phase: Option<crate::physics::phase::PhaseFunction>,
}

impl KernelKey {
    pub fn new(params: &AtmosphereParameters, settings: &PrecomputeSettings) -> Self {
        KernelKey {
            density: settings.density,
            views: settings.resolution.scattering_mu,
            mie_phase: params.mie.as_ref().map(|m| m.phase.clone()),
        }
    }
}

/// Runs precomputations one after another, keeping what does not depend on
/// the amount of scatterers (the phase kernels) for the next run: changing
/// the dust optical depth, a density profile or a coefficient recomputes
/// only what depends on it.
#[derive(Default)]
pub struct Precomputer {
    /// The last run's kernels, one per wavelength group.
    kernels: std::sync::Mutex<Vec<(KernelKey, std::sync::Arc<PhaseKernels>)>>,
}

impl Precomputer {
    /// The kernels of each group, from the last run where the key matches,
    /// the others computed together.
    fn kernels(
        &self,
        groups: &[&AtmosphereParameters],
        settings: &PrecomputeSettings,
    ) -> Vec<std::sync::Arc<PhaseKernels>> {
        let keys: Vec<KernelKey> = groups.iter().map(|p| KernelKey::new(p, settings)).collect();
        let mut slot = self.kernels.lock().expect("kernel cache lock");
        let cached = |k: &KernelKey| slot.iter().find(|(c, _)| c == k).map(|(_, v)| v.clone());
        let mut found: Vec<Option<std::sync::Arc<PhaseKernels>>> =
            keys.iter().map(cached).collect();
        let missing: Vec<usize> = (0..groups.len()).filter(|&g| found[g].is_none()).collect();
        let params: Vec<&AtmosphereParameters> = missing.iter().map(|&g| groups[g]).collect();
        let (q, views) = (&settings.density, settings.resolution.scattering_mu);
        for (g, k) in missing
            .iter()
            .zip(PhaseKernels::compute_groups(&params, q, views))
        {
            found[*g] = Some(std::sync::Arc::new(k));
        }
        let kernels: Vec<_> = found.into_iter().map(|k| k.expect("computed")).collect();
        *slot = keys.into_iter().zip(kernels.iter().cloned()).collect();
        kernels
    }

    /// As [`precompute`], reusing the kernels of the previous run if they apply.
    pub fn precompute(
        &self,
        params: &AtmosphereParameters,
        settings: &PrecomputeSettings,
        progress: &(dyn Fn(Stage) + Sync),
    ) -> Result<TableSet> {
        let mut sets = self.precompute_groups(std::slice::from_ref(params), settings, progress)?;
        Ok(sets.pop().expect("one group"))
    }

    /// As [`precompute_groups`], reusing the kernels of the previous run
    /// where they apply.
    pub fn precompute_groups(
        &self,
        groups: &[AtmosphereParameters],
        settings: &PrecomputeSettings,
        progress: &(dyn Fn(Stage) + Sync),
    ) -> Result<Vec<TableSet>> {
        self.precompute_groups_with(groups, settings, &progress)
    }

    /// As [`Self::precompute_groups`], with a [`Progress`] that can cancel.
    pub fn precompute_groups_with(
        &self,
        groups: &[AtmosphereParameters],
        settings: &PrecomputeSettings,
        progress: &dyn Progress,
    ) -> Result<Vec<TableSet>> {
        for p in groups {
            validate_parameters(p)?;
        }
        medium::check_same_geometry(groups)?;
        settings.validate()?;
        let res = &settings.resolution;
        let bytes = res
            .precompute_bytes()
            .and_then(|b| b.checked_mul(groups.len() as u64));
        crate::memory::check("resolution", bytes)?;
        let grid = scattering_grid(&groups[0], res);
        let mut backend = cpu_chain::CpuChain {
            cache: self,
            settings,
            grid,
            texel_nus: texel_nus(&grid),
            igrid: IrradianceGrid {
                shell: groups[0].shell(),
            },
            groups: groups.len(),
            envelope: path::ExtinctionEnvelope::of(&groups.iter().collect::<Vec<_>>()),
        };
        let c = order_chain::compute_orders(&mut backend, &groups.to_vec(), settings, progress)?;
        let mut sets = Vec::with_capacity(groups.len());
        let mut quotients = c.mie_quotient.map(|(q, k)| q.into_iter().zip(k));
        for (((medium, irradiance), scattering), single) in c
            .medium
            .into_iter()
            .zip(c.irradiance)
            .zip(c.scattering)
            .zip(c.single)
        {
            let mie_quotient = quotients
                .as_mut()
                .and_then(Iterator::next)
                .map(|(quotient, shape)| MieQuotient { quotient, shape });
            let tables = TableSet {
                resolution: *res,
                optical_depth: medium.optical_depth,
                irradiance,
                scattering,
                single_mie_scattering: single.mie,
                multiple_scattering: None,
                mie_quotient,
                order_contributions: c.order_contributions.clone(),
                extrapolated_tail: c.extrapolated_tail,
            };
            tables.check_finite()?;
            sets.push(tables);
        }
        Ok(sets)
    }
}

#[cfg(test)]
mod tests {
    use super::order_chain::ChainParams;
    use super::*;
    use crate::params::presets::preset;

    /// The δ-M single tables times the exact phase function are the exact
    /// single scattering plus that of the chain's stronger beam, S p + (S*
    /// − (1 − f) S) p* (the radiance the scattering table held before), at
    /// every texel of the small tables; the Rayleigh part is the chain's.
    #[test]
    fn delta_m_single_is_the_beam_correction_without_its_phase() {
        let mars = preset("mars").unwrap();
        let settings = PrecomputeSettings {
            resolution: TableResolution::small(),
            ..PrecomputeSettings::with_orders(2)
        };
        let chain = mars.delta_scaled(&settings.density).unwrap();
        let grid = scattering_grid(&mars, &settings.resolution);
        let media = [
            medium::CpuMedium::new(&mars, &settings),
            medium::CpuMedium::new(&chain, &settings),
        ];
        let mut single = single_scattering::compute_single_scattering(
            &[&media[0], &media[1]],
            &grid,
            &path::ExtinctionEnvelope::of(&[&mars]),
        );
        let (scaled, exact) = (single.pop().unwrap(), single.pop().unwrap());
        let nus = texel_nus(&grid);
        let kept = delta_scaling::kept_fraction(&mars, &chain);
        let out = delta_m_single(&mars, &chain, exact.clone(), &scaled, &nus);
        assert_eq!(out.rayleigh.data, scaled.rayleigh.data);
        let (mut worst, mut largest) = (0.0f64, 0.0f64);
        for (i, &nu) in nus.iter().enumerate() {
            let (p, p_star) = (mars.mie_phase(nu), chain.mie_phase(nu));
            for c in 0..3 {
                let (s, s_star) = (
                    exact.mie.data[3 * i + c] as f64,
                    scaled.mie.data[3 * i + c] as f64,
                );
                let expected = s * p[c] + (s_star - kept[c] * s) * p_star[c];
                let got = out.mie.data[3 * i + c] as f64 * p[c];
                if expected > 1e-12 {
                    worst = worst.max((got / expected - 1.0).abs());
                    largest = largest.max(got / (s * p[c]) - 1.0);
                }
            }
        }
        println!(
            "worst {:.2e}, largest correction {:.1} %",
            worst,
            100.0 * largest
        );
        assert!(worst < 2e-3, "worst {worst}");
        // Not a trivial identity: the stronger beam adds that much.
        assert!(largest > 0.05, "largest correction {largest}");
    }
}
