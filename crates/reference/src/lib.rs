//! # aresky-reference
//!
//! A Monte Carlo ground truth for aresky's atmospheres (`aresky truth`). It
//! shares only the atmosphere parameters and the physics functions
//! (densities, phase functions, Mie) with the rest of aresky — nothing of
//! the tables, their parameterisation or their evaluation — so it can judge
//! them. Two diagnostics look at the tables' side without entering the
//! estimate: the angle at which the tables truncate the forward peak, to
//! sort out the light scattered only inside it ([`Estimate::peak`]), and
//! the energy balance of a set of tables ([`energy`]).
//!
//! Model: a spherical planet (the ground sphere, Lambertian with the
//! atmosphere's albedo), the atmosphere's Rayleigh, Mie (every phase model)
//! and absorption components, and a point sun of the atmosphere's solar
//! irradiance. Paths are traced from the camera with next-event estimation
//! to the sun at every event ([`paths`]), free flights sampled by spectral
//! MIS over channels with optical depths from Gauss–Legendre pieces
//! ([`medium`]), and batches run until a relative standard error or a time
//! limit ([`estimate`]). Path i of query q uses a generator seeded by
//! (seed, q, i): answers do not depend on the number of threads.

pub mod energy;
pub mod estimate;
pub mod medium;
pub mod paths;
pub mod query;
pub mod sampling;
pub mod validation;

pub use estimate::{Estimate, StopRule};

use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::delta_scaling::truncation_angles;
use aresky_atmosphere::precompute::scattering_density::DensityQuadrature;
use glam::DVec3;
use medium::Medium;
use paths::{PathSample, Start, Tracer, REPORTED_ORDERS};

/// The reference for one atmosphere.
pub struct Reference {
    tracer: Tracer,
}

/// The estimator's version: answers cached under another version (the
/// validation report's truths) are run again. 2: peak-only light and the
/// orders' standard errors.
pub const METHOD_VERSION: u32 = 2;

fn nothing() -> Estimate {
    Estimate {
        mean: DVec3::ZERO,
        standard_error: DVec3::ZERO,
        orders: [DVec3::ZERO; REPORTED_ORDERS],
        orders_standard_error: [DVec3::ZERO; REPORTED_ORDERS],
        peak: DVec3::ZERO,
        largest: DVec3::ZERO,
        paths: 0,
    }
}

impl Reference {
    /// The reference of `params`, its forward peak (for
    /// [`Estimate::peak`]) where default tables truncate it.
    pub fn new(params: AtmosphereParameters) -> Self {
        let theta_c = truncation_angles(&params, &DensityQuadrature::default());
        Self::with_peak_angles(params, theta_c)
    }

    /// … with the forward peak θ < `theta_c` (radians, per channel; 0: no
    /// peak), as tables of another density quadrature truncate it.
    pub fn with_peak_angles(params: AtmosphereParameters, theta_c: DVec3) -> Self {
        let mut tracer = Tracer::new(Medium::new(params));
        tracer.peak_cos = DVec3::select(
            theta_c.cmpgt(DVec3::ZERO),
            theta_c.map(f64::cos),
            DVec3::ONE,
        );
        Reference { tracer }
    }

    /// The forward peak's angle per channel (radians; 0: no peak).
    pub fn peak_angles(&self) -> DVec3 {
        self.tracer
            .peak_cos
            .map(|c| if c < 1.0 { c.acos() } else { 0.0 })
    }

    pub fn params(&self) -> &AtmosphereParameters {
        &self.tracer.medium.params
    }

    fn medium(&self) -> &Medium {
        &self.tracer.medium
    }

    /// A camera below the ground sphere is placed on it (as `aresky
    /// query` does).
    fn lift(&self, camera: DVec3) -> DVec3 {
        let r = camera.length();
        let b = self.medium().bottom_m;
        if r < b && r > 0.0 {
            camera * (b / r)
        } else {
            camera
        }
    }

    /// Radiance (W m⁻² sr⁻¹ nm⁻¹) scattered into the ray from `camera`
    /// along `view` until it leaves the atmosphere or meets the ground, all
    /// orders, without the sun disc or the light of the ray's end point;
    /// and the ray's transmittance (0 if it meets the ground).
    pub fn sky(
        &self,
        camera: DVec3,
        view: DVec3,
        sun: DVec3,
        rule: &StopRule,
        stream: u64,
    ) -> (Estimate, DVec3) {
        self.segment(
            self.lift(camera),
            view.normalize(),
            f64::INFINITY,
            sun,
            rule,
            stream,
        )
    }

    /// The same for the segment from `camera` to `point` (aerial
    /// perspective): in-scattering up to the point, or up to the ground
    /// sphere if the segment meets it first (then transmittance 0).
    pub fn sky_to_point(
        &self,
        camera: DVec3,
        point: DVec3,
        sun: DVec3,
        rule: &StopRule,
        stream: u64,
    ) -> (Estimate, DVec3) {
        let camera = self.lift(camera);
        let to = point - camera;
        let dist = to.length();
        if dist == 0.0 {
            return (nothing(), DVec3::ONE);
        }
        self.segment(camera, to / dist, dist, sun, rule, stream)
    }

    fn segment(
        &self,
        camera: DVec3,
        view: DVec3,
        length_m: f64,
        sun: DVec3,
        rule: &StopRule,
        stream: u64,
    ) -> (Estimate, DVec3) {
        let sun = sun.normalize();
        let m = self.medium();
        let transmittance = m.ray_transmittance(camera, view, length_m);
        let Some((start, moved)) = m.enter(camera, view) else {
            return (nothing(), transmittance);
        };
        let length = length_m - moved;
        if length <= 0.0 {
            return (nothing(), transmittance);
        }
        let start_kind = Start::ViewSegment { length_m: length };
        let e = estimate::estimate(rule, stream, |rng| {
            self.tracer.trace(rng, start, view, sun, start_kind)
        });
        (e, transmittance)
    }

    /// Sun and sky irradiance (W m⁻² nm⁻¹) on a surface at `point` with
    /// `normal`: the sun's from the transmittance, the sky's (all light
    /// from the hemisphere about the normal, the ground's included where
    /// rays meet it) by Monte Carlo.
    pub fn irradiance(
        &self,
        point: DVec3,
        normal: DVec3,
        sun: DVec3,
        rule: &StopRule,
        stream: u64,
    ) -> (DVec3, Estimate) {
        let (sun, normal) = (sun.normalize(), normal.normalize());
        let point = self.lift(point);
        let m = self.medium();
        let p = &m.params;
        let e_sun = p.solar_irradiance * m.sun_transmittance(point, sun) * normal.dot(sun).max(0.0);
        let sky = estimate::estimate(rule, stream, |rng| {
            let d = sampling::cosine_hemisphere(rng, normal);
            // E = ∫ L cos dω: π L for a cosine-sampled direction.
            let Some((start, _)) = m.enter(point, d) else {
                return PathSample::zero();
            };
            let mut s = self.tracer.trace(rng, start, d, sun, Start::Incoming);
            s.scale(std::f64::consts::PI);
            s
        });
        (e_sun, sky)
    }

    /// Transmittance of the straight segment a → b (0 through the planet).
    pub fn transmittance(&self, a: DVec3, b: DVec3) -> DVec3 {
        let to = b - a;
        let dist = to.length();
        if dist == 0.0 {
            return DVec3::ONE;
        }
        self.medium().ray_transmittance(a, to / dist, dist)
    }
}
