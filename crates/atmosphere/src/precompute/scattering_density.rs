//! Scattering density of order n (Bruneton 2017 `ComputeScatteringDensity`,
//! paper eq. 9), split into per-scatterer parts:
//!
//! J(y, v) = β_R ρ_R(h) F_R(y, v) + β_M ρ_M(h) ⊙ F_M(y, v),
//! F_X(y, v) = ∫_{4π} L_{n−1}(y, ω) p_X(v·ω) dω,
//!
//! where L_{n−1} is the radiance of the previous order arriving at y
//! (including light of order n−2 reflected by the ground). Tabulating F
//! instead of J keeps the exponential densities out of the interpolation:
//! the next order multiplies them back in exactly at its quadrature nodes.
//!
//! # How the sphere integral is done
//!
//! At a table point (r, μs) the incoming field L is sampled on `polar`
//! zenith-angle cells × `azimuth` azimuths measured from the sun's vertical
//! plane, where it is mirror-symmetric, and expanded in a cosine series in
//! azimuth, L(θ_k, φ) = Σ_m a_km cos mφ. Because the phase function depends
//! only on the azimuth difference, the convolution is diagonal in m:
//!
//! F(μ_v, φ_v) = Σ_m cos(mφ_v) Σ_k a_km B_km(μ_v),
//! B_km(μ_v) = ∫_{cell k} dμ ∫₀^{2π} p(μ_v μ + √(1−μ_v²)√(1−μ²) cos ψ) cos mψ dψ.
//!
//! The kernels B are integrated finely once (polar sub-samples and a
//! periodic trapezoid in ψ), so a forward lobe much narrower than a cell is
//! integrated exactly against the band-limited L rather than point-sampled
//! (Bruneton evaluates p at 16 × 32 directions only, which under-resolves a
//! dusty Mars's forward peak). Energy: with L ≡ 1, F = Σ_k B_k0 = ∫ p dω.

use super::irradiance::compute_direct_irradiance;
use super::phase_convolution::PhaseConvolution;
use super::radiance::PreviousOrder;
use crate::params::AtmosphereParameters;
use crate::physics::phase::{rayleigh_phase, PhaseArgument};
use crate::tables::grid::RMuWeights;
use crate::tables::lookup::{irradiance, transmittance_along_ray};
use crate::tables::parameterization::{
    cos_azimuth_from_unit, IrradianceGrid, ScatteringGrid, TransmittanceGrid,
};
use crate::tables::{Table2D, Table4DChannels};
use glam::{DVec3, Vec4};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Sampling of the sphere integral of the scattering density.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct DensityQuadrature {
    /// Zenith-angle cells of the incoming field (Bruneton: 16). 128 here:
    /// the cells must be as narrow as the δ-M truncation angle, and the
    /// narrower the truncation, the more of Martian dust's forward peak the
    /// orders ≥ 2 keep. At 32 (5.6° cells) the truncated part (8–22 %) left
    /// the aureole of a low sun 6–17 % dark in blue; at 64 `mars` by day
    /// was 2.2 / 6.3 % (p95 / max) against the truth, at 128 0.9 / 3.5 %
    /// (the resolution study's eleventh round).
    pub polar: usize,
    /// Azimuths of the incoming field over 2π, even (Bruneton: 32). 128
    /// here: a low sun's aureole is narrow in azimuth, and at 64 the
    /// density of a dusty sky 2° up, 120° from a sun 85° was +1.3–4.0 %
    /// (Rayleigh part) and +0.8–8.9 % (Mie part) at its texels against a
    /// brute-force sphere integral, within ±1.1 % at 128 (`density_study`;
    /// the resolution study's eighth round). 256 would take `mars-dusty`'s
    /// horizon toward a sun 85° closer (its aerial perspective 7.6 → 5.9 %,
    /// the thirteenth round), but the GPU's density field would then pass
    /// a 128 MiB storage binding.
    pub azimuth: usize,
    /// Sub-samples per polar cell when integrating the phase kernels.
    pub kernel_polar_subsamples: usize,
    /// Trapezoid intervals over ψ ∈ [0, π] when integrating the kernels
    /// (at least 4 per azimuthal mode).
    pub kernel_azimuth_samples: usize,
}

impl Default for DensityQuadrature {
    fn default() -> Self {
        DensityQuadrature {
            polar: 128,
            azimuth: 128,
            kernel_polar_subsamples: 4,
            kernel_azimuth_samples: 256,
        }
    }
}

impl DensityQuadrature {
    /// 16 × 32 cells, 1/16 of the default's work: for comparisons of one
    /// implementation with another (GPU against CPU, table files), where
    /// both sides run the same quadrature and its accuracy is not the point.
    pub fn coarse() -> Self {
        DensityQuadrature {
            polar: 16,
            azimuth: 32,
            ..DensityQuadrature::default()
        }
    }

    /// The δ-M truncation angle θ_c (radians) for this quadrature and an
    /// aerosol column of vertical scattering optical depth `tau`: 1.25
    /// polar cells (π / polar) up to τ = 1, widening to
    /// [`THICK_COLUMN_TRUNCATION_RAD`] at τ = 2 and beyond. Below a cell
    /// the grid does not resolve a phase function's peak, so a thin column
    /// is truncated as narrowly as the cells allow; over the many orders of
    /// a thick column a wider truncation is the more robust, and that is an
    /// angle, not a number of cells. Measured against the truth
    /// (`docs/validation/resolution-study.md`): at 64 × 64 cells (third
    /// round), on `mars` (τ 0.5) 0.75, 1, 1.25, 1.5 and 2 cells gave p95 /
    /// max by day 4.7 / 7.7, 3.9 / 9.1, 3.6 / 7.6, 4.5 / 6.1 and 9.5 / 11.2
    /// %, and at τ 2 and 5 2 cells (5.6°) beat 1.25 under a low sun (3.6 /
    /// 10.5 against 11.8 / 14.7 %) and by day in the storm; at 128 × 128
    /// (eleventh round) 1.25 cells (1.8°) took `mars` by day from 2.2 / 6.3
    /// to 0.9 / 3.5 %, while τ 2 at 2 cells of 128 (2.8°) went from 6.6 to
    /// 13.7 % at most.
    pub fn truncation_angle(&self, tau: f64) -> f64 {
        let thin = 1.25 * PI / self.polar as f64;
        let thick = THICK_COLUMN_TRUNCATION_RAD.max(thin);
        thin + (thick - thin) * (tau - 1.0).clamp(0.0, 1.0)
    }
}

/// The δ-M truncation angle (radians) of an aerosol column of scattering
/// optical depth 2 and more: π / 32 (5.6°), two polar cells of the
/// 64-cell quadrature the thick cases were first measured at
/// ([`DensityQuadrature::truncation_angle`]).
pub const THICK_COLUMN_TRUNCATION_RAD: f64 = PI / 32.0;

/// Phase kernels B_km(μ_v) at the density's view zenith angles
/// (`ScatteringGrid::density_texel_mu`, θ_v = π i / (n − 1), the same at
/// every radius): per k, m, four values (Rayleigh, Mie per channel); and
/// the shape the order-2 density's Mie part is stored divided by. Exact at
/// every texel, nothing interpolated between views: n views of the
/// table's μ axis (128: 17 MB a wavelength group at 128 × 128 cells) are
/// fewer than a grid fine enough to interpolate a 1.8° truncated peak
/// (0.29 % at 4 nodes a cell of 128, 513 nodes, 67 MB).
pub struct PhaseKernels {
    polar: usize,
    modes: usize,
    views: usize,
    data: Vec<[f32; 4]>,
    mie_shape: PhaseConvolution,
}

impl PhaseKernels {
    /// The kernels of `params` at `views` view zenith angles: the
    /// density's μ texels (`TableResolution::scattering_mu`).
    pub fn compute(params: &AtmosphereParameters, q: &DensityQuadrature, views: usize) -> Self {
        Self::compute_groups(&[params], q, views)
            .pop()
            .expect("one group")
    }

    /// The kernels of each wavelength group (only the aerosol phase
    /// functions differ), sharing the quadrature's angles and the
    /// phase-table positions between groups.
    pub fn compute_groups(
        groups: &[&AtmosphereParameters],
        q: &DensityQuadrature,
        views: usize,
    ) -> Vec<Self> {
        assert!(views >= 2, "the kernels need the zenith and the nadir");
        if groups.is_empty() {
            return Vec::new(); // (every group's kernels were cached)
        }
        let polar = q.polar;
        let modes = q.azimuth / 2;
        let n_psi = q.kernel_azimuth_samples;
        let sub = q.kernel_polar_subsamples;
        // (cos ψ, weight): ×2, the integral over [π, 2π] mirrors [0, π].
        let psi: Vec<(f64, f64)> = (0..=n_psi)
            .map(|j| {
                let w = if j == 0 || j == n_psi { 0.5 } else { 1.0 };
                let p = PI * j as f64 / n_psi as f64;
                (p.cos(), 2.0 * w * PI / n_psi as f64)
            })
            .collect();
        let cos_m_psi: Vec<f64> = (0..=n_psi)
            .flat_map(|j| {
                let p = PI * j as f64 / n_psi as f64;
                (0..modes).map(move |m| (m as f64 * p).cos())
            })
            .collect();
        let per_view = polar * modes;
        let n_groups = groups.len();
        // The same phase function in every channel needs one Mie kernel.
        let grey_mie: Vec<bool> = groups
            .iter()
            .map(|p| {
                p.mie
                    .as_ref()
                    .is_none_or(|m| m.phase.is_channel_independent())
            })
            .collect();
        // Columns of the integrand: Rayleigh, then each group's Mie
        // channels (one where they are all the same).
        let mut first_column = Vec::with_capacity(n_groups);
        let mut columns = 1;
        for &grey in &grey_mie {
            first_column.push(columns);
            columns += if grey { 1 } else { 3 };
        }
        // [view][group][k · modes + m]
        let mut data = vec![[0.0f32; 4]; views * n_groups * per_view];
        data.par_chunks_mut(n_groups * per_view)
            .enumerate()
            .for_each(|(i, out)| {
                let theta_v = PI * i as f64 / (views - 1) as f64;
                let (mu_v, sin_v) = (theta_v.cos(), theta_v.sin().max(0.0));
                // The weighted integrand at every ψ summed over the cell's
                // sub-samples, then its cosine transform (linear, so one
                // transform per cell serves all sub-samples):
                // acc[m][c] = Σ_j cos(mψ_j) Σ_s p_c(ν_sj) w_j dμ.
                let mut integrand = vec![0.0f64; psi.len() * columns];
                let mut acc = vec![0.0f64; modes * columns];
                for k in 0..polar {
                    let mu_hi = (PI * k as f64 / polar as f64).cos();
                    let mu_lo = (PI * (k + 1) as f64 / polar as f64).cos();
                    let dmu = (mu_hi - mu_lo) / sub as f64;
                    integrand.fill(0.0);
                    for s in 0..sub {
                        let mu = mu_lo + (s as f64 + 0.5) * dmu;
                        let sin_i = (1.0 - mu * mu).max(0.0).sqrt();
                        for (p, &(cos_psi, w)) in integrand.chunks_exact_mut(columns).zip(&psi) {
                            let nu = (mu_v * mu + sin_v * sin_i * cos_psi).clamp(-1.0, 1.0);
                            let arg = PhaseArgument::new(nu);
                            p[0] += rayleigh_phase(nu) * w * dmu;
                            for (g, params) in groups.iter().enumerate() {
                                let pm = params.mie_phase_linear_at(&arg) * (w * dmu);
                                let c = first_column[g];
                                p[c] += pm.x;
                                if !grey_mie[g] {
                                    p[c + 1] += pm.y;
                                    p[c + 2] += pm.z;
                                }
                            }
                        }
                    }
                    acc.fill(0.0);
                    for (p, c) in integrand
                        .chunks_exact(columns)
                        .zip(cos_m_psi.chunks_exact(modes))
                    {
                        for (a, &c) in acc.chunks_exact_mut(columns).zip(c) {
                            for (a, &p) in a.iter_mut().zip(p) {
                                *a += c * p;
                            }
                        }
                    }
                    for g in 0..n_groups {
                        let c = first_column[g];
                        for m in 0..modes {
                            let a = &acc[m * columns..(m + 1) * columns];
                            let mie = if grey_mie[g] {
                                [a[c]; 3]
                            } else {
                                [a[c], a[c + 1], a[c + 2]]
                            };
                            out[g * per_view + k * modes + m] =
                                [a[0], mie[0], mie[1], mie[2]].map(|x| x as f32);
                        }
                    }
                }
            });
        let view_blocks: Vec<&[[f32; 4]]> = data.chunks(per_view).collect();
        (0..n_groups)
            .map(|g| PhaseKernels {
                polar,
                modes,
                views,
                mie_shape: PhaseConvolution::mie_shape(groups[g]),
                data: view_blocks
                    .iter()
                    .skip(g)
                    .step_by(n_groups)
                    .flat_map(|b| b.iter().copied())
                    .collect(),
            })
            .collect()
    }

    /// ∫ p dω as the kernels integrate it (Σ_k B_k0) at view `i`:
    /// (Rayleigh, Mie per channel); 1 for an exact integration.
    pub fn energy(&self, i: usize) -> [f64; 4] {
        let mut e = [0.0; 4];
        for k in 0..self.polar {
            let b = self.view(i)[k * self.modes];
            for c in 0..4 {
                e[c] += b[c] as f64;
            }
        }
        e
    }

    /// All kernels, indexed [(i · polar + k) · modes + m] for view i:
    /// (Rayleigh, Mie per channel) (what the GPU uploads).
    pub fn data(&self) -> &[[f32; 4]] {
        &self.data
    }

    /// p ⊛ p of the group's aerosol phase
    /// (`PhaseConvolution::mie_shape`): what the order-2 density's Mie
    /// part is divided by.
    pub fn mie_shape(&self) -> &PhaseConvolution {
        &self.mie_shape
    }

    /// What the GPU uploads after [`Self::data`]: the Mie shape's values
    /// (rgb, 0) on its angles.
    pub fn mie_shape_data(&self) -> Vec<[f32; 4]> {
        self.mie_shape
            .values()
            .iter()
            .map(|v| [v.x as f32, v.y as f32, v.z as f32, 0.0])
            .collect()
    }

    /// (polar cells, azimuthal modes, views).
    pub fn shape(&self) -> (usize, usize, usize) {
        (self.polar, self.modes, self.views)
    }

    fn view(&self, i: usize) -> &[[f32; 4]] {
        let n = self.polar * self.modes;
        &self.data[i * n..(i + 1) * n]
    }
}

/// Where the ground's irradiance of order n−2 comes from.
pub enum GroundIrradiance<'a> {
    /// Order 2: direct sunlight, computed from the transmittance table.
    Direct,
    /// Order > 2: the indirect irradiance of order n−2.
    Table(&'a Table2D),
}

/// F_R and F_M of one order, interleaved per texel: F_R rgb of each
/// wavelength group in turn, then F_M rgb of each, W m⁻² sr⁻¹ nm⁻¹
/// (radiance convolved with a normalised phase function). On the
/// scattering grid's r, μs and ν texels, with its own μ axis
/// (`ScatteringGrid::density_texel_mu`, even in angle).
///
/// Order 2's F_M is stored ÷ p ⊛ p of the chain's aerosol phase at each
/// texel's ν, `mie_shape` (per group), and multiplied back at the ν of the
/// ray that reads it: lit by single scattering, it is about p ⊛ p, whose
/// peak its 14 ν texels cannot follow (interpolated as it is, +5–19 % 95–
/// 150° from a sun 85° on `mars`; ÷ p ⊛ p, −1.9…0 %: the resolution
/// study's eighth round). Later orders are lit by broader fields, where
/// the division would put 1 / (p ⊛ p)'s peak between the texels instead.
pub struct ScatteringDensity {
    pub table: Table4DChannels,
    /// Each group's aerosol shape (the radiance's Mie part is kept ÷ it,
    /// `multiple_scattering::compute_multiple_scattering`).
    pub mie_shape: Vec<PhaseConvolution>,
    /// Whether F_M is stored ÷ `mie_shape` (order 2).
    pub mie_divided: bool,
}

impl ScatteringDensity {
    /// The texel's ν: cos of the angle between the view (zenith cosine
    /// `mu_v`) and the sun (`mu_s`) at the azimuth cosine `cos_phi`.
    pub fn texel_nu(mu_v: f64, mu_s: f64, cos_phi: f64) -> f64 {
        let s = ((1.0 - mu_v * mu_v) * (1.0 - mu_s * mu_s)).max(0.0).sqrt();
        (mu_v * mu_s + s * cos_phi).clamp(-1.0, 1.0)
    }
}

/// An incoming polar cell of the density's sphere integral at one radius.
struct IncomingCell {
    mu_i: f64,
    sin_i: f64,
    rm: RMuWeights,
    /// The distance (m) to the ground and each group's transmittance to it,
    /// for cells that see the ground.
    ground: Option<(f64, Vec<DVec3>)>,
}

/// One wavelength group's inputs to [`compute_scattering_density`].
pub struct DensityGroup<'a> {
    pub params: &'a AtmosphereParameters,
    pub kernels: &'a PhaseKernels,
    pub optical_depth: &'a Table2D,
    pub previous: PreviousOrder<'a>,
    pub ground: GroundIrradiance<'a>,
}

/// The scattering density of every wavelength group (one atmosphere, see
/// `medium::check_same_geometry`): the incoming directions, their table
/// weights and the kernels' azimuth series are shared.
pub fn compute_scattering_density(
    groups: &[DensityGroup],
    grid: &ScatteringGrid,
    q: &DensityQuadrature,
) -> ScatteringDensity {
    let n_groups = groups.len();
    let [_, n_mu, n_mus, n_nu] = grid.dims;
    // The kernels of view i are read at μ texel i.
    assert!(
        groups.iter().all(|g| g.kernels.views == n_mu),
        "phase kernels computed for another μ axis"
    );
    let tgrid = TransmittanceGrid { shell: grid.shell };
    let igrid = IrradianceGrid { shell: grid.shell };
    let polar = q.polar;
    let modes = q.azimuth / 2;
    let dphi = 2.0 * PI / q.azimuth as f64;
    let bottom = groups[0].params.bottom_radius_m;
    let channels = 6 * n_groups;
    // Order 2 (lit by single scattering) is stored ÷ p ⊛ p.
    let shaped = matches!(groups[0].previous, PreviousOrder::Single { .. });
    let mie_shape: Vec<PhaseConvolution> =
        groups.iter().map(|g| g.kernels.mie_shape.clone()).collect();
    let mut table = Table4DChannels::new(grid.dims, channels);
    // cos(mφ_l) of the incoming azimuths, shared by all table points.
    let half_az = q.azimuth / 2;
    let cos_in: Vec<f64> = (0..half_az)
        .flat_map(|l| {
            let phi = (l as f64 + 0.5) * dphi;
            (0..modes).map(move |m| (m as f64 * phi).cos())
        })
        .collect();
    let cos_phi_in: Vec<f64> = (0..half_az)
        .map(|l| ((l as f64 + 0.5) * dphi).cos())
        .collect();
    // cos(mφ) of each ν texel, [inu][m], the same at every table point:
    // each texel's own azimuth (not recovered from its ν, which loses it
    // near 0 and π in f32), by the Chebyshev recurrence.
    let mut cos_m = vec![0.0f32; n_nu * modes];
    let cos_phi_nu: Vec<f64> = (0..n_nu)
        .map(|inu| cos_azimuth_from_unit(inu as f64 / (n_nu - 1) as f64))
        .collect();
    for (cos_m, &cos_phi) in cos_m.chunks_exact_mut(modes).zip(&cos_phi_nu) {
        let (mut c0, mut c1) = (1.0, cos_phi);
        for c in cos_m.iter_mut() {
            *c = c0 as f32;
            (c0, c1) = (c1, 2.0 * cos_phi * c1 - c0);
        }
    }
    let block = channels * n_mu * n_mus * n_nu;
    table
        .data
        .par_chunks_mut(block)
        .enumerate()
        .for_each(|(ir, f_block)| {
            let r = grid.texel_r(ir);
            // What depends on the incoming polar cell only: its direction,
            // its (r, μ) table weights and, for cells that see the ground,
            // the distance to it and each group's transmittance there.
            let cells: Vec<IncomingCell> = (0..polar)
                .map(|k| {
                    let th = PI * (k as f64 + 0.5) / polar as f64;
                    let (mu_i, sin_i) = (th.cos(), th.sin());
                    let hits_ground = grid.shell.ray_intersects_ground(r, mu_i);
                    let ground = hits_ground.then(|| {
                        let d = grid.shell.distance_to_bottom_boundary(r, mu_i);
                        let t = groups
                            .iter()
                            .map(|g| {
                                transmittance_along_ray(g.optical_depth, &tgrid, r, mu_i, d, true)
                            })
                            .collect();
                        (d, t)
                    });
                    IncomingCell {
                        mu_i,
                        sin_i,
                        rm: grid.r_mu_weights(r, mu_i, hits_ground),
                        ground,
                    }
                })
                .collect();
            // The incoming field's cosine series [group][k · modes + m],
            // (0, rgb) per entry to match the kernels' (Rayleigh, Mie rgb).
            let mut a = vec![Vec4::ZERO; n_groups * polar * modes];
            let mut a64 = vec![DVec3::ZERO; modes];
            let mut g_r = vec![Vec4::ZERO; modes];
            let mut g_m = vec![Vec4::ZERO; modes];
            let mut azimuths = vec![(0.0, grid.mu_s_nu_weights(1.0, 1.0, 1.0), 0.0); half_az];
            for imus in 0..n_mus {
                let mu_s = grid.texel_mu_s(imus);
                let sin_s = (1.0 - mu_s * mu_s).max(0.0).sqrt();
                for (k, cell) in cells.iter().enumerate() {
                    // Each incoming azimuth's ν, table weights and the
                    // sun's zenith cosine at the ground point it sees.
                    for (l, az) in azimuths.iter_mut().enumerate() {
                        let nu_i = cell.sin_i * cos_phi_in[l] * sin_s + cell.mu_i * mu_s;
                        *az = (
                            nu_i,
                            grid.mu_s_nu_weights(cell.mu_i, mu_s, nu_i),
                            cell.ground.as_ref().map_or(0.0, |(d, _)| {
                                ((r * mu_s + d * nu_i) / bottom).clamp(-1.0, 1.0)
                            }),
                        );
                    }
                    for (g, grp) in groups.iter().enumerate() {
                        a64.fill(DVec3::ZERO);
                        for (l, &(nu_i, sn, mu_s_g)) in azimuths.iter().enumerate() {
                            let mut li = grp
                                .previous
                                .radiance_at(grp.params, &cell.rm, &sn, mu_s, nu_i);
                            if let Some((_, t)) = &cell.ground {
                                let e = match grp.ground {
                                    GroundIrradiance::Direct => compute_direct_irradiance(
                                        grp.params,
                                        grp.optical_depth,
                                        bottom,
                                        mu_s_g,
                                    ),
                                    GroundIrradiance::Table(tab) => {
                                        irradiance(tab, &igrid, bottom, mu_s_g)
                                    }
                                };
                                li += t[g] * (grp.params.ground_albedo / PI) * e;
                            }
                            // Both mirror halves: a_0 = mean, a_m = 2·mean(L cos mφ).
                            let base = 2.0 / q.azimuth as f64;
                            let c = &cos_in[l * modes..(l + 1) * modes];
                            a64[0] += li * base;
                            for m in 1..modes {
                                a64[m] += li * (2.0 * base * c[m]);
                            }
                        }
                        let a = &mut a[(g * polar + k) * modes..(g * polar + k + 1) * modes];
                        for (a, v) in a.iter_mut().zip(&a64) {
                            *a = Vec4::new(0.0, v.x as f32, v.y as f32, v.z as f32);
                        }
                    }
                }
                for imu in 0..n_mu {
                    let mu_v = grid.density_texel_mu(imu);
                    for (g, grp) in groups.iter().enumerate() {
                        let kernels = grp.kernels.view(imu);
                        let a = &a[g * polar * modes..(g + 1) * polar * modes];
                        g_r.fill(Vec4::ZERO);
                        g_m.fill(Vec4::ZERO);
                        // Lanes 1–3 carry the channels: (0, a) · B_R
                        // and (0, a) ⊙ (B_R, B_M rgb).
                        for (b, a) in kernels.chunks_exact(modes).zip(a.chunks_exact(modes)) {
                            for (((gr, gm), b), a) in g_r.iter_mut().zip(&mut g_m).zip(b).zip(a) {
                                let b = Vec4::from_array(*b);
                                *gr += *a * b.x;
                                *gm += *a * b;
                            }
                        }
                        for (inu, cos_m) in cos_m.chunks_exact(modes).enumerate() {
                            let mut fr = Vec4::ZERO;
                            let mut fm = Vec4::ZERO;
                            for ((gr, gm), &c) in g_r.iter().zip(&g_m).zip(cos_m) {
                                fr += *gr * c;
                                fm += *gm * c;
                            }
                            let (fr, mut fm) = (fr.max(Vec4::ZERO), fm.max(Vec4::ZERO));
                            if shaped {
                                let nu = ScatteringDensity::texel_nu(mu_v, mu_s, cos_phi_nu[inu]);
                                let k = mie_shape[g].at(nu).as_vec3();
                                fm /= Vec4::new(1.0, k.x, k.y, k.z);
                            }
                            let o = channels * ((imu * n_mus + imus) * n_nu + inu) + 3 * g;
                            f_block[o..o + 3].copy_from_slice(&[fr.y, fr.z, fr.w]);
                            let o = o + 3 * n_groups;
                            f_block[o..o + 3].copy_from_slice(&[fm.y, fm.z, fm.w]);
                        }
                    }
                }
            }
        });
    ScatteringDensity {
        table,
        mie_shape,
        mie_divided: shaped,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::presets::preset;

    /// The density reads the kernels of view i at its μ texel i: the two
    /// must be the same angle, θ_v = π i / (n − 1), at every radius.
    #[test]
    fn kernel_views_are_the_density_texels() {
        let mars = preset("mars").unwrap();
        let q = DensityQuadrature::coarse();
        let res = crate::tables::TableResolution::small();
        let grid = crate::precompute::scattering_grid(&mars, &res);
        let n = grid.dims[1];
        let kernels = PhaseKernels::compute(&mars, &q, n);
        assert_eq!(kernels.shape().2, n);
        for i in 0..n {
            let theta_v = PI * i as f64 / (n - 1) as f64;
            let texel = grid.density_texel_mu(i).clamp(-1.0, 1.0).acos();
            assert!(
                (texel - theta_v).abs() < 1e-9,
                "μ texel {i}: {texel} rad, kernel view {theta_v} rad"
            );
        }
    }
}
