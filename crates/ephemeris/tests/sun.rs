//! Mars24 against the worked example of the reference facts, leap seconds,
//! Earth's sun at known equinox and solstice, sites, bad input.

use aresky_ephemeris::earth::EarthSun;
use aresky_ephemeris::mars24::MarsOrbit;
use aresky_ephemeris::sites::parse_site;
use aresky_ephemeris::UtcTime;

fn close(got: f64, want: f64, tol: f64, what: &str) {
    assert!((got - want).abs() <= tol, "{what}: {got} vs {want}");
}

#[test]
fn mars24_worked_example() {
    // 2000-01-06 00:00:00 UTC, Λ = 0 (reference facts, Mars24 notes).
    let t = UtcTime::parse("2000-01-06T00:00:00Z").unwrap();
    let o = MarsOrbit::at(&t);
    close(o.julian_date_tt, 2_451_549.500_743, 1e-6, "JD_TT");
    close(o.mean_anomaly, 21.745583, 1e-4, "M");
    close(o.alpha_fms, 272.745663, 1e-4, "α_FMS");
    close(o.pbs, 0.001418, 1e-5, "PBS");
    close(o.equation_of_center, 4.441927, 1e-4, "ν − M");
    close(o.ls, 277.187589, 1e-4, "Ls");
    close(o.eot, -5.187746, 1e-4, "EOT");
    close(o.msd, 44795.99976, 1e-5, "MSD");
    close(o.mtc, 23.994249, 1e-4, "MTC");
    close(
        o.subsolar_longitude_west,
        174.72600,
        1e-4,
        "subsolar longitude",
    );
    close(o.subsolar_latitude, -25.22824, 1e-4, "subsolar latitude");
    close(o.distance_au, 1.393584, 1e-6, "distance");
    // At Λ = 0: LMST = MTC, LTST = LMST + EOT/15.
    close(o.lmst(0.0), 23.994249, 1e-4, "LMST");
    close(
        o.ltst(0.0),
        (23.994249 - 5.187746 / 15.0 + 24.0) % 24.0,
        1e-4,
        "LTST",
    );
}

#[test]
fn sun_is_overhead_at_the_subsolar_point_and_set_on_the_far_side() {
    let t = UtcTime::parse("2015-04-15T23:10:00Z").unwrap();
    let o = MarsOrbit::at(&t);
    // The subsolar point in planetocentric latitude (invert the conversion).
    let k = (3396.19f64 / 3376.20).powi(2);
    let lat_c = (o.subsolar_latitude.to_radians().tan() / k)
        .atan()
        .to_degrees();
    let lon_e = 360.0 - o.subsolar_longitude_west;
    close(
        o.sun_at(lat_c, lon_e).solar_zenith,
        0.0,
        1e-6,
        "zenith at the subsolar point",
    );
    close(o.ltst(lon_e), 12.0, 1e-9, "true noon at the subsolar point");
    let anti = o.sun_at(-lat_c, (lon_e + 180.0) % 360.0);
    close(
        anti.solar_zenith,
        180.0,
        1e-6,
        "nadir at the antisolar point",
    );
}

#[test]
fn curiosity_sol_956_sunset_at_gale() {
    // Curiosity photographed the sunset of sol 956 on 2015-04-15 (UTC date).
    // Find when the sun crosses the horizon going down that day: it must be
    // in the west, in the local evening.
    let (lat, lon) = parse_site("gale").unwrap();
    let day = UtcTime::parse("2015-04-15T00:00:00Z").unwrap();
    let zenith = |t: &UtcTime| MarsOrbit::at(t).sun_at(lat, lon).solar_zenith;
    let mut sunset = None;
    for minute in 0..24 * 60 {
        let (a, b) = (
            day.plus_seconds(60.0 * minute as f64),
            day.plus_seconds(60.0 * (minute + 1) as f64),
        );
        if zenith(&a) < 90.0 && zenith(&b) >= 90.0 {
            sunset = Some(a);
        }
    }
    let t = sunset.expect("a sunset on 2015-04-15 at Gale");
    let o = MarsOrbit::at(&t);
    let s = o.sun_at(lat, lon);
    println!(
        "Gale sol 956 sunset: {} UTC, Ls {:.2}°, LTST {:.3} h, azimuth {:.2}°",
        t.to_iso(),
        o.ls,
        o.ltst(lon),
        s.solar_azimuth
    );
    assert!(
        o.ltst(lon) > 17.5 && o.ltst(lon) < 18.7,
        "LTST {}",
        o.ltst(lon)
    );
    assert!(
        s.solar_azimuth > 240.0 && s.solar_azimuth < 300.0,
        "azimuth {}",
        s.solar_azimuth
    );
    // MSD ~50225: Curiosity's sol 956 (landing near MSD 49269).
    assert!((o.msd - 50_225.0).abs() < 1.0, "MSD {}", o.msd);
}

#[test]
fn leap_seconds_are_counted() {
    // TT − UTC: 64.184 s in 2000, 69.184 s since 2017 (reference facts).
    close(
        UtcTime::parse("2000-06-01T00:00:00Z")
            .unwrap()
            .tt_minus_utc(),
        64.184,
        1e-9,
        "2000",
    );
    close(
        UtcTime::parse("2020-06-01T00:00:00Z")
            .unwrap()
            .tt_minus_utc(),
        69.184,
        1e-9,
        "2020",
    );
    // Across the 2016-12-31 leap second TT advances by 1 s per SI second.
    let before = UtcTime::parse("2016-12-31T23:59:59Z")
        .unwrap()
        .julian_date_tt();
    let leap = UtcTime::parse("2016-12-31T23:59:60Z")
        .unwrap()
        .julian_date_tt();
    let after = UtcTime::parse("2017-01-01T00:00:00Z")
        .unwrap()
        .julian_date_tt();
    close(
        (leap - before) * 86_400.0,
        1.0,
        1e-4,
        "into the leap second",
    );
    close(
        (after - leap) * 86_400.0,
        1.0,
        1e-4,
        "out of the leap second",
    );
    // No leap second at the end of 2016-06-30, nor at a random minute.
    assert!(UtcTime::parse("2016-06-30T23:59:60Z").is_err());
    assert!(UtcTime::parse("2016-12-31T12:30:60Z").is_err());
    // Offsets move the instant.
    let a = UtcTime::parse("2015-04-16T01:10:00+02:00").unwrap();
    let b = UtcTime::parse("2015-04-15T23:10:00Z").unwrap();
    close(a.julian_date_tt(), b.julian_date_tt(), 1e-9, "offset");
}

#[test]
fn bad_times_and_sites_are_refused_with_reasons() {
    for (s, needle) in [
        ("2015-13-01T00:00:00Z", "month"),
        ("2015-02-29T00:00:00Z", "day 29"),
        ("2015-04-15 25:00:00Z", "time of day"),
        ("yesterday", "expected"),
        ("2015-04-15T23:10:00", "Z or ±HH:MM"),
        ("1960-01-01T00:00:00Z", "1972"),
    ] {
        let e = UtcTime::parse(s).unwrap_err().to_string();
        assert!(e.contains(s) && e.contains(needle), "`{s}`: {e}");
    }
    assert!(
        UtcTime::parse("2016-02-29T00:00:00Z").is_ok(),
        "2016 is a leap year"
    );
    let e = parse_site("olympus").unwrap_err().to_string();
    assert!(e.contains("gale") && e.contains("jezero"), "{e}");
    assert!(parse_site("91,10")
        .unwrap_err()
        .to_string()
        .contains("[−90, 90]"));
    assert!(parse_site("nan,10").is_err());
    assert_eq!(parse_site("10.5,-30").unwrap(), (10.5, 330.0));
}

#[test]
fn earth_sun_at_the_2024_equinox_and_solstice() {
    // March equinox 2024-03-20 03:06 UTC, June solstice 2024-06-20 20:51 UTC.
    let eq = EarthSun::at(&UtcTime::parse("2024-03-20T03:06:00Z").unwrap());
    close(eq.declination, 0.0, 0.01, "declination at the equinox");
    let sol = EarthSun::at(&UtcTime::parse("2024-06-20T20:51:00Z").unwrap());
    close(sol.declination, 23.44, 0.01, "declination at the solstice");
    // Perihelion in early January (~0.9833 AU), aphelion early July (~1.0167).
    close(
        EarthSun::at(&UtcTime::parse("2024-01-03T00:00:00Z").unwrap()).distance_au,
        0.98331,
        2e-4,
        "perihelion",
    );
    close(
        EarthSun::at(&UtcTime::parse("2024-07-05T00:00:00Z").unwrap()).distance_au,
        1.01672,
        2e-4,
        "aphelion",
    );
    // Early November the equation of time peaks near +16.4 min.
    close(
        EarthSun::at(&UtcTime::parse("2024-11-03T12:00:00Z").unwrap()).equation_of_time_min,
        16.4,
        0.2,
        "EOT",
    );
    // At local true noon the sun is due south of a northern site, at
    // zenith angle latitude − declination.
    let s = sol.sun_at(48.0, 15.0 * (12.0 - sol.true_solar_time(0.0)));
    close(s.solar_zenith, 48.0 - sol.declination, 1e-6, "noon zenith");
    close(s.solar_azimuth, 180.0, 1e-6, "noon azimuth");
}

#[test]
fn sun_direction_in_the_local_frame() {
    let up = aresky_ephemeris::SunAtSite {
        solar_zenith: 0.0,
        solar_azimuth: 123.0,
    }
    .direction_enu();
    assert!((up[2] - 1.0).abs() < 1e-12);
    let east = aresky_ephemeris::SunAtSite {
        solar_zenith: 90.0,
        solar_azimuth: 90.0,
    }
    .direction_enu();
    assert!((east[0] - 1.0).abs() < 1e-12 && east[1].abs() < 1e-12 && east[2].abs() < 1e-12);
    let north = aresky_ephemeris::SunAtSite {
        solar_zenith: 60.0,
        solar_azimuth: 0.0,
    }
    .direction_enu();
    assert!(north[0].abs() < 1e-12 && (north[1] - 60f64.to_radians().sin()).abs() < 1e-12);
}

/// A sequence starting at a leap second re-parses its frame times: the text
/// of each instant must parse back to it.
#[test]
fn iso_text_round_trips_through_a_leap_second() {
    let leap = UtcTime::parse("2015-06-30T23:59:60Z").unwrap();
    assert_eq!(leap.to_iso(), "2015-06-30T23:59:60.000Z");
    assert_eq!(UtcTime::parse(&leap.to_iso()).unwrap(), leap);
    let half = UtcTime::parse("2015-06-30T23:59:60.5Z").unwrap();
    assert_eq!(half.to_iso(), "2015-06-30T23:59:60.500Z");
    assert_eq!(leap.plus_seconds(0.0), leap);
    let end = UtcTime::parse("2015-07-01T00:10:00Z").unwrap();
    for f in [0.0, 0.25, 0.5, 1.0] {
        let t = leap.plus_seconds(end.seconds_since(&leap) * f);
        UtcTime::parse(&t.to_iso()).unwrap();
    }
    // 23:59:59.9999 rounds to the next midnight, not to 24:00:00.
    let late = UtcTime::parse("2016-03-01T23:59:59.9999Z").unwrap();
    assert_eq!(late.to_iso(), "2016-03-02T00:00:00.000Z");
    UtcTime::parse(&late.to_iso()).unwrap();
}
