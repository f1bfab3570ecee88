//! The chain of scattering orders, written once for every backend: which
//! table each order reads, when the δ-M scaled atmosphere takes over, how
//! the sums grow, and when the series has converged. The CPU kernels
//! (`cpu_chain`) and the GPU pipelines (`aresky-gpu`) are its two
//! backends, so the two precomputations cannot drift apart.
//!
//! The chain (Bruneton 2017 `Model::Init`, with our additions):
//! 1. transmittance and single scattering of the atmosphere;
//! 2. if the aerosol peak is narrower than the density's polar cells, the
//!    δ-M scaled atmosphere (`delta_scaling`) carries orders ≥ 2, and the
//!    single-scattering tables get the single scattering of its stronger
//!    direct beam (`delta_m_single`);
//! 3. for each order n ≥ 2: scattering density from order n − 1 and ground
//!    light of order n − 2; sky irradiance of order n − 1 (order 1 from the
//!    exact single scattering: it holds the aureole); radiance of order n;
//! 4. with a tolerance, the orders still missing as a geometric tail.

use super::phase_convolution::PhaseConvolution;
use super::scattering_density::DensityQuadrature;
use super::{delta_scaling, PrecomputeSettings, Progress, Stage};
use crate::params::AtmosphereParameters;
use glam::DVec3;

/// The radiance an order's scattering density and irradiance are computed
/// from.
pub enum Source<'a, B: OrderBackend + ?Sized> {
    /// Order 1: the single-scattering tables (without their phase).
    Single(&'a B::Single),
    /// Order ≥ 2: that order's radiance.
    Multiple(&'a B::Radiance),
}

impl<B: OrderBackend + ?Sized> Clone for Source<'_, B> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<B: OrderBackend + ?Sized> Copy for Source<'_, B> {}

/// The light on the ground that an order's scattering density reflects.
pub enum Ground<'a, B: OrderBackend + ?Sized> {
    /// Order 2: direct sunlight (from the medium's transmittance).
    Direct,
    /// Order > 2: the sky irradiance of order n − 2.
    Table(&'a B::Irradiance),
}

impl<B: OrderBackend + ?Sized> Clone for Ground<'_, B> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<B: OrderBackend + ?Sized> Copy for Ground<'_, B> {}

/// An order's radiance (phase included), and its Mie part's radiance ÷
/// the chain's aerosol shape K = p ⊛ p at each texel's ν
/// (`tables::MieQuotient`).
pub struct OrderRadiance<R> {
    pub whole: R,
    pub mie_quotient: R,
}

/// The steps of the precomputation on one kind of hardware. Every step
/// computes the function of the same name in `aresky_atmosphere`'s CPU
/// kernels (the GPU's WGSL twins carry the same names).
pub trait OrderBackend {
    type Error: From<crate::error::Error>;
    /// The atmosphere, or the wavelength groups of one, computed together.
    type Params: ChainParams;
    /// An atmosphere ready for the steps: its parameters and its
    /// optical-depth table (`compute_optical_depth_table`).
    type Medium;
    /// Single Rayleigh and Mie scattering, without phase.
    type Single;
    /// A radiance table on the scattering grid (phase included).
    type Radiance;
    /// An irradiance table on the irradiance grid.
    type Irradiance;
    /// The scattering density of one order.
    type Density;
    /// The phase kernels of the density's sphere quadrature.
    type Kernels;
    /// Whether [`OrderBackend::total`] costs nothing worth avoiding (no
    /// read-back): the order contributions are then tracked even without a
    /// tolerance.
    const CHEAP_TOTALS: bool;

    fn medium(&mut self, params: &Self::Params) -> Result<Self::Medium, Self::Error>;
    fn single_scattering(&mut self, m: &Self::Medium) -> Result<Self::Single, Self::Error>;
    /// The single scattering of an atmosphere and of its δ-M-scaled twin
    /// (the same geometry): a backend that shares the work overrides it.
    fn single_scattering_pair(
        &mut self,
        a: &Self::Medium,
        b: &Self::Medium,
    ) -> Result<(Self::Single, Self::Single), Self::Error> {
        Ok((self.single_scattering(a)?, self.single_scattering(b)?))
    }
    fn phase_kernels(&mut self, chain: &Self::Medium) -> Result<Self::Kernels, Self::Error>;
    /// `precompute::delta_m_single`: the exact single scattering with the
    /// single scattering of the chain's stronger direct beam folded in,
    /// still without its phase function.
    fn delta_m_single(
        &mut self,
        exact: (&Self::Medium, Self::Single),
        chain: (&Self::Medium, &Self::Single),
    ) -> Result<Self::Single, Self::Error>;
    fn scattering_density(
        &mut self,
        m: &Self::Medium,
        kernels: &Self::Kernels,
        previous: Source<'_, Self>,
        ground: Ground<'_, Self>,
    ) -> Result<Self::Density, Self::Error>;
    fn indirect_irradiance(
        &mut self,
        m: &Self::Medium,
        previous: Source<'_, Self>,
    ) -> Result<Self::Irradiance, Self::Error>;
    /// The order's radiance, and its Mie part's ÷ the shape
    /// (`multiple_scattering::compute_multiple_scattering`).
    fn multiple_scattering(
        &mut self,
        m: &Self::Medium,
        density: &Self::Density,
    ) -> Result<OrderRadiance<Self::Radiance>, Self::Error>;
    /// The sum over a table's texels per channel (single: Rayleigh plus
    /// Mie, without phase), the convergence test's measure of an order:
    /// one per wavelength group.
    fn total(&mut self, t: Source<'_, Self>) -> Result<Vec<DVec3>, Self::Error>;
    /// The scattering sum's start: the single Rayleigh scattering.
    fn scattering_sum(&mut self, single: &Self::Single) -> Result<Self::Radiance, Self::Error>;
    /// An irradiance sum's start: zero.
    fn irradiance_sum(&mut self) -> Result<Self::Irradiance, Self::Error>;
    /// sum += scale · delta / p_R(ν) (`accumulate_scattering`: the sum is
    /// stored divided by the Rayleigh phase, Bruneton's convention).
    /// `scale`: one per channel of every wavelength group (3 per group),
    /// or three for all.
    fn accumulate_scattering(
        &mut self,
        sum: &mut Self::Radiance,
        delta: &Self::Radiance,
        scale: &[f32],
    ) -> Result<(), Self::Error>;
    /// sum += scale · delta (`accumulate_mie_quotient`; `scale` as above).
    fn accumulate_mie_quotient(
        &mut self,
        sum: &mut Self::Radiance,
        delta: &Self::Radiance,
        scale: &[f32],
    ) -> Result<(), Self::Error>;
    /// sum += scale · e (`accumulate_irradiance`; `scale` as above).
    fn accumulate_irradiance(
        &mut self,
        sum: &mut Self::Irradiance,
        e: &Self::Irradiance,
        scale: &[f32],
    ) -> Result<(), Self::Error>;
}

/// The atmospheres a chain runs on: one, or the wavelength groups of one.
pub trait ChainParams: Sized {
    /// The atmosphere orders ≥ 2 are computed in (`delta_scaling::delta_scaled`
    /// at the quadrature's truncation angle for each channel's aerosol
    /// optical depth), or None if no aerosol peak is narrower than that.
    fn delta_scaled(&self, q: &DensityQuadrature) -> Option<Self>;
    /// Each group's aerosol shape K = p ⊛ p (`PhaseConvolution::mie_shape`).
    fn mie_shapes(&self) -> Vec<PhaseConvolution>;
}

impl ChainParams for AtmosphereParameters {
    fn delta_scaled(&self, q: &DensityQuadrature) -> Option<Self> {
        delta_scaling::delta_scaled(self, delta_scaling::column_angles(self, q))
    }

    fn mie_shapes(&self) -> Vec<PhaseConvolution> {
        vec![PhaseConvolution::mie_shape(self)]
    }
}

/// Wavelength groups: scaled together if any group needs it, the others
/// as they are (their correction is then zero).
impl ChainParams for Vec<AtmosphereParameters> {
    fn delta_scaled(&self, q: &DensityQuadrature) -> Option<Self> {
        let scaled: Vec<Option<AtmosphereParameters>> =
            self.iter().map(|p| p.delta_scaled(q)).collect();
        if scaled.iter().all(Option::is_none) {
            return None;
        }
        Some(
            scaled
                .into_iter()
                .zip(self)
                .map(|(s, p)| s.unwrap_or_else(|| p.clone()))
                .collect(),
        )
    }

    fn mie_shapes(&self) -> Vec<PhaseConvolution> {
        self.iter().map(PhaseConvolution::mie_shape).collect()
    }
}

/// What the chain leaves: the tables and how the orders converged.
pub struct ChainTables<B: OrderBackend> {
    /// The atmosphere itself (its optical depth is the final one).
    pub medium: B::Medium,
    /// Its exact single scattering (the single Mie table is final).
    pub single: B::Single,
    /// All orders of scattering ÷ p_R, the single Rayleigh included.
    pub scattering: B::Radiance,
    /// Sky irradiance of all orders.
    pub irradiance: B::Irradiance,
    /// The Mie part of orders ≥ 2 ÷ its shape, and each group's shape (the
    /// chain's aerosol p ⊛ p): `tables::MieQuotient`. Also in
    /// `scattering`. None with one order.
    pub mie_quotient: Option<(B::Radiance, Vec<PhaseConvolution>)>,
    /// Each order's share of the radiance accumulated up to it (order 1
    /// first, as 1); empty where the backend's totals are not cheap and no
    /// tolerance asked for them.
    pub order_contributions: Vec<f64>,
    /// The share of the extrapolated geometric tail (0 if none).
    pub extrapolated_tail: f64,
}

/// Tracks the series of scattering orders to decide when it has converged
/// (one series per channel: δ-M leaves a different optical depth to each,
/// and their ratios differ). The ratio r_n of order n's radiance to order
/// n − 1's (summed over the table) rises toward the largest eigenvalue of
/// the scattering operator, its steps shrinking about geometrically
/// (non-absorbing dust at τ 5: 0.863, 0.868, 0.871, 0.874 … 0.878 in red
/// from order 10). The orders still missing are Δ_N Σ_k Π_{j ≤ k} r_{N+j},
/// with the ratios extrapolated by Aitken's Δ² from the last three (the
/// last ratio held, r/(1 − r), where they do not converge so): taking
/// r_N for all of them left 3 % of that atmosphere's energy out in red.
struct Convergence {
    accumulated: f64,
    previous_added: f64,
    /// The last three ratios, the newest last.
    ratios: [f64; 3],
}

struct OrderStep {
    /// This order's share of the radiance accumulated so far.
    fraction: f64,
    /// The remaining orders in units of this one (∞ if they diverge).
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
            ratios: [f64::INFINITY; 3],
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
        let steady = (ratio - self.ratios[2]).abs() < 0.005 * ratio && order >= 8 && ratio < 0.99;
        self.ratios = [self.ratios[1], self.ratios[2], ratio];
        self.previous_added = added;
        OrderStep {
            fraction,
            tail: tail_factor(self.ratios),
            steady,
        }
    }
}

/// Every channel of every group's totals, in order.
fn channels(totals: &[DVec3]) -> impl Iterator<Item = f64> + '_ {
    totals.iter().flat_map(|t| t.to_array())
}

/// Σ_k Π_{j ≤ k} r_j of the ratios to come, from the last three (see
/// [`Convergence`]): r_j = r∞ − (r∞ − r_N) q^j with q the ratio of the last
/// two steps and r∞ = r_N + Δr_N q / (1 − q); r_N / (1 − r_N) where the
/// steps do not shrink; ∞ if the ratios reach 1.
fn tail_factor([r0, r1, r2]: [f64; 3]) -> f64 {
    // NaN or ≥ 1: the orders do not fall.
    if r2.is_nan() || r2 >= 1.0 {
        return f64::INFINITY;
    }
    let (d1, d2) = (r1 - r0, r2 - r1);
    let q = if d1.is_finite() && d1 > 0.0 && d2 > 0.0 && d2 < d1 {
        d2 / d1
    } else {
        return r2 / (1.0 - r2);
    };
    let limit = r2 + d2 * q / (1.0 - q);
    if limit >= 1.0 {
        return f64::INFINITY;
    }
    let (mut sum, mut product, mut step) = (0.0, 1.0, limit - r2);
    // Terms fall at least like r_N^k: 1e-12 of the sum within a few
    // thousand terms for r < 0.99.
    for _ in 0..100_000 {
        step *= q;
        product *= limit - step;
        sum += product;
        if product < 1e-12 * sum {
            break;
        }
    }
    sum
}

/// Runs the chain of orders on backend `b`. `progress` is told each stage
/// as it starts, and may stop the chain there (`Error::Cancelled`). The
/// parameters and settings must have been validated.
pub fn compute_orders<B: OrderBackend>(
    b: &mut B,
    params: &B::Params,
    settings: &PrecomputeSettings,
    progress: &dyn Progress,
) -> Result<ChainTables<B>, B::Error> {
    let tell = |stage: Stage| match progress.stage(stage) {
        true => Ok(()),
        false => Err(crate::error::Error::Cancelled),
    };
    tell(Stage::Transmittance)?;
    let medium = b.medium(params)?;
    // Orders ≥ 2 in the δ-M scaled atmosphere if the aerosol peak is
    // narrower than the density's cells.
    let scaled_params = match params.delta_scaled(&settings.density) {
        Some(sp) if settings.scattering_orders >= 2 => Some(sp),
        _ => None,
    };
    let scaled = match &scaled_params {
        Some(sp) => Some(b.medium(sp)?),
        None => None,
    };
    let mut mie_quotient = None;
    tell(Stage::SingleScattering)?;
    let (single, mut scaled_single) = match &scaled {
        Some(m) => {
            let (s, s_scaled) = b.single_scattering_pair(&medium, m)?;
            (
                b.delta_m_single((&medium, s), (m, &s_scaled))?,
                Some(s_scaled),
            )
        }
        None => (b.single_scattering(&medium)?, None),
    };
    let mut scattering = b.scattering_sum(&single)?;
    let mut irradiance = b.irradiance_sum()?;
    let track = B::CHEAP_TOTALS || settings.order_tolerance.is_some();
    // The whole series (the order shares reported) and each channel's of
    // each group: they stop together once every one has converged, each
    // with its own tail (their ratios differ: dust absorbs more in the
    // blue, and δ-M truncates each channel's peak by its own share).
    let mut convergence = match track {
        true => {
            let totals = b.total(Source::Single(&single))?;
            Some((
                Convergence::new(totals.iter().map(|t| t.element_sum()).sum()),
                channels(&totals).map(Convergence::new).collect::<Vec<_>>(),
            ))
        }
        false => None,
    };
    let mut order_contributions = if track { vec![1.0] } else { Vec::new() };
    let mut extrapolated_tail = 0.0;
    if settings.scattering_orders >= 2 {
        let chain = scaled.as_ref().unwrap_or(&medium);
        tell(Stage::PhaseKernels)?;
        let kernels = b.phase_kernels(chain)?;
        // The previous order's radiance and the ground light of the one
        // before it.
        let mut previous: Option<(B::Radiance, B::Irradiance)> = None;
        for n in 2..=settings.scattering_orders {
            tell(Stage::Order {
                n,
                total: settings.scattering_orders,
            })?;
            // The chain's single scattering serves order 2 only.
            let chain_single = scaled_single.as_ref().unwrap_or(&single);
            let (source, ground) = match &previous {
                None => (Source::Single(chain_single), Ground::Direct),
                Some((l, e)) => (Source::Multiple(l), Ground::Table(e)),
            };
            let density = b.scattering_density(chain, &kernels, source, ground)?;
            // Sky irradiance of order n − 1; order 1 from the exact single
            // scattering (it holds the aureole the chain counts as direct).
            let e = match n {
                2 => b.indirect_irradiance(&medium, Source::Single(&single))?,
                _ => b.indirect_irradiance(chain, source)?,
            };
            b.accumulate_irradiance(&mut irradiance, &e, &[1.0; 3])?;
            let OrderRadiance {
                whole: delta,
                mie_quotient: quotient,
            } = b.multiple_scattering(chain, &density)?;
            drop(density);
            // The Mie parts of the orders computed, apart (the tail's stays
            // in `scattering` alone: it is the broadest light).
            match &mut mie_quotient {
                None => {
                    let shapes = scaled_params.as_ref().unwrap_or(params).mie_shapes();
                    mie_quotient = Some((quotient, shapes));
                }
                Some((sum, _)) => b.accumulate_mie_quotient(sum, &quotient, &[1.0; 3])?,
            }
            b.accumulate_scattering(&mut scattering, &delta, &[1.0; 3])?;
            // The ground of the scaled chain is lit by its own sun.
            let e = match (n, &scaled) {
                (2, Some(_)) => b.indirect_irradiance(chain, Source::Single(chain_single))?,
                _ => e,
            };
            scaled_single = None;
            if let Some((whole, groups)) = convergence.as_mut() {
                let added = b.total(Source::Multiple(&delta))?;
                let sum = added.iter().map(|t| t.element_sum()).sum();
                order_contributions.push(whole.add(n, sum).fraction);
                let steps: Vec<OrderStep> = groups
                    .iter_mut()
                    .zip(channels(&added))
                    .map(|(c, a)| c.add(n, a))
                    .collect();
                if let Some(tol) = settings.order_tolerance {
                    if steps.iter().all(|s| s.fraction == 0.0) {
                        break; // nothing scatters: no further orders either
                    }
                    let done =
                        |s: &OrderStep| s.fraction == 0.0 || s.fraction * s.tail < tol || s.steady;
                    if steps.iter().all(done) {
                        // Each channel's remaining orders in units of
                        // this one.
                        let scales: Vec<f32> = steps
                            .iter()
                            .map(|s| {
                                if s.fraction == 0.0 {
                                    0.0
                                } else {
                                    s.tail as f32
                                }
                            })
                            .collect();
                        b.accumulate_scattering(&mut scattering, &delta, &scales)?;
                        b.accumulate_irradiance(&mut irradiance, &e, &scales)?;
                        // The tail's share of the whole radiance.
                        let tail: f64 = steps
                            .iter()
                            .zip(groups.iter())
                            .filter(|(s, _)| s.fraction > 0.0)
                            .map(|(s, c)| s.fraction * s.tail * c.accumulated)
                            .sum();
                        extrapolated_tail = tail / whole.accumulated;
                        break;
                    }
                }
            }
            previous = Some((delta, e));
        }
    }
    // Finished: nothing is left to cancel.
    progress.stage(Stage::Done);
    Ok(ChainTables {
        medium,
        single,
        scattering,
        irradiance,
        mie_quotient,
        order_contributions,
        extrapolated_tail,
    })
}

#[cfg(test)]
mod tests {
    use super::tail_factor;

    /// Σ_{k ≥ 1} Π_{j ≤ k} r(j), summed directly.
    fn direct(r: impl Fn(usize) -> f64) -> f64 {
        let (mut sum, mut product) = (0.0, 1.0);
        for j in 1..100_000 {
            product *= r(j);
            sum += product;
        }
        sum
    }

    #[test]
    fn steady_ratios_give_the_geometric_tail() {
        let r = 0.8;
        assert!((tail_factor([r, r, r]) - r / (1.0 - r)).abs() < 1e-12);
        assert!((tail_factor([f64::INFINITY, f64::INFINITY, r]) - 4.0).abs() < 1e-12);
        assert_eq!(tail_factor([0.9, 0.95, 1.0]), f64::INFINITY);
    }

    #[test]
    fn ratios_rising_geometrically_are_extrapolated_to_their_limit() {
        // r_j = r∞ − d q^j, the last three known (j = −2, −1, 0): about
        // non-absorbing dust at τ 5 in red, stopped at order 12.
        let (limit, d, q) = (0.878_f64, 0.007, 0.7_f64);
        let r = |j: i32| limit - d * q.powi(j);
        let got = tail_factor([r(-2), r(-1), r(0)]);
        let want = direct(|j| r(j as i32));
        assert!((got / want - 1.0).abs() < 1e-9, "{got} vs {want}");
        // The last ratio held would be 5 % short here.
        let held = r(0) / (1.0 - r(0));
        assert!(held < 0.96 * want, "{held} vs {want}");
        // Ratios that rise toward 1 or beyond: no tail to trust.
        assert_eq!(tail_factor([0.96, 0.98, 0.995]), f64::INFINITY);
    }
}
