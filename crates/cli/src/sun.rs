//! `aresky sun`: the sun's position on Mars (Mars24) or Earth for a UTC time
//! and a site, as JSON (angles in degrees, times in hours).

use anyhow::{bail, Result};
use aresky_ephemeris::earth::EarthSun;
use aresky_ephemeris::mars24::MarsOrbit;
use aresky_ephemeris::sites::{parse_site, MARS_SITES};
use aresky_ephemeris::UtcTime;
use clap::{Args, ValueEnum};
use serde_json::{json, Map, Value};
use std::process::ExitCode;

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum Body {
    Mars,
    Earth,
}

#[derive(Args, Debug)]
pub struct SunArgs {
    #[arg(long, value_enum, default_value = "mars")]
    pub body: Body,
    /// UTC time, e.g. 2015-04-15T23:10:00Z.
    #[arg(long)]
    pub utc: String,
    /// A Mars landing site (gale, jezero, gusev, meridiani, ares-vallis) or
    /// LAT,LON (planetocentric latitude, east longitude, degrees).
    #[arg(long, allow_hyphen_values = true)]
    pub site: Option<String>,
}

pub fn run(args: SunArgs) -> Result<ExitCode> {
    let t = UtcTime::parse(&args.utc)?;
    let site = match &args.site {
        None => None,
        Some(s) => {
            if args.body == Body::Earth
                && MARS_SITES.iter().any(|(n, _, _)| n.eq_ignore_ascii_case(s))
            {
                bail!("site `{s}`: named sites are on Mars; give LAT,LON for Earth");
            }
            Some(parse_site(s)?)
        }
    };
    let mut out = Map::new();
    out.insert(
        "body".into(),
        json!(format!("{:?}", args.body).to_lowercase()),
    );
    out.insert("utc".into(), json!(args.utc));
    match args.body {
        Body::Mars => {
            let o = MarsOrbit::at(&t);
            out.insert("ls".into(), json!(o.ls));
            out.insert("subsolar_latitude".into(), json!(o.subsolar_latitude));
            out.insert(
                "subsolar_longitude_west".into(),
                json!(o.subsolar_longitude_west),
            );
            out.insert("msd".into(), json!(o.msd));
            out.insert("mtc".into(), json!(o.mtc));
            out.insert("equation_of_time".into(), json!(o.eot));
            out.insert("distance_au".into(), json!(o.distance_au));
            out.insert("irradiance_factor".into(), json!(o.irradiance_factor()));
            if let Some((lat, lon)) = site {
                let s = o.sun_at(lat, lon);
                out.insert("latitude".into(), json!(lat));
                out.insert("east_longitude".into(), json!(lon));
                out.insert("lmst".into(), json!(o.lmst(lon)));
                out.insert("ltst".into(), json!(o.ltst(lon)));
                out.insert("solar_zenith".into(), json!(s.solar_zenith));
                out.insert("solar_azimuth".into(), json!(s.solar_azimuth));
            }
        }
        Body::Earth => {
            let e = EarthSun::at(&t);
            out.insert("subsolar_latitude".into(), json!(e.declination));
            out.insert(
                "subsolar_longitude_west".into(),
                json!(e.subsolar_longitude_west),
            );
            out.insert(
                "equation_of_time_minutes".into(),
                json!(e.equation_of_time_min),
            );
            out.insert("distance_au".into(), json!(e.distance_au));
            out.insert("irradiance_factor".into(), json!(e.irradiance_factor()));
            if let Some((lat, lon)) = site {
                let s = e.sun_at(lat, lon);
                out.insert("latitude".into(), json!(lat));
                out.insert("east_longitude".into(), json!(lon));
                out.insert("true_solar_time".into(), json!(e.true_solar_time(lon)));
                out.insert("solar_zenith".into(), json!(s.solar_zenith));
                out.insert("solar_azimuth".into(), json!(s.solar_azimuth));
            }
        }
    }
    println!("{}", Value::Object(out));
    Ok(ExitCode::SUCCESS)
}
