//! Multiple scattering of order n (Bruneton 2017
//! `ComputeMultipleScattering`, paper eq. 8):
//!
//! L_n(x, v) = ∫₀ᵈ T(x, y) J_n(y, v) dt,  J_n = β_R ρ_R F_R + β_M ρ_M ⊙ F_M,
//!
//! with ν constant along the ray and μs varying. Nodes, transmittance,
//! densities and the (r, μ) interpolation are per ray: at each node the
//! density is interpolated in (r, μ) once and weighted by the node's
//! factors, into a (μs, ν) slice of J's three channels per group that
//! every texel of the row reads with its own (μs, ν) weights (one lookup
//! for all wavelength groups: they lie side by side).
//!
//! The Mie part is looked up apart: its radiance ÷ K(ν), K = p ⊛ p
//! (`ScatteringDensity::mie_shape`), is kept as a table of its own
//! (`tables::MieQuotient`). Order 2's density holds F_M ÷ K already, so
//! there L₂ = ∫ T β_R ρ_R F_R dt + K(ν) ⊙ ∫ T β_M ρ_M (F_M / K) dt.

use super::medium::{compute_rows, CpuMedium};
use super::path::{trace_path, ExtinctionEnvelope, PathNode};
use super::scattering_density::ScatteringDensity;
use crate::evaluate::LOG_FLOOR;
use crate::tables::grid::{shadow_weight, MuSNuWeights, RMuWeights};
use crate::tables::parameterization::ScatteringGrid;
use crate::tables::Table4D;

struct Node {
    t: f64,
    r: f64,
    mu: f64,
    rm: RMuWeights,
}

/// Radiance of order n on the scattering grid for each wavelength group,
/// W m⁻² sr⁻¹ nm⁻¹, and its Mie part's radiance ÷ K at each texel's ν
/// per group (W m⁻² sr⁻¹ nm⁻¹ · sr): smoother in ν than the radiance, so
/// a table of it read × K at a ray's own ν needs no ν texels across the
/// aerosol's peaks (`tables::MieQuotient`). Rays are cut by `envelope`
/// (`path::scattering_segments`).
pub fn compute_multiple_scattering(
    media: &[CpuMedium],
    grid: &ScatteringGrid,
    density: &ScatteringDensity,
    envelope: &ExtinctionEnvelope,
) -> (Vec<Table4D>, Vec<Table4D>) {
    let groups = media.len();
    let [_, n_mu, n_mus, n_nu] = grid.dims;
    let row = 3 * n_mus * n_nu;
    let mu_s_values: Vec<f64> = (0..n_mus).map(|i| grid.texel_mu_s(i)).collect();
    // Each (μs, ν) texel's μs, the same in every row.
    let mu_s_row: Vec<f64> = mu_s_values
        .iter()
        .flat_map(|&mu_s| std::iter::repeat_n(mu_s, n_nu))
        .collect();
    let mut tables = compute_rows(grid.dims, 2 * groups, |i, rows| {
        let r = grid.texel_r(i / n_mu);
        let (mu, ground) = grid.texel_mu(r, i % n_mu);
        let d = grid.shell.distance_to_nearest_boundary(r, mu, ground);
        let mut path: Vec<PathNode> = Vec::new();
        let segs = media[0].scattering_segments(envelope, r, mu, d);
        // Per node: T(x, y) w β_R ρ_R and T(x, y) w β_M ρ_M of each
        // group's channels, [node][group · 3 + channel].
        let mut c_r: Vec<f32> = Vec::new();
        let mut c_m: Vec<f32> = Vec::new();
        let mut nodes: Vec<Node> = Vec::new();
        for (g, m) in media.iter().enumerate() {
            trace_path(&m.params, &m.quad, r, mu, &segs, &mut path);
            if g == 0 {
                nodes = path
                    .iter()
                    .map(|n| Node {
                        t: n.t,
                        r: n.r,
                        mu: n.mu,
                        rm: grid.density_r_mu_weights(n.r, n.mu),
                    })
                    .collect();
                c_r = vec![0.0; nodes.len() * 3 * groups];
                c_m = vec![0.0; nodes.len() * 3 * groups];
            }
            let beta_r = m.params.rayleigh_scattering_per_m();
            let beta_m = m.params.mie_scattering_per_m();
            for (j, n) in path.iter().enumerate() {
                let w = n.transmittance() * n.weight;
                let o = 3 * (j * groups + g);
                c_r[o..o + 3]
                    .copy_from_slice(&(w * beta_r * n.rayleigh_density).as_vec3().to_array());
                c_m[o..o + 3].copy_from_slice(&(w * beta_m * n.mie_density).as_vec3().to_array());
            }
        }
        // Node by node: the weighted density's (r, μ) slice at the node,
        // then every (μs, ν) texel's lookup in it (a quarter of the taps
        // of a 4D lookup, and a half of the channels, per texel).
        let nu_values: Vec<f64> = mu_s_values
            .iter()
            .flat_map(|&mu_s| (0..n_nu).map(move |inu| grid.texel_nu(inu, mu, mu_s)))
            .collect();
        // The sun's component across the ray's vertical plane, the same
        // at every node (`parameterization::sun_azimuth`).
        let across_values: Vec<f64> = mu_s_values
            .iter()
            .flat_map(|&mu_s| (0..n_nu).map(move |inu| grid.texel_sun_across(inu, mu_s)))
            .collect();
        let texels = n_mus * n_nu;
        // The density's Mie part apart from the rest: each part is looked
        // up alone, and the two joined at the ray's ν at the end.
        let mut parts = [
            Part::new(texels * 3 * groups),
            Part::new(texels * 3 * groups),
        ];
        // One lookup's ln J, every group's channels.
        let mut ln_acc = vec![0.0f32; 3 * groups];
        let mut scratch = vec![0.0f32; 6 * groups];
        // The sun zenith cosine at the node, and the (μs, ν) units there.
        let mut mu_s_t = vec![0.0; texels];
        let (mut x_mu_s, mut x_nu) = (vec![0.0; texels], vec![0.0; texels]);
        for (j, n) in nodes.iter().enumerate() {
            let c = 3 * groups * j..3 * groups * (j + 1);
            let [whole, mie] = &mut parts;
            weighted_slice_into(
                density,
                &n.rm,
                &c_r[c.clone()],
                &c_m[c],
                &mut scratch,
                &mut whole.slice,
                &mut mie.slice,
            );
            let inv_r = 1.0 / n.r;
            for ((m, &mu_s), &nu) in mu_s_t.iter_mut().zip(&mu_s_row).zip(&nu_values) {
                *m = ((r * mu_s + n.t * nu) * inv_r).clamp(-1.0, 1.0);
            }
            grid.units_from_mu_s_nu(
                n.mu,
                &mu_s_t,
                &nu_values,
                &across_values,
                &mut x_mu_s,
                &mut x_nu,
            );
            // Each texel's lookup blends linear and geometric (μs, ν)
            // interpolation by the sun's height there
            // (`Table4D::sample_in_mu_s_nu`); ln J only if some need it.
            // The weights once per texel, for every part.
            let mut logged = [false; 2];
            for (t, ((&xs, &xn), &mu_s)) in x_mu_s.iter().zip(&x_nu).zip(&mu_s_t).enumerate() {
                let sn = grid.mu_s_nu_weights_from_units(xs, xn);
                let g = shadow_weight(mu_s) as f32;
                let o = 3 * groups * t..3 * groups * (t + 1);
                for (part, logged) in parts.iter_mut().zip(&mut logged) {
                    let l = &mut part.l[o.clone()];
                    if g < 1.0 {
                        add_bilinear(&part.slice, n_nu, &sn, 1.0 - g, l);
                    }
                    if g > 0.0 {
                        if !*logged {
                            to_log(&part.slice, &mut part.ln_slice);
                            *logged = true;
                        }
                        add_geometric(&part.ln_slice, n_nu, &sn, g, &mut ln_acc, l);
                    }
                }
            }
        }
        // The Mie part joined to the rest at each texel's ν (constant
        // along the ray), and kept ÷ K: order 2's was looked up ÷ K.
        let [whole, mie] = &mut parts;
        for ((l, lm), &nu) in whole
            .l
            .chunks_exact_mut(3 * groups)
            .zip(mie.l.chunks_exact_mut(3 * groups))
            .zip(&nu_values)
        {
            let shapes = &density.mie_shape;
            for ((l, lm), shape) in l
                .chunks_exact_mut(3)
                .zip(lm.chunks_exact_mut(3))
                .zip(shapes)
            {
                let k = shape.at(nu).as_vec3().to_array();
                for c in 0..3 {
                    if density.mie_divided {
                        l[c] += lm[c] * k[c];
                    } else {
                        l[c] += lm[c];
                        lm[c] /= k[c];
                    }
                }
            }
        }
        // [texel][group][channel] → rows [table][texel][channel]: the
        // radiance (tables 0..groups), then the Mie quotient.
        for (t, part) in parts.iter().enumerate() {
            for (texel, l) in part.l.chunks_exact(3 * groups).enumerate() {
                for (g, l) in l.chunks_exact(3).enumerate() {
                    let o = (t * groups + g) * row + 3 * texel;
                    rows[o..o + 3].copy_from_slice(l);
                }
            }
        }
    });
    let quotients = tables.split_off(groups);
    (tables, quotients)
}

/// One part of the density looked up along a ray: its weighted slice at
/// the node, that slice's logarithm, and every texel's sum so far.
struct Part {
    slice: Vec<f32>,
    ln_slice: Vec<f32>,
    l: Vec<f32>,
}

impl Part {
    fn new(len: usize) -> Self {
        Part {
            slice: vec![0.0; len],
            ln_slice: vec![0.0; len],
            l: vec![0.0; len],
        }
    }
}

/// The density at a node, weighted by the node's factors, as two (μs, ν)
/// slices: slice[texel][group · 3 + channel] = Σ over the four (r, μ) taps
/// of w · c_R F_R, and slice_m the same of c_M F_M, with `c_r` and `c_m`
/// the node's factors in the density's channel order (both overwritten). A
/// texel's contribution is then a bilinear lookup in the slice: its
/// (μs, ν) weights are the only per-texel work. `scratch` holds one tap's
/// weighted factors (2 · `c_r.len()` values; the caller's, so that the
/// per-node call allocates nothing).
fn weighted_slice_into(
    density: &ScatteringDensity,
    rm: &RMuWeights,
    c_r: &[f32],
    c_m: &[f32],
    scratch: &mut [f32],
    slice: &mut [f32],
    slice_m: &mut [f32],
) {
    let table = &density.table;
    let [_, n_mu, n_mus, n_nu] = table.dims;
    let k = table.channels;
    let half = k / 2;
    let len = n_mus * n_nu * k;
    slice.fill(0.0);
    slice_m.fill(0.0);
    let (fr, fmu) = (rm.fr as f32, rm.fmu as f32);
    let (wc_r, wc_m) = scratch[..2 * half].split_at_mut(half);
    for (dr, wr) in [(0, 1.0 - fr), (1, fr)] {
        for (dm, wm) in [(0, 1.0 - fmu), (1, fmu)] {
            let w = wr * wm;
            // Also skips NaN weights: never a row past the edge.
            if w.is_nan() || w == 0.0 {
                continue;
            }
            for i in 0..half {
                (wc_r[i], wc_m[i]) = (w * c_r[i], w * c_m[i]);
            }
            let o = ((rm.ir + dr) * n_mu + rm.imu + dm) * len;
            let rows = table.data[o..o + len].chunks_exact(k);
            let outs = slice
                .chunks_exact_mut(half)
                .zip(slice_m.chunks_exact_mut(half));
            for ((out, out_m), f) in outs.zip(rows) {
                let (f_r, f_m) = f.split_at(half);
                for i in 0..half {
                    out[i] += wc_r[i] * f_r[i];
                    out_m[i] += wc_m[i] * f_m[i];
                }
            }
        }
    }
}

/// ln(J + floor) of a [`weighted_slice_into`] slice into `ln_slice`: the
/// lookups in it are geometric in (μs, ν) (the floor is `LOG_FLOOR`).
fn to_log(slice: &[f32], ln_slice: &mut [f32]) {
    let floor = LOG_FLOOR as f32;
    for (l, v) in ln_slice.iter_mut().zip(slice) {
        *l = (v.max(0.0) + floor).ln();
    }
}

/// Adds `scale` times the geometric (μs, ν) lookup of a [`to_log`] slice
/// (`acc.len()` channels per texel, `n_nu` texels per μs) to `acc`: exp of
/// the bilinear ln J ([`add_bilinear`] of the logarithms into `ln`, the
/// caller's scratch of `acc.len()` values), less the floor (as
/// `Table4D::sample_in_mu_s_nu`: the density falls about exponentially
/// with both across the terminator).
#[inline]
fn add_geometric(
    ln_slice: &[f32],
    n_nu: usize,
    sn: &MuSNuWeights,
    scale: f32,
    ln: &mut [f32],
    acc: &mut [f32],
) {
    ln.fill(0.0);
    add_bilinear(ln_slice, n_nu, sn, 1.0, ln);
    // As in `Table4D::sample_in_mu_s_nu`: a lookup of zeros is 0, not
    // exp(ln floor) − floor's rounding (it would add a vanishing but
    // never-converging order to a vacuum).
    let floor = LOG_FLOOR as f32;
    for (a, l) in acc.iter_mut().zip(ln.iter()) {
        let v = l.exp();
        if v > floor * 1.0001 {
            *a += scale * (v - floor);
        }
    }
}

/// Adds `scale` times the bilinear (μs, ν) lookup of a
/// [`weighted_slice_into`] slice (`acc.len()` channels per texel, `n_nu`
/// texels per μs) to `acc`.
#[inline]
fn add_bilinear(slice: &[f32], n_nu: usize, sn: &MuSNuWeights, scale: f32, acc: &mut [f32]) {
    let k = acc.len();
    let (fmus, fnu) = (sn.fmus as f32, sn.fnu as f32);
    for (ds, ws) in [(0, 1.0 - fmus), (1, fmus)] {
        if ws.is_nan() || ws == 0.0 {
            continue;
        }
        let ws = ws * scale;
        let t0 = ((sn.imus + ds) * n_nu + sn.inu) * k;
        if fnu == 0.0 {
            for (a, v) in acc.iter_mut().zip(&slice[t0..t0 + k]) {
                *a += ws * v;
            }
        } else {
            let (v0, v1) = slice[t0..t0 + 2 * k].split_at(k);
            let (w0, w1) = (ws * (1.0 - fnu), ws * fnu);
            for ((a, v0), v1) in acc.iter_mut().zip(v0).zip(v1) {
                *a += w0 * v0 + w1 * v1;
            }
        }
    }
}
