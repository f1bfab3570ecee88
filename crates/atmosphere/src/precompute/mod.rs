//! Precomputation of the table set on the CPU (rayon, all cores), in the
//! order of Bruneton 2017's `Model::Init`:
//!
//! 1. transmittance to the top boundary,
//! 2. direct irradiance (used for ground reflection; not stored),
//! 3. single scattering (Rayleigh and Mie, per channel),
//! 4. for each order n = 2 … N: scattering density from order n − 1 (and
//!    ground light of order n − 2), indirect irradiance from order n − 1,
//!    multiple scattering of order n; accumulated into the tables.

pub mod delta_scaling;
pub mod irradiance;
pub mod multiple_scattering;
pub mod path;
pub mod quadrature;
pub mod radiance;
pub mod scattering_density;
pub mod single_scattering;
pub mod transmittance;

use crate::error::{Error, Result};
use crate::params::file::validate_parameters;
use crate::params::AtmosphereParameters;
use crate::physics::phase::rayleigh_phase;
use crate::tables::parameterization::{IrradianceGrid, ScatteringGrid};
use crate::tables::{Table2D, Table4D, TableResolution, TableSet};
use quadrature::RayQuadrature;
use radiance::PreviousOrder;
use scattering_density::{DensityQuadrature, GroundIrradiance, PhaseKernels};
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

/// Calls `f(texel, ν)` for every texel of the scattering grid, in table
/// order, with the ν the texel stands for.
fn for_each_texel_nu(grid: &ScatteringGrid, mut f: impl FnMut(usize, f64)) {
    let [n_r, n_mu, n_mus, n_nu] = grid.dims;
    let mut texel = 0;
    for ir in 0..n_r {
        let r = grid.texel_r(ir);
        for imu in 0..n_mu {
            let (mu, _) = grid.texel_mu(r, imu);
            for imus in 0..n_mus {
                let mu_s = grid.texel_mu_s(imus);
                for inu in 0..n_nu {
                    f(texel, grid.texel_nu(inu, mu, mu_s));
                    texel += 1;
                }
            }
        }
    }
}

/// Adds `delta / p_R(ν)` to `acc` texel by texel (Bruneton stores multiple
/// scattering divided by the Rayleigh phase so that one phase multiply at
/// lookup serves both).
fn accumulate_divided_by_rayleigh_phase(acc: &mut Table4D, delta: &Table4D, grid: &ScatteringGrid) {
    for_each_texel_nu(grid, |texel, nu| {
        let inv_p = 1.0 / rayleigh_phase(nu) as f32;
        let o = 3 * texel;
        for c in 0..3 {
            acc.data[o + c] += delta.data[o + c] * inv_p;
        }
    });
}

/// The single scattering of the δ-M chain's stronger direct beam that the
/// exact single scattering lacks (radiance, W m⁻² sr⁻¹ nm⁻¹):
///
/// ΔL = (S*_R − S_R) p_R + (S*_M − (1 − f) S_M) p*,
///
/// with S the tables without phase (exact, and * of the chain) and
/// (1 − f) = β*_s / β_s. With it the sum is L*_all + L_peak: the chain's
/// every order plus the exact single scattering of the truncated peak
/// (light scattered once forward into the peak and then out of it is
/// otherwise in neither; 8 % of the blue sky 14° from a sun 53° up).
fn delta_m_single_correction(
    params: &AtmosphereParameters,
    chain: &AtmosphereParameters,
    exact: &single_scattering::SingleScattering,
    scaled: &single_scattering::SingleScattering,
    grid: &ScatteringGrid,
) -> Table4D {
    let kept = delta_scaling::kept_fraction(params, chain);
    let mut out = Table4D::new(grid.dims);
    for_each_texel_nu(grid, |texel, nu| {
        let (p_r, p_m) = (rayleigh_phase(nu), chain.mie_phase(nu));
        let o = 3 * texel;
        for c in 0..3 {
            let d_r = (scaled.rayleigh.data[o + c] - exact.rayleigh.data[o + c]) as f64;
            let d_m = scaled.mie.data[o + c] as f64 - kept[c] * exact.mie.data[o + c] as f64;
            out.data[o + c] = (d_r * p_r + d_m * p_m[c]) as f32;
        }
    });
    out
}

/// Computes the table set. `progress` is told each stage as it starts.
pub fn precompute(
    params: &AtmosphereParameters,
    settings: &PrecomputeSettings,
    progress: &(dyn Fn(Stage) + Sync),
) -> Result<TableSet> {
    Precomputer::default().precompute(params, settings, progress)
}

/// What the phase kernels depend on: the grid, the sphere quadrature and the
/// phase functions — not the amounts of gas and dust. (Also the GPU's cache
/// key.)
#[derive(Debug, Clone, PartialEq)]
pub struct KernelKey {
    dims: [usize; 4],
    radii_m: (f64, f64),
    mu_s_min: f64,
    density: DensityQuadrature,
    mie_phase: Option<crate::physics::phase::PhaseFunction>,
}

impl KernelKey {
    pub fn new(
        params: &AtmosphereParameters,
        grid: &ScatteringGrid,
        q: &DensityQuadrature,
    ) -> Self {
        KernelKey {
            dims: grid.dims,
            radii_m: (params.bottom_radius_m, params.top_radius_m),
            mu_s_min: grid.mu_s_min,
            density: *q,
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
    kernels: std::sync::Mutex<Option<(KernelKey, std::sync::Arc<PhaseKernels>)>>,
}

impl Precomputer {
    fn kernels(
        &self,
        params: &AtmosphereParameters,
        grid: &ScatteringGrid,
        q: &DensityQuadrature,
    ) -> std::sync::Arc<PhaseKernels> {
        let key = KernelKey::new(params, grid, q);
        let mut slot = self.kernels.lock().expect("kernel cache lock");
        if let Some((k, kernels)) = slot.as_ref() {
            if *k == key {
                return kernels.clone();
            }
        }
        let kernels = std::sync::Arc::new(PhaseKernels::compute(params, grid, q));
        *slot = Some((key, kernels.clone()));
        kernels
    }

    /// As [`precompute`], reusing the kernels of the previous run if they apply.
    pub fn precompute(
        &self,
        params: &AtmosphereParameters,
        settings: &PrecomputeSettings,
        progress: &(dyn Fn(Stage) + Sync),
    ) -> Result<TableSet> {
        precompute_with(self, params, settings, progress)
    }
}

/// Tracks the series of scattering orders to decide when it has converged:
/// with r the ratio of the last two orders' radiance (summed over the
/// table), the orders still missing are ≈ Δ_N r / (1 − r).
struct Convergence {
    accumulated: f64,
    previous_added: f64,
    previous_ratio: f64,
}

struct OrderStep {
    /// This order's share of the radiance accumulated so far.
    fraction: f64,
    /// r / (1 − r): the remaining orders in units of this one (∞ if r ≥ 1).
    tail: f64,
    /// The ratio has settled (to 0.5 %, from order 8, r < 0.99): the tail
    /// estimate can be trusted.
    steady: bool,
}

impl Convergence {
    fn new(single_scattering_total: f64) -> Self {
        Convergence {
            accumulated: single_scattering_total,
            previous_added: 0.0,
            previous_ratio: f64::INFINITY,
        }
    }

    fn add(&mut self, order: usize, added: f64) -> OrderStep {
        self.accumulated += added;
        let fraction = if self.accumulated > 0.0 {
            added / self.accumulated
        } else {
            0.0
        };
        let ratio = if self.previous_added > 0.0 {
            added / self.previous_added
        } else {
            f64::INFINITY
        };
        let steady =
            (ratio - self.previous_ratio).abs() < 0.005 * ratio && order >= 8 && ratio < 0.99;
        self.previous_ratio = ratio;
        self.previous_added = added;
        OrderStep {
            fraction,
            tail: if ratio < 1.0 {
                ratio / (1.0 - ratio)
            } else {
                f64::INFINITY
            },
            steady,
        }
    }
}

fn precompute_with(
    cache: &Precomputer,
    params: &AtmosphereParameters,
    settings: &PrecomputeSettings,
    progress: &(dyn Fn(Stage) + Sync),
) -> Result<TableSet> {
    validate_parameters(params)?;
    settings.validate()?;
    let res = &settings.resolution;
    crate::memory::check("resolution", res.precompute_bytes())?;
    let grid = scattering_grid(params, res);
    let igrid = IrradianceGrid {
        shell: params.shell(),
    };

    progress(Stage::Transmittance);
    let t_quad = RayQuadrature::new(params, settings.transmittance_gauss_order);
    let optical_depth = transmittance::compute_optical_depth_table(params, &t_quad, res);

    progress(Stage::SingleScattering);
    let s_quad = RayQuadrature::new(params, settings.scattering_gauss_order);
    let single =
        single_scattering::compute_single_scattering(params, &s_quad, &grid, &optical_depth);

    let mut scattering = single.rayleigh.clone();
    let total_of = |t: &Table4D| t.data.iter().map(|&v| v as f64).sum::<f64>();
    let mut convergence = Convergence::new(total_of(&single.rayleigh) + total_of(&single.mie));
    let mut order_contributions = vec![1.0];
    let mut extrapolated_tail = 0.0;
    let mut irradiance_sum = Table2D::new(res.irradiance_mu_s, res.irradiance_r);
    if settings.scattering_orders >= 2 {
        // Orders ≥ 2 in the δ-M scaled atmosphere if the aerosol peak is
        // narrower than the density's polar cells (see `delta_scaling`).
        let theta_c = std::f64::consts::PI / settings.density.polar as f64;
        let scaled = delta_scaling::delta_scaled(params, theta_c);
        let chain = scaled.as_ref().unwrap_or(params);
        let (chain_depth, chain_single) = match &scaled {
            None => (None, None),
            Some(sp) => {
                let q = RayQuadrature::new(sp, settings.transmittance_gauss_order);
                let depth = transmittance::compute_optical_depth_table(sp, &q, res);
                let q = RayQuadrature::new(sp, settings.scattering_gauss_order);
                let single = single_scattering::compute_single_scattering(sp, &q, &grid, &depth);
                (Some(depth), Some(single))
            }
        };
        if let Some(chain_single) = &chain_single {
            let corr = delta_m_single_correction(params, chain, &single, chain_single, &grid);
            accumulate_divided_by_rayleigh_phase(&mut scattering, &corr, &grid);
            let e = irradiance::compute_indirect_irradiance(
                params,
                &grid,
                &igrid,
                &PreviousOrder::Multiple(&corr),
                res.irradiance_mu_s,
                res.irradiance_r,
                settings.irradiance_polar,
                settings.irradiance_azimuth,
            );
            for (a, b) in irradiance_sum.data.iter_mut().zip(&e.data) {
                *a += *b;
            }
        }
        let chain_depth = chain_depth.as_ref().unwrap_or(&optical_depth);
        let chain_single = chain_single.as_ref().unwrap_or(&single);
        let chain_quad = RayQuadrature::new(chain, settings.scattering_gauss_order);
        progress(Stage::PhaseKernels);
        let kernels = cache.kernels(chain, &grid, &settings.density);
        let mut delta_irradiance: Option<Table2D> = None;
        let mut delta_multiple: Option<Table4D> = None;
        for n in 2..=settings.scattering_orders {
            progress(Stage::Order {
                n,
                total: settings.scattering_orders,
            });
            let previous = match &delta_multiple {
                None => PreviousOrder::Single {
                    rayleigh: &chain_single.rayleigh,
                    mie: &chain_single.mie,
                },
                Some(t) => PreviousOrder::Multiple(t),
            };
            let ground = match &delta_irradiance {
                None => GroundIrradiance::Direct,
                Some(t) => GroundIrradiance::Table(t),
            };
            let density = scattering_density::compute_scattering_density(
                chain,
                &grid,
                &settings.density,
                &kernels,
                chain_depth,
                &previous,
                &ground,
            );
            // Sky irradiance of order 1 from the exact single scattering
            // (it holds the aureole the scaled atmosphere counts as direct).
            let exact_single = PreviousOrder::Single {
                rayleigh: &single.rayleigh,
                mie: &single.mie,
            };
            let (irr_params, irr_source) = if n == 2 {
                (params, &exact_single)
            } else {
                (chain, &previous)
            };
            let e = irradiance::compute_indirect_irradiance(
                irr_params,
                &grid,
                &igrid,
                irr_source,
                res.irradiance_mu_s,
                res.irradiance_r,
                settings.irradiance_polar,
                settings.irradiance_azimuth,
            );
            for (a, b) in irradiance_sum.data.iter_mut().zip(&e.data) {
                *a += *b;
            }
            let delta = multiple_scattering::compute_multiple_scattering(
                chain,
                &chain_quad,
                &grid,
                &density,
            );
            accumulate_divided_by_rayleigh_phase(&mut scattering, &delta, &grid);
            let step = convergence.add(n, total_of(&delta));
            order_contributions.push(step.fraction);
            // The ground of the scaled chain is lit by its own sun.
            delta_irradiance = Some(if n == 2 && scaled.is_some() {
                irradiance::compute_indirect_irradiance(
                    chain,
                    &grid,
                    &igrid,
                    &previous,
                    res.irradiance_mu_s,
                    res.irradiance_r,
                    settings.irradiance_polar,
                    settings.irradiance_azimuth,
                )
            } else {
                e
            });
            if let Some(tol) = settings.order_tolerance {
                if step.fraction == 0.0 {
                    break; // nothing scatters: no further orders either
                }
                if step.fraction * step.tail < tol || step.steady {
                    // The remaining orders as a geometric series of this one.
                    let scale = step.tail as f32;
                    let mut rest = delta;
                    rest.data.iter_mut().for_each(|v| *v *= scale);
                    accumulate_divided_by_rayleigh_phase(&mut scattering, &rest, &grid);
                    let e_last = delta_irradiance.as_ref().expect("set above");
                    for (a, b) in irradiance_sum.data.iter_mut().zip(&e_last.data) {
                        *a += *b * scale;
                    }
                    extrapolated_tail = step.fraction * step.tail;
                    break;
                }
            }
            delta_multiple = Some(delta);
        }
    }
    progress(Stage::Done);
    let tables = TableSet {
        resolution: *res,
        optical_depth,
        irradiance: irradiance_sum,
        scattering,
        single_mie_scattering: single.mie,
        order_contributions,
        extrapolated_tail,
    };
    tables.check_finite()?;
    Ok(tables)
}
