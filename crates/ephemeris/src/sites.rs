//! Named landing sites on Mars and `LAT,LON` sites.

use crate::{Error, Result};

/// Planetocentric latitude and east longitude, degrees (reference facts).
pub const MARS_SITES: &[(&str, f64, f64)] = &[
    ("gale", -4.5895, 137.4417),
    ("jezero", 18.4447, 77.4508),
    ("gusev", -14.5684, 175.4726),
    ("meridiani", -1.9462, 354.4734),
    ("ares-vallis", 19.13, 326.78),
];

/// A site: a Mars landing site by name, or `LAT,LON` (latitude in [−90, 90],
/// east longitude, degrees). Returns (latitude, east longitude in [0, 360)).
pub fn parse_site(input: &str) -> Result<(f64, f64)> {
    let s = input.trim();
    if let Some(&(_, lat, lon)) = MARS_SITES
        .iter()
        .find(|(n, _, _)| n.eq_ignore_ascii_case(s))
    {
        return Ok((lat, lon));
    }
    let known = MARS_SITES
        .iter()
        .map(|s| s.0)
        .collect::<Vec<_>>()
        .join(", ");
    let bad = |reason: String| Error::Site {
        input: input.to_string(),
        reason,
    };
    let (a, b) = s
        .split_once(',')
        .ok_or_else(|| bad(format!("not a known site ({known}) nor LAT,LON")))?;
    let lat: f64 = a
        .trim()
        .parse()
        .map_err(|_| bad("latitude is not a number".into()))?;
    let lon: f64 = b
        .trim()
        .parse()
        .map_err(|_| bad("longitude is not a number".into()))?;
    if !lat.is_finite() || !(-90.0..=90.0).contains(&lat) {
        return Err(bad(format!("latitude {lat} outside [−90, 90]")));
    }
    if !lon.is_finite() {
        return Err(bad("longitude must be finite".into()));
    }
    Ok((lat, lon.rem_euclid(360.0)))
}
