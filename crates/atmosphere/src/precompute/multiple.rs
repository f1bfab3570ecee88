//! The tables of light scattered more than once: a finished table set's
//! scattering tables less the exact single scattering, texel by texel,
//!
//! M_R = S − S₁,R − K X / p_R,  M_M = S_M' − S₁,M,
//!
//! where S is the scattering table (single Rayleigh and the higher orders
//! ÷ p_R), S_M' the single Mie table (the δ-M beam's excess folded in,
//! without phase), S₁ the exact single scattering without phase, and X
//! the Mie part of orders ≥ 2 ÷ its shape K (`tables::MieQuotient`, where the
//! set has it; K and p_R at the texel's ν). M_R p_R + M_M p_M + K X holds
//! every order ≥ 2 and the single scattering of the δ-M chain's stronger
//! beam beyond the exact one: what evaluation adds
//! to the single scattering it integrates along each ray
//! (`evaluate::single`), the consistent split of Nakajima & Tanaka's TMS
//! correction (L = L_δM − L*₁ + L₁). The excess keeps its Mie form
//! (phase-free, times p_M at lookup): stored as a radiance ÷ p_R, its
//! peak would ask the 14 ν texels to resolve it (1–3° from the sun in a
//! τ 5 storm: 11–17 % low in blue).
//!
//! Derived from any table set (the CPU's, a GPU's read back, a cached
//! one), at the cost of one single-scattering pass.

use super::medium::CpuMedium;
use super::path::ExtinctionEnvelope;
use super::single_scattering::compute_single_scattering;
use super::{scattering_grid, PrecomputeSettings};
use crate::error::{Error, Result};
use crate::params::AtmosphereParameters;
use crate::physics::phase::rayleigh_phase;
use crate::tables::{MieQuotient, MultipleScattering, Table4D, TableSet};
use rayon::prelude::*;

/// Fills each set's `multiple_scattering` from its scattering tables and
/// the exact single scattering of its group (`groups[i]` for `sets[i]`,
/// one geometry: `medium::check_same_geometry`), computed together.
pub fn add_multiple_scattering(
    groups: &[AtmosphereParameters],
    sets: &mut [TableSet],
    settings: &PrecomputeSettings,
) -> Result<()> {
    if groups.len() != sets.len() || groups.is_empty() {
        return Err(Error::invalid(
            "groups",
            format!(
                "{} wavelength groups for {} table sets",
                groups.len(),
                sets.len()
            ),
        ));
    }
    let res = &sets[0].resolution;
    let settings = PrecomputeSettings {
        resolution: *res,
        ..*settings
    };
    // The optical depth is the sets' own (the single scattering below
    // reads it, as the tables' single scattering did).
    let media: Vec<CpuMedium> = groups
        .iter()
        .zip(sets.iter())
        .map(|(p, t)| CpuMedium::with_optical_depth(p, &settings, t.optical_depth.clone()))
        .collect();
    let grid = scattering_grid(&groups[0], res);
    let refs: Vec<&CpuMedium> = media.iter().collect();
    let envelope = ExtinctionEnvelope::of(&groups.iter().collect::<Vec<_>>());
    let single = compute_single_scattering(&refs, &grid, &envelope);
    let nus = super::texel_nus(&grid);
    for (set, exact) in sets.iter_mut().zip(single) {
        let mut rayleigh = difference(&set.scattering, &exact.rayleigh);
        if let Some(q) = &set.mie_quotient {
            leave_out_mie_quotient(&mut rayleigh, q, &nus);
        }
        set.multiple_scattering = Some(MultipleScattering {
            rayleigh,
            mie: difference(&set.single_mie_scattering, &exact.mie),
        });
    }
    Ok(())
}

/// t −= K(ν) X / p_R(ν) at each texel's ν (`nus`), clamped at 0.
fn leave_out_mie_quotient(t: &mut Table4D, q: &MieQuotient, nus: &[f64]) {
    t.data
        .par_chunks_mut(3)
        .zip(q.quotient.data.par_chunks(3))
        .zip(nus.par_iter())
        .for_each(|((o, x), &nu)| {
            let k = (q.shape.at(nu) / rayleigh_phase(nu)).as_vec3();
            for c in 0..3 {
                o[c] = (o[c] - k[c] * x[c]).max(0.0);
            }
        });
}

/// One atmosphere's table set with its multiple-scattering pair added
/// ([`add_multiple_scattering`] for a single group).
pub fn with_multiple_scattering(
    params: &AtmosphereParameters,
    set: TableSet,
    settings: &PrecomputeSettings,
) -> Result<TableSet> {
    let mut sets = [set];
    add_multiple_scattering(std::slice::from_ref(params), &mut sets, settings)?;
    let [set] = sets;
    Ok(set)
}

/// a − b texel by texel, clamped at 0 (f32 rounding where single
/// scattering is all the light).
fn difference(a: &Table4D, b: &Table4D) -> Table4D {
    let mut out = a.clone();
    out.data
        .par_iter_mut()
        .zip(b.data.par_iter())
        .for_each(|(o, &b)| *o = (*o - b).max(0.0));
    out
}
