//! The sun's position for Earth, NOAA's low-precision algorithm (after Meeus,
//! *Astronomical Algorithms*, ch. 25): about 0.01° in declination, a few
//! seconds in the equation of time, 1950–2050.

use crate::time::UtcTime;
use crate::{zenith_azimuth, SunAtSite};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EarthSun {
    /// Apparent declination of the sun, degrees (= subsolar latitude).
    pub declination: f64,
    /// Equation of time, minutes (true − mean solar time).
    pub equation_of_time_min: f64,
    /// Subsolar longitude, degrees west.
    pub subsolar_longitude_west: f64,
    /// Sun–Earth distance, AU.
    pub distance_au: f64,
    utc_hours: f64,
}

fn rad(x: f64) -> f64 {
    x.to_radians()
}

impl EarthSun {
    pub fn at(t: &UtcTime) -> Self {
        // Meeus uses dynamical time; the ~70 s difference is far below this
        // algorithm's accuracy, but TT is what the formulas expect.
        let jc = (t.julian_date_tt() - 2451545.0) / 36525.0;
        let l0 = (280.46646 + jc * (36000.76983 + jc * 0.0003032)).rem_euclid(360.0);
        let m = 357.52911 + jc * (35999.05029 - 0.0001537 * jc);
        let e = 0.016708634 - jc * (0.000042037 + 0.0000001267 * jc);
        let c = rad(m).sin() * (1.914602 - jc * (0.004817 + 0.000014 * jc))
            + rad(2.0 * m).sin() * (0.019993 - 0.000101 * jc)
            + rad(3.0 * m).sin() * 0.000289;
        let true_longitude = l0 + c;
        let true_anomaly = m + c;
        let distance_au = 1.000001018 * (1.0 - e * e) / (1.0 + e * rad(true_anomaly).cos());
        let omega = 125.04 - 1934.136 * jc;
        let lambda = true_longitude - 0.00569 - 0.00478 * rad(omega).sin();
        let eps0 =
            23.0 + (26.0 + (21.448 - jc * (46.815 + jc * (0.00059 - jc * 0.001813))) / 60.0) / 60.0;
        let eps = eps0 + 0.00256 * rad(omega).cos();
        let declination = (rad(eps).sin() * rad(lambda).sin()).asin().to_degrees();
        let y = (rad(eps) / 2.0).tan().powi(2);
        let eot_rad = y * (2.0 * rad(l0)).sin() - 2.0 * e * rad(m).sin()
            + 4.0 * e * y * rad(m).sin() * (2.0 * rad(l0)).cos()
            - 0.5 * y * y * (4.0 * rad(l0)).sin()
            - 1.25 * e * e * (2.0 * rad(m)).sin();
        let equation_of_time_min = 4.0 * eot_rad.to_degrees();
        let utc_hours = t.utc_hours();
        // The subsolar point is where true solar time is noon.
        let subsolar_east = -15.0 * (utc_hours - 12.0 + equation_of_time_min / 60.0);
        EarthSun {
            declination,
            equation_of_time_min,
            subsolar_longitude_west: (-subsolar_east).rem_euclid(360.0),
            distance_au,
            utc_hours,
        }
    }

    /// Local true solar time at `east_longitude`, hours.
    pub fn true_solar_time(&self, east_longitude: f64) -> f64 {
        (self.utc_hours + self.equation_of_time_min / 60.0 + east_longitude / 15.0).rem_euclid(24.0)
    }

    /// The sun seen from a site (geodetic latitude, east longitude).
    pub fn sun_at(&self, latitude: f64, east_longitude: f64) -> SunAtSite {
        let hour_angle = 15.0 * (self.true_solar_time(east_longitude) - 12.0);
        zenith_azimuth(self.declination, latitude, hour_angle)
    }

    /// Solar irradiance relative to that at 1 AU: (1 / r)².
    pub fn irradiance_factor(&self) -> f64 {
        self.distance_au.powi(-2)
    }
}
