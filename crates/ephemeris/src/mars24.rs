//! Mars24 (Allison & McEwen 2000, as in NASA GISS's Mars24 notes): Mars'
//! orbit and the sun's position on Mars from a UTC time. Step numbers are
//! those of the reference facts.

use crate::time::UtcTime;
use crate::{zenith_azimuth, SunAtSite};

/// Mars' equatorial and polar radii (IAU), km, for planetographic latitude.
const EQUATORIAL_RADIUS_KM: f64 = 3396.19;
const POLAR_RADIUS_KM: f64 = 3376.20;
/// Semi-major axis of Mars' orbit, AU.
pub const MEAN_DISTANCE_AU: f64 = 1.523_679;

/// Mars' orbit and clocks at an instant (Mars24 steps 1–11).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarsOrbit {
    pub julian_date_tt: f64,
    /// Δt = JD_TT − 2451545.0, days.
    pub delta_t_days: f64,
    /// Mean anomaly, degrees.
    pub mean_anomaly: f64,
    /// Angle of the fictitious mean sun, degrees.
    pub alpha_fms: f64,
    /// Perturbers, degrees.
    pub pbs: f64,
    /// Equation of center ν − M, degrees.
    pub equation_of_center: f64,
    /// Areocentric solar longitude Ls, degrees in [0, 360).
    pub ls: f64,
    /// Equation of time, degrees.
    pub eot: f64,
    /// Mars sol date.
    pub msd: f64,
    /// Coordinated Mars time (mean solar time at 0° longitude), hours.
    pub mtc: f64,
    /// Subsolar longitude, degrees west, [0, 360).
    pub subsolar_longitude_west: f64,
    /// Planetographic latitude of the subsolar point, degrees.
    pub subsolar_latitude: f64,
    /// Heliocentric distance, AU.
    pub distance_au: f64,
}

fn sin_d(x: f64) -> f64 {
    x.to_radians().sin()
}

fn cos_d(x: f64) -> f64 {
    x.to_radians().cos()
}

impl MarsOrbit {
    pub fn at(t: &UtcTime) -> Self {
        let jd_tt = t.julian_date_tt();
        let dt = jd_tt - 2_451_545.0;
        // 1–2. Mean anomaly and the fictitious mean sun.
        let m = (19.3871 + 0.524_020_73 * dt).rem_euclid(360.0);
        let alpha = (270.3871 + 0.524_038_496 * dt).rem_euclid(360.0);
        // 3. Perturbers.
        const A: [f64; 7] = [0.0071, 0.0057, 0.0039, 0.0037, 0.0021, 0.0020, 0.0018];
        const TAU: [f64; 7] = [2.2353, 2.7543, 1.1177, 15.7866, 2.1354, 2.4694, 32.8493];
        const PHI: [f64; 7] = [49.409, 168.173, 191.837, 21.736, 15.704, 95.528, 49.095];
        let pbs: f64 = (0..7)
            .map(|i| A[i] * cos_d(0.985_626 * dt / TAU[i] + PHI[i]))
            .sum();
        // 4. Equation of center.
        let eoc = (10.691 + 3.0e-7 * dt) * sin_d(m)
            + 0.623 * sin_d(2.0 * m)
            + 0.050 * sin_d(3.0 * m)
            + 0.005 * sin_d(4.0 * m)
            + 0.0005 * sin_d(5.0 * m)
            + pbs;
        // 5. Solar longitude.
        let ls = (alpha + eoc).rem_euclid(360.0);
        // 6. Equation of time.
        let eot = 2.861 * sin_d(2.0 * ls) - 0.071 * sin_d(4.0 * ls) + 0.002 * sin_d(6.0 * ls) - eoc;
        // 7. Mars sol date and coordinated Mars time.
        let msd = (jd_tt - 2_451_549.5) / 1.027_491_251_7 + 44_796.0 - 0.000_962_6;
        let mtc = (24.0 * msd).rem_euclid(24.0);
        // 9–11. Subsolar point and distance.
        let subsolar_longitude_west = (15.0 * mtc + eot + 180.0).rem_euclid(360.0);
        let subsolar_latitude = (0.42565 * sin_d(ls)).asin().to_degrees() + 0.25 * sin_d(ls);
        let distance_au = 1.523_679_34
            * (1.004_36
                - 0.093_09 * cos_d(m)
                - 0.004_336 * cos_d(2.0 * m)
                - 0.000_31 * cos_d(3.0 * m)
                - 0.000_03 * cos_d(4.0 * m));
        MarsOrbit {
            julian_date_tt: jd_tt,
            delta_t_days: dt,
            mean_anomaly: m,
            alpha_fms: alpha,
            pbs,
            equation_of_center: eoc,
            ls,
            eot,
            msd,
            mtc,
            subsolar_longitude_west,
            subsolar_latitude,
            distance_au,
        }
    }

    /// Local mean solar time at `east_longitude` (degrees), hours (step 8).
    pub fn lmst(&self, east_longitude: f64) -> f64 {
        let west = (360.0 - east_longitude).rem_euclid(360.0);
        (self.mtc - west / 15.0).rem_euclid(24.0)
    }

    /// Local true solar time, hours (step 8).
    pub fn ltst(&self, east_longitude: f64) -> f64 {
        (self.lmst(east_longitude) + self.eot / 15.0).rem_euclid(24.0)
    }

    /// The sun seen from a site (planetocentric latitude, east longitude),
    /// step 12 with the planetographic latitude of the site.
    pub fn sun_at(&self, latitude: f64, east_longitude: f64) -> SunAtSite {
        let hour_angle = 15.0 * (self.ltst(east_longitude) - 12.0);
        zenith_azimuth(
            self.subsolar_latitude,
            planetographic_latitude(latitude),
            hour_angle,
        )
    }

    /// Solar irradiance relative to that at the mean distance: (a / r)².
    pub fn irradiance_factor(&self) -> f64 {
        (MEAN_DISTANCE_AU / self.distance_au).powi(2)
    }
}

/// Planetographic from planetocentric latitude on the Mars ellipsoid.
pub fn planetographic_latitude(planetocentric: f64) -> f64 {
    if planetocentric.abs() >= 90.0 {
        return planetocentric;
    }
    let k = (EQUATORIAL_RADIUS_KM / POLAR_RADIUS_KM).powi(2);
    (planetocentric.to_radians().tan() * k).atan().to_degrees()
}
