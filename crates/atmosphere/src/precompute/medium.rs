//! An atmosphere ready for the CPU kernels: its parameters, optical-depth
//! table and scattering quadrature. The kernels take a slice of media, the
//! wavelength groups of one atmosphere, and share between them all that
//! does not depend on wavelength (ray nodes, table weights, phase-function
//! arguments): a 15-wavelength precomputation costs much less than five
//! 3-wavelength ones.

use super::path::{scattering_segments, ExtinctionEnvelope};
use super::quadrature::{RayQuadrature, Segment};
use super::{transmittance, PrecomputeSettings};
use crate::error::{Error, Result};
use crate::params::AtmosphereParameters;
use crate::tables::{Table2D, Table4D};
use rayon::prelude::*;

/// One wavelength group's atmosphere with its optical depth and scattering
/// quadrature.
pub struct CpuMedium {
    pub params: AtmosphereParameters,
    pub optical_depth: Table2D,
    pub(crate) quad: RayQuadrature,
}

impl CpuMedium {
    pub fn new(params: &AtmosphereParameters, settings: &PrecomputeSettings) -> Self {
        let t_quad = RayQuadrature::new(params, settings.transmittance_gauss_order);
        let optical_depth =
            transmittance::compute_optical_depth_table(params, &t_quad, &settings.resolution);
        Self::with_optical_depth(params, settings, optical_depth)
    }

    /// The medium with an optical-depth table computed already (a finished
    /// table set's).
    pub fn with_optical_depth(
        params: &AtmosphereParameters,
        settings: &PrecomputeSettings,
        optical_depth: Table2D,
    ) -> Self {
        CpuMedium {
            params: params.clone(),
            optical_depth,
            quad: RayQuadrature::new(params, settings.scattering_gauss_order),
        }
    }

    /// The pieces of a scattering integral along (r, μ) over [0, d] that
    /// every medium of a chain shares (`path::scattering_segments`).
    pub fn scattering_segments(
        &self,
        envelope: &ExtinctionEnvelope,
        r: f64,
        mu: f64,
        d: f64,
    ) -> Vec<Segment> {
        let mut segs = Vec::new();
        scattering_segments(envelope, &self.params, &self.quad, r, mu, d, &mut segs);
        segs
    }
}

/// Checks that wavelength groups can share their geometry: the same shell,
/// sun and density profiles (only coefficients, phase functions, solar
/// irradiance and ground albedo may differ).
pub fn check_same_geometry(groups: &[AtmosphereParameters]) -> Result<()> {
    let Some(first) = groups.first() else {
        return Err(Error::invalid(
            "groups",
            "no wavelength group to precompute",
        ));
    };
    for g in &groups[1..] {
        let same = g.bottom_radius_m == first.bottom_radius_m
            && g.top_radius_m == first.top_radius_m
            && g.sun_angular_radius_rad == first.sun_angular_radius_rad
            && g.mu_s_min() == first.mu_s_min()
            && g.profiles().eq(first.profiles())
            && g.mie.is_some() == first.mie.is_some();
        if !same {
            return Err(Error::invalid(
                "groups",
                format!(
                    "`{}` and `{}` differ in geometry or density profiles: they cannot be precomputed together",
                    first.name, g.name
                ),
            ));
        }
    }
    Ok(())
}

/// `count` tables of `dims` computed row by row in parallel: `f(i, rows)`
/// fills (r, μ) row i of every table, `rows` laid out [table][texels of the
/// row]. The rows are computed a block at a time and copied into their
/// tables, so that beyond the tables only one block's rows exist (a
/// 15-wavelength table set is hundreds of MB).
pub(crate) fn compute_rows(
    dims: [usize; 4],
    count: usize,
    f: impl Fn(usize, &mut [f32]) + Sync,
) -> Vec<Table4D> {
    let row = 3 * dims[2] * dims[3];
    let n_rows = dims[0] * dims[1];
    let mut tables = vec![Table4D::new(dims); count];
    let block = n_rows.div_ceil(16).max(1);
    let mut buffer = vec![0.0f32; block * count * row];
    for first in (0..n_rows).step_by(block) {
        let rows = block.min(n_rows - first);
        let buffer = &mut buffer[..rows * count * row];
        buffer
            .par_chunks_mut(count * row)
            .enumerate()
            .for_each(|(i, rows)| f(first + i, rows));
        for (i, rows) in buffer.chunks_exact(count * row).enumerate() {
            let o = (first + i) * row;
            for (t, r) in tables.iter_mut().zip(rows.chunks_exact(row)) {
                t.data[o..o + row].copy_from_slice(r);
            }
        }
    }
    tables
}
