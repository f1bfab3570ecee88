//! An atmosphere ready for the CPU kernels: its parameters, optical-depth
//! table and scattering quadrature. The kernels take a slice of media, the
//! wavelength groups of one atmosphere, and share between them all that
//! does not depend on wavelength (ray nodes, table weights, phase-function
//! arguments): a 15-wavelength precomputation costs much less than five
//! 3-wavelength ones.

use super::quadrature::RayQuadrature;
use super::{transmittance, PrecomputeSettings};
use crate::error::{Error, Result};
use crate::params::AtmosphereParameters;
use crate::tables::{Table2D, Table4D};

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
        CpuMedium {
            params: params.clone(),
            optical_depth: transmittance::compute_optical_depth_table(
                params,
                &t_quad,
                &settings.resolution,
            ),
            quad: RayQuadrature::new(params, settings.scattering_gauss_order),
        }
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

/// Splits rows laid out [row][group][texels of the row] into one table per
/// group.
pub(crate) fn split_rows(buffer: &[f32], groups: usize, dims: [usize; 4]) -> Vec<Table4D> {
    let row = 3 * dims[2] * dims[3];
    (0..groups)
        .map(|g| {
            let mut t = Table4D::new(dims);
            for (i, out) in t.data.chunks_mut(row).enumerate() {
                let o = (i * groups + g) * row;
                out.copy_from_slice(&buffer[o..o + row]);
            }
            t
        })
        .collect()
}
