//! Sky radiance, aerial perspective, irradiance and transmittance from the
//! tables (Bruneton 2017 `GetSkyRadiance`, `GetSkyRadianceToPoint`,
//! `GetSunAndSkyIrradiance`).

use super::{AtmosphereModel, LOG_FLOOR};
use crate::physics::phase::rayleigh_phase;
use crate::tables::lookup::{
    irradiance, transmittance_along_ray, transmittance_to_sun,
    transmittance_to_top_atmosphere_boundary,
};
use crate::tables::parameterization::sun_across;
use glam::DVec3;

/// In-scattered radiance (W m⁻² sr⁻¹ nm⁻¹) and transmittance of a segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SkySample {
    pub radiance: DVec3,
    pub transmittance: DVec3,
}

/// Half-width in μ of the band around the horizon where aerial perspective
/// is interpolated between a ray just above and one just below it. Inside
/// it, the table's split at the horizon makes the difference of two lookups
/// unreliable (Bruneton 2017 issue #26, the horizon seam); Bruneton 2008
/// interpolated the same way.
pub const HORIZON_BAND_MU: f64 = 0.004;

/// Extra height (m) given to segments lifted above the ground sphere.
pub const LIFT_MARGIN_M: f64 = 1.0;

/// Deepest dip below the ground sphere that is treated as terrain, as a
/// fraction of the atmosphere's thickness (30 km on Earth, 40 km on Mars:
/// deeper than any valley; deeper segments pass through the planet).
pub const MAX_LIFT_FRACTION: f64 = 0.5;

/// A ray that starts inside (or on) the atmosphere: radius, cosines, and
/// the camera position after moving it to the top boundary if it was outside.
struct RayInAtmosphere {
    r: f64,
    mu: f64,
    mu_s: f64,
    nu: f64,
    /// The sun's component across the ray's vertical plane
    /// (`parameterization::sun_across`), the same all along the ray.
    across: f64,
    /// Distance the camera was moved forward to enter the atmosphere, m.
    entry_m: f64,
}

impl AtmosphereModel {
    /// Radiance of the sun disc at the top of the atmosphere.
    pub fn solar_radiance(&self) -> DVec3 {
        self.params.solar_radiance()
    }

    /// Transmittance from radius r along zenith cosine μ to the top
    /// boundary; 0 for rays that meet the ground (the light is blocked).
    pub fn transmittance_to_top(&self, r: f64, mu: f64) -> DVec3 {
        let shell = self.params.shell();
        let r = shell.clamp_radius(r);
        if shell.ray_intersects_ground(r, mu) {
            return DVec3::ZERO;
        }
        transmittance_to_top_atmosphere_boundary(&self.tables.optical_depth, &self.tgrid, r, mu)
    }

    /// Transmittance of sunlight to radius r, including the part of the sun
    /// disc hidden below the horizon.
    pub fn transmittance_to_sun(&self, r: f64, mu_s: f64) -> DVec3 {
        let r = self.params.shell().clamp_radius(r);
        transmittance_to_sun(
            &self.tables.optical_depth,
            &self.tgrid,
            self.params.sun_angular_radius_rad,
            r,
            mu_s,
        )
    }

    /// Moves a camera outside the atmosphere to where its ray enters it;
    /// `None` if the ray misses the atmosphere. A camera below the ground
    /// sphere (terrain below the datum) is placed on it, straight up.
    fn enter(&self, camera: DVec3, view: DVec3, sun: DVec3) -> Option<RayInAtmosphere> {
        let top = self.params.top_radius_m;
        let bottom = self.params.bottom_radius_m;
        let r0 = camera.length();
        let camera = if r0 < bottom && r0 > 0.0 {
            camera * (bottom / r0)
        } else {
            camera
        };
        let mut r = camera.length();
        let mut rmu = camera.dot(view);
        let mut entry_m = 0.0;
        if r > top {
            // top² − (distance of closest approach)², the latter from
            // |camera × view|: r²μ² − r² + top² cancels catastrophically
            // for far cameras (at 1e22 m r² swamps top²).
            let disc = top * top - camera.cross(view).length_squared();
            if disc < 0.0 || rmu >= 0.0 {
                return None;
            }
            let d = -rmu - disc.sqrt();
            if d <= 0.0 {
                return None;
            }
            r = top;
            rmu = -disc.sqrt();
            entry_m = d;
        }
        let cam = camera + view * entry_m;
        Some(RayInAtmosphere {
            r,
            mu: (rmu / r).clamp(-1.0, 1.0),
            mu_s: (cam.dot(sun) / r).clamp(-1.0, 1.0),
            nu: view.dot(sun).clamp(-1.0, 1.0),
            across: sun_across(cam / r, view, sun),
            entry_m,
        })
    }

    /// Whether single scattering is integrated along each ray
    /// (`evaluate::single`) rather than read from the tables: where the
    /// tables hold the light scattered more than once on its own.
    pub fn integrates_single_scattering(&self) -> bool {
        self.tables.multiple_scattering.is_some()
    }

    /// The model reading single scattering from the classic tables, as
    /// the GPU's pass does: 5–10× faster per query on the CPU, and 20–60 %
    /// wrong in twilight (`tables::TableSet::multiple_scattering` dropped).
    pub fn classic(mut self) -> Self {
        self.tables.multiple_scattering = None;
        self
    }

    /// The scattering tables at a geometry, without phase functions:
    /// [Rayleigh + multiple / p_R, single Mie, 0], or those of multiple
    /// scattering alone where single scattering is integrated, with the
    /// Mie part of orders ≥ 2 ÷ its shape third (`tables::MieQuotient`; 0
    /// where the set has none).
    fn combined_scattering(
        &self,
        r: f64,
        mu: f64,
        mu_s: f64,
        nu: f64,
        across: f64,
        ground: bool,
    ) -> [DVec3; 3] {
        let rm = self.sgrid.r_mu_weights(r, mu, ground);
        let sn = self.sgrid.mu_s_nu_weights_across(mu, mu_s, nu, across);
        let geometric = crate::tables::grid::shadow_weight(mu_s);
        let sample = |t: &crate::tables::Table4D| {
            if ground || rm.fr == 0.0 {
                return t.sample_in_mu_s_nu(&rm, &sn, LOG_FLOOR, geometric);
            }
            // Sky rays: radiance falls about exponentially with altitude.
            let lo = t.sample_in_mu_s_nu(
                &crate::tables::grid::RMuWeights { fr: 0.0, ..rm },
                &sn,
                LOG_FLOOR,
                geometric,
            );
            let hi = t.sample_in_mu_s_nu(
                &crate::tables::grid::RMuWeights {
                    ir: rm.ir + 1,
                    fr: 0.0,
                    ..rm
                },
                &sn,
                LOG_FLOOR,
                geometric,
            );
            let g = |a: f64, b: f64| {
                ((a + LOG_FLOOR).ln() * (1.0 - rm.fr) + (b + LOG_FLOOR).ln() * rm.fr).exp()
                    - LOG_FLOOR
            };
            DVec3::new(g(lo.x, hi.x), g(lo.y, hi.y), g(lo.z, hi.z)).max(DVec3::ZERO)
        };
        match &self.tables.multiple_scattering {
            Some(m) => [
                sample(&m.rayleigh),
                sample(&m.mie),
                self.tables
                    .mie_quotient
                    .as_ref()
                    .map_or(DVec3::ZERO, |t| sample(&t.quotient)),
            ],
            None => [
                sample(&self.tables.scattering),
                sample(&self.tables.single_mie_scattering),
                DVec3::ZERO,
            ],
        }
    }

    /// Single scattering along (r, μ) over [0, d] where it is integrated
    /// per ray, else 0 (the tables hold it).
    fn integrated_single(&self, r: f64, mu: f64, mu_s: f64, nu: f64, d: f64) -> DVec3 {
        if self.integrates_single_scattering() {
            self.single_scattering(r, mu, mu_s, nu, d)
        } else {
            DVec3::ZERO
        }
    }

    /// [`Self::combined_scattering`]'s parts times their phases at ν.
    fn apply_phases(&self, [s, m, x]: [DVec3; 3], nu: f64) -> DVec3 {
        let apart = match &self.tables.mie_quotient {
            Some(q) if x != DVec3::ZERO => x * q.shape.at(nu),
            _ => DVec3::ZERO,
        };
        s * rayleigh_phase(nu) + m * self.params.mie_phase(nu) + apart
    }

    /// Sky radiance along the ray from `camera` in direction `view` until it
    /// leaves the atmosphere or meets the ground sphere, excluding the sun
    /// disc and light reflected at the end point; transmittance of that
    /// segment (0 where the ray meets the ground).
    pub fn sky_radiance(&self, camera: DVec3, view: DVec3, sun: DVec3) -> SkySample {
        let view = view.normalize();
        let sun = sun.normalize();
        let Some(ray) = self.enter(camera, view, sun) else {
            return SkySample {
                radiance: DVec3::ZERO,
                transmittance: DVec3::ONE,
            };
        };
        let shell = self.params.shell();
        let ground = shell.ray_intersects_ground(ray.r, ray.mu);
        let transmittance = if ground {
            DVec3::ZERO
        } else {
            self.transmittance_to_top(ray.r, ray.mu)
        };
        let s = self.combined_scattering(ray.r, ray.mu, ray.mu_s, ray.nu, ray.across, ground);
        let d = shell.distance_to_nearest_boundary(ray.r, ray.mu, ground);
        SkySample {
            radiance: self.apply_phases(s, ray.nu)
                + self.integrated_single(ray.r, ray.mu, ray.mu_s, ray.nu, d),
            transmittance,
        }
    }

    /// In-scattering and transmittance of the segment (r, μ) → distance d:
    /// the tables' part as the difference of two lookups (the paper's
    /// rough-terrain correction, section 5.2), single scattering over
    /// [0, d] itself where it is integrated.
    fn scattering_to_distance(
        &self,
        r: f64,
        mu: f64,
        mu_s: f64,
        nu: f64,
        across: f64,
        d: f64,
    ) -> (DVec3, DVec3) {
        let shell = self.params.shell();
        let ground = shell.ray_intersects_ground(r, mu);
        // Nothing beyond the ground is seen.
        let d = if ground {
            d.min(shell.distance_to_bottom_boundary(r, mu))
        } else {
            d
        };
        let t = transmittance_along_ray(&self.tables.optical_depth, &self.tgrid, r, mu, d, ground);
        let near = self.combined_scattering(r, mu, mu_s, nu, across, ground);
        let (r_p, mu_p) = shell.point_along_ray(r, mu, d);
        let r_p = shell.clamp_radius(r_p);
        let mu_s_p = ((r * mu_s + d * nu) / r_p).clamp(-1.0, 1.0);
        let far = self.combined_scattering(r_p, mu_p, mu_s_p, nu, across, ground);
        let parts = [0, 1, 2].map(|i| (near[i] - t * far[i]).max(DVec3::ZERO));
        let single = self.integrated_single(r, mu, mu_s, nu, d);
        (self.apply_phases(parts, nu) + single, t)
    }

    /// In-scattering and transmittance of the segment from `camera` along
    /// unit `view` over `dist` metres, lifted above the ground if needed.
    fn segment(&self, camera: DVec3, view: DVec3, dist: f64, sun: DVec3) -> (DVec3, DVec3) {
        let camera = self.lift_above_ground(camera, view, dist);
        match self.enter(camera, view, sun) {
            Some(ray) if dist > ray.entry_m => self.scattering_to_distance(
                ray.r,
                ray.mu,
                ray.mu_s,
                ray.nu,
                ray.across,
                dist - ray.entry_m,
            ),
            _ => (DVec3::ZERO, DVec3::ONE),
        }
    }

    /// Sky radiance between `camera` and `point` (aerial perspective):
    /// in-scattered radiance of the segment and its transmittance. Works for
    /// points above or below the ground sphere (terrain).
    pub fn sky_radiance_to_point(&self, camera: DVec3, point: DVec3, sun: DVec3) -> SkySample {
        let sun = sun.normalize();
        let to_point = point - camera;
        let dist = to_point.length();
        let nothing = SkySample {
            radiance: DVec3::ZERO,
            transmittance: DVec3::ONE,
        };
        if dist == 0.0 {
            return nothing;
        }
        let view = to_point / dist;
        let start = self.lift_above_ground(camera, view, dist);
        let Some(ray) = self.enter(start, view, sun) else {
            return nothing;
        };
        if dist <= ray.entry_m {
            return nothing;
        }
        let origin = start + view * ray.entry_m;
        let d = dist - ray.entry_m;
        let mu_h = self.params.shell().mu_horizon(ray.r);
        let (radiance, transmittance) = if (ray.mu - mu_h).abs() < HORIZON_BAND_MU {
            // Interpolate between the rays at the band's edges, in the
            // vertical plane of the view; each is lifted where it dips below
            // the ground sphere.
            let up = origin / ray.r;
            let horizontal = (view - up * view.dot(up))
                .try_normalize()
                .unwrap_or_else(|| up.any_orthonormal_vector());
            let toward = |mu: f64| horizontal * (1.0 - mu * mu).max(0.0).sqrt() + up * mu;
            let (mu_lo, mu_hi) = (mu_h - HORIZON_BAND_MU, mu_h + HORIZON_BAND_MU);
            let (l0, t0) = self.segment(origin, toward(mu_lo), d, sun);
            let (l1, t1) = self.segment(origin, toward(mu_hi), d, sun);
            let f = (ray.mu - mu_lo) / (mu_hi - mu_lo);
            (l0.lerp(l1, f), t0.lerp(t1, f))
        } else {
            self.scattering_to_distance(ray.r, ray.mu, ray.mu_s, ray.nu, ray.across, d)
        };
        SkySample {
            radiance,
            transmittance,
        }
    }

    /// Translates a segment whose lowest point lies below the ground sphere
    /// by at most [`MAX_LIFT_FRACTION`] of the atmosphere's thickness
    /// (terrain below the datum: valleys, craters) so that its lowest point
    /// is on the sphere. The tables know no air below the sphere; this keeps
    /// the segment's length and direction, hence its haze, instead of cutting
    /// it at the sphere, and is continuous as terrain crosses the datum.
    /// Deeper dips are lines through the planet and are left alone (blocked).
    /// Returns the translated start of the segment `camera + [0, dist]·view`.
    fn lift_above_ground(&self, camera: DVec3, view: DVec3, dist: f64) -> DVec3 {
        let t_min = (-camera.dot(view)).min(dist).max(0.0);
        let lowest = camera + view * t_min;
        let r_min = lowest.length();
        let bottom = self.params.bottom_radius_m;
        let max_dip = MAX_LIFT_FRACTION * (self.params.top_radius_m - bottom);
        if r_min >= bottom || r_min == 0.0 || bottom - r_min > max_dip {
            return camera;
        }
        // A small margin keeps a lifted tangent ray clearly above the ground
        // (on the sky side of the table's horizon split).
        camera + lowest / r_min * (bottom - r_min + LIFT_MARGIN_M)
    }

    /// Sun and sky irradiance (W m⁻² nm⁻¹) on a surface at `point` with
    /// `normal`. The sky part scales the horizontal-surface table by
    /// (1 + n·z)/2 (Bruneton's approximation for tilted surfaces).
    pub fn sun_and_sky_irradiance(
        &self,
        point: DVec3,
        normal: DVec3,
        sun: DVec3,
    ) -> (DVec3, DVec3) {
        let sun = sun.normalize();
        let normal = normal.normalize();
        let r = point.length();
        let up = point / r;
        let mu_s = up.dot(sun).clamp(-1.0, 1.0);
        let rc = self.params.shell().clamp_radius(r);
        let sky = irradiance(&self.tables.irradiance, &self.igrid, rc, mu_s)
            * (0.5 * (1.0 + normal.dot(up)));
        let sun_e = self.params.solar_irradiance
            * self.transmittance_to_sun(rc, mu_s)
            * normal.dot(sun).max(0.0);
        (sun_e, sky)
    }

    /// Transmittance of the straight segment a → b; the part outside the
    /// atmosphere is transparent. A segment dipping slightly below the
    /// ground sphere (terrain) is lifted as in [`Self::sky_radiance_to_point`];
    /// one through the planet is blocked (0).
    pub fn transmittance_between(&self, a: DVec3, b: DVec3) -> DVec3 {
        let shell = self.params.shell();
        let to_b = b - a;
        let dist = to_b.length();
        if dist == 0.0 {
            return DVec3::ONE;
        }
        let view = to_b / dist;
        let a = self.lift_above_ground(a, view, dist);
        let Some(ray) = self.enter(a, view, DVec3::Z) else {
            return DVec3::ONE;
        };
        let ground = shell.ray_intersects_ground(ray.r, ray.mu);
        let mut d = dist - ray.entry_m;
        if d <= 0.0 {
            return DVec3::ONE;
        }
        if ground && d > shell.distance_to_bottom_boundary(ray.r, ray.mu) * (1.0 + 1e-9) + 1e-3 {
            return DVec3::ZERO;
        }
        if !ground {
            d = d.min(shell.distance_to_top_boundary(ray.r, ray.mu));
        }
        transmittance_along_ray(
            &self.tables.optical_depth,
            &self.tgrid,
            ray.r,
            ray.mu,
            d,
            ground,
        )
    }
}
