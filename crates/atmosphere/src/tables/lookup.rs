//! Table lookups (Bruneton 2017's `GetTransmittance…`, `GetScattering`,
//! `GetIrradiance`), used by the precomputation of higher orders and by the
//! evaluation. Radii in metres, angles as cosines.

use super::grid::{Bilinear, Table2D, Table4D};
use super::parameterization::{IrradianceGrid, ScatteringGrid, TransmittanceGrid};
use crate::physics::geometry::safe_sqrt;
use glam::DVec3;

/// Optical depth from (r, μ) to the top boundary, from the table (rays
/// below the horizon read the horizon's value: the table has no others).
#[inline]
pub fn optical_depth_to_top_atmosphere_boundary(
    table: &Table2D,
    grid: &TransmittanceGrid,
    r: f64,
    mu: f64,
) -> DVec3 {
    let (x, y) = grid.unit_from_r_mu(r, mu);
    table.sample(x, y)
}

#[inline]
fn exp_neg(v: DVec3) -> DVec3 {
    DVec3::new((-v.x).exp(), (-v.y).exp(), (-v.z).exp())
}

/// Transmittance from (r, μ) to the top boundary, from the optical-depth
/// table.
#[inline]
pub fn transmittance_to_top_atmosphere_boundary(
    table: &Table2D,
    grid: &TransmittanceGrid,
    r: f64,
    mu: f64,
) -> DVec3 {
    exp_neg(optical_depth_to_top_atmosphere_boundary(table, grid, r, mu))
}

/// Transmittance over distance d (m) along (r, μ), from the difference of two
/// optical depths to the top boundary (reversed rays for rays that meet the
/// ground, so neither lookup crosses the ground).
pub fn transmittance_along_ray(
    table: &Table2D,
    grid: &TransmittanceGrid,
    r: f64,
    mu: f64,
    d: f64,
    intersects_ground: bool,
) -> DVec3 {
    let (r_d, mu_d) = grid.shell.point_along_ray(r, mu, d);
    let r_d = grid.shell.clamp_radius(r_d);
    let tau = if intersects_ground {
        optical_depth_to_top_atmosphere_boundary(table, grid, r_d, -mu_d)
            - optical_depth_to_top_atmosphere_boundary(table, grid, r, -mu)
    } else {
        optical_depth_to_top_atmosphere_boundary(table, grid, r, mu)
            - optical_depth_to_top_atmosphere_boundary(table, grid, r_d, mu_d)
    };
    exp_neg(tau.max(DVec3::ZERO))
}

/// Fraction of the sun disc (angular radius α) above the horizon at radius
/// r, for sun zenith cosine μs; Bruneton's smoothstep approximation of the
/// visible area.
#[inline]
pub fn sun_visible_fraction(
    grid: &TransmittanceGrid,
    sun_angular_radius: f64,
    r: f64,
    mu_s: f64,
) -> f64 {
    let sin_theta_h = grid.shell.bottom_radius_m / r;
    let cos_theta_h = -safe_sqrt(1.0 - sin_theta_h * sin_theta_h);
    let e = sin_theta_h * sun_angular_radius;
    smoothstep(-e, e, mu_s - cos_theta_h)
}

/// Transmittance of sunlight to radius r at sun zenith cosine μs, including
/// the fraction of the disc hidden by the planet.
#[inline]
pub fn transmittance_to_sun(
    table: &Table2D,
    grid: &TransmittanceGrid,
    sun_angular_radius: f64,
    r: f64,
    mu_s: f64,
) -> DVec3 {
    transmittance_to_sun_at(
        table,
        &SunLookup::new(table, grid, sun_angular_radius, r, mu_s),
    )
}

/// The geometry of a [`transmittance_to_sun`] lookup: the visible part of
/// the disc and the table weights, the same for every optical-depth table
/// of the grid (every wavelength group).
#[derive(Debug, Clone, Copy)]
pub struct SunLookup {
    visible: f64,
    weights: Bilinear,
}

impl SunLookup {
    #[inline]
    pub fn new(
        table: &Table2D,
        grid: &TransmittanceGrid,
        sun_angular_radius: f64,
        r: f64,
        mu_s: f64,
    ) -> Self {
        let (x, y) = grid.unit_from_r_mu(r, mu_s);
        SunLookup {
            visible: sun_visible_fraction(grid, sun_angular_radius, r, mu_s),
            weights: table.weights(x, y),
        }
    }

    /// The visible fraction of the sun's disc, or `None` if it is all
    /// below the horizon.
    #[inline]
    pub fn visible(&self) -> Option<f64> {
        (self.visible > 0.0).then_some(self.visible)
    }

    /// The optical-depth tables' bilinear weights.
    #[inline]
    pub fn weights(&self) -> &Bilinear {
        &self.weights
    }
}

/// [`transmittance_to_sun`] from a prepared lookup.
#[inline]
pub fn transmittance_to_sun_at(table: &Table2D, l: &SunLookup) -> DVec3 {
    if l.visible == 0.0 {
        return DVec3::ZERO;
    }
    exp_neg(table.sample_at(&l.weights)) * l.visible
}

/// A 4D scattering table at (r, μ, μs, ν).
#[inline]
pub fn scattering(
    table: &Table4D,
    grid: &ScatteringGrid,
    r: f64,
    mu: f64,
    mu_s: f64,
    nu: f64,
    intersects_ground: bool,
) -> DVec3 {
    let rm = grid.r_mu_weights(r, mu, intersects_ground);
    let sn = grid.mu_s_nu_weights(mu, mu_s, nu);
    table.sample(&rm, &sn)
}

/// Sky irradiance table at (r, μs).
#[inline]
pub fn irradiance(table: &Table2D, grid: &IrradianceGrid, r: f64, mu_s: f64) -> DVec3 {
    let (x, y) = grid.unit_from_r_mu_s(r, mu_s);
    table.sample(x, y)
}

#[inline]
pub fn smoothstep(e0: f64, e1: f64, x: f64) -> f64 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}
