//! Bruneton 2017's precomputed luminance: the groups' scattering and
//! irradiance tables folded, texel by texel, into linear sRGB (D65) with
//! each group's colour-matching weights, so that a renderer reads three
//! channels and pays what it pays for a three-wavelength atmosphere.
//!
//! A table entry of group g at its wavelengths λ_k maps to sRGB by
//! M_g = S · [W(λ_k)] / ∫ȳ, with W the CIE 1931 weights of λ_k's bin and S
//! the XYZ → linear sRGB matrix (IEC 61966-2-1), so that a spectrum of 1 W
//! m⁻² sr⁻¹ nm⁻¹ at every wavelength has Y = 1. What cannot be folded stays
//! at three representative wavelengths, 680, 550 and 440 nm (as Bruneton
//! does): the transmittance (applied to surface colours and the sun), and
//! the aerosol phase function applied at lookup. The sun's own colour is
//! folded the same way. The error this makes against full spectral
//! integration is measured in `tests/spectral.rs`.

use super::SpectralModel;
use crate::evaluate::AtmosphereModel;
use crate::physics::color::{apply, XYZ_TO_LINEAR_SRGB};
use crate::tables::TableSet;
use glam::DVec3;

/// The 3 × 3 matrices from each group's channels to linear sRGB (a
/// wavelength repeated to pad the last group is counted once).
pub fn group_matrices(model: &SpectralModel) -> Vec<[[f64; 3]; 3]> {
    let n = model.weights.len();
    let norm: f64 = model.weights.iter().map(|w| w[1]).sum();
    let mut seen = vec![false; n];
    model
        .atmosphere
        .wavelengths_nm
        .groups()
        .iter()
        .map(|c| {
            let mut m = [[0.0; 3]; 3];
            for (k, &i) in c.iter().enumerate() {
                if std::mem::replace(&mut seen[i], true) {
                    continue;
                }
                let rgb = apply(&XYZ_TO_LINEAR_SRGB, model.weights[i].map(|w| w / norm));
                for (row, v) in m.iter_mut().zip(rgb) {
                    row[k] = v;
                }
            }
            m
        })
        .collect()
}

/// Σ_g M_g · table_g, texel by texel (RGB-interleaved f32 data).
fn fold(tables: &[&[f32]], matrices: &[[[f64; 3]; 3]]) -> Vec<f32> {
    let len = tables[0].len();
    let mut out = vec![0f32; len];
    for (t, m) in tables.iter().zip(matrices) {
        for (o, v) in out.chunks_exact_mut(3).zip(t.chunks_exact(3)) {
            for c in 0..3 {
                o[c] +=
                    (m[c][0] * v[0] as f64 + m[c][1] * v[1] as f64 + m[c][2] * v[2] as f64) as f32;
            }
        }
    }
    out
}

/// Optical depths at `wavelength_nm`, per texel: power-law (log–log)
/// interpolation between the two grid wavelengths around it (exact for
/// Rayleigh's λ⁻⁴).
fn optical_depth_at(model: &SpectralModel, wavelength_nm: f64) -> Vec<f32> {
    let w = &model.atmosphere.wavelengths_nm;
    let j = w
        .partition_point(|&x| x < wavelength_nm)
        .clamp(1, w.len() - 1);
    let channel = |i: usize| {
        let g = i / 3;
        let k = w
            .group(g)
            .iter()
            .position(|&x| x == i)
            .expect("in its group");
        (g, k)
    };
    let t = (wavelength_nm / w[j - 1]).ln() / (w[j] / w[j - 1]).ln();
    let (a, b) = (channel(j - 1), channel(j));
    let (ta, tb) = (
        &model.groups[a.0].tables.optical_depth.data,
        &model.groups[b.0].tables.optical_depth.data,
    );
    (0..ta.len() / 3)
        .map(|p| {
            let (x, y) = (ta[3 * p + a.1] as f64, tb[3 * p + b.1] as f64);
            if x > 0.0 && y > 0.0 {
                (x.ln() * (1.0 - t) + y.ln() * t).exp() as f32
            } else {
                (x * (1.0 - t) + y * t) as f32
            }
        })
        .collect()
}

/// The precomputed-luminance model of `model`: linear sRGB tables, the
/// representative atmosphere's parameters with the sun's sRGB irradiance.
pub fn luminance_model(model: &SpectralModel) -> AtmosphereModel {
    let m = group_matrices(model);
    let data = |f: &dyn Fn(&TableSet) -> &[f32]| {
        let tables: Vec<&[f32]> = model.groups.iter().map(|g| f(&g.tables)).collect();
        fold(&tables, &m)
    };
    let first = &model.groups[0].tables;
    let mut tables = first.clone();
    tables.scattering.data = data(&|t| &t.scattering.data);
    tables.single_mie_scattering.data = data(&|t| &t.single_mie_scattering.data);
    // Single scattering integrated per ray would need every group's own
    // coefficients and optical depth, not the representative's: the
    // folded model reads the classic tables.
    tables.multiple_scattering = None;
    tables.mie_quotient = None;
    tables.irradiance.data = data(&|t| &t.irradiance.data);
    let depths = [680.0, 550.0, 440.0].map(|w| optical_depth_at(model, w));
    for (p, o) in tables.optical_depth.data.chunks_exact_mut(3).enumerate() {
        for c in 0..3 {
            o[c] = depths[c][p];
        }
    }
    let mut params = model.atmosphere.representative.clone();
    params.name = format!("{} (precomputed luminance)", model.atmosphere.name);
    let sun = model.xyz(&model.solar_irradiance());
    params.solar_irradiance = DVec3::from_array(apply(&XYZ_TO_LINEAR_SRGB, sun));
    AtmosphereModel::new(params, tables)
}
