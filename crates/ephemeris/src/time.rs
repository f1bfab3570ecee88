//! UTC times (ISO 8601 / RFC 3339), leap seconds, Julian dates.

use crate::{Error, Result};

/// TAI − UTC in seconds from each date (year, month) on, 1 January or 1 July
/// (IERS Bulletin C). No leap second has been announced after 2017-01-01.
const LEAP_SECONDS: &[(i32, u32, f64)] = &[
    (1972, 1, 10.0),
    (1972, 7, 11.0),
    (1973, 1, 12.0),
    (1974, 1, 13.0),
    (1975, 1, 14.0),
    (1976, 1, 15.0),
    (1977, 1, 16.0),
    (1978, 1, 17.0),
    (1979, 1, 18.0),
    (1980, 1, 19.0),
    (1981, 7, 20.0),
    (1982, 7, 21.0),
    (1983, 7, 22.0),
    (1985, 7, 23.0),
    (1988, 1, 24.0),
    (1990, 1, 25.0),
    (1991, 1, 26.0),
    (1992, 7, 27.0),
    (1993, 7, 28.0),
    (1994, 7, 29.0),
    (1996, 1, 30.0),
    (1997, 7, 31.0),
    (1999, 1, 32.0),
    (2006, 1, 33.0),
    (2009, 1, 34.0),
    (2012, 7, 35.0),
    (2015, 7, 36.0),
    (2017, 1, 37.0),
];

/// A UTC instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UtcTime {
    /// Days since 1970-01-01 of the UTC calendar date.
    day: i64,
    /// Seconds into that UTC day, up to 86401 on a day with a leap second.
    seconds_of_day: f64,
    /// TAI − UTC on that day, s.
    tai_minus_utc: f64,
}

fn days_from_civil(y: i64, m: u32, d: u32) -> i64 {
    // Howard Hinnant's algorithm (proleptic Gregorian).
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (m as i64 + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d as i64 - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

fn days_in_month(y: i32, m: u32) -> u32 {
    match m {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        _ if (y % 4 == 0 && y % 100 != 0) || y % 400 == 0 => 29,
        _ => 28,
    }
}

fn tai_minus_utc(y: i32, m: u32) -> Option<f64> {
    LEAP_SECONDS
        .iter()
        .rev()
        .find(|&&(ly, lm, _)| (y, m) >= (ly, lm))
        .map(|&(_, _, s)| s)
}

/// Whether a leap second (23:59:60) ends the last day of (y, m).
fn leap_second_at_end_of(y: i32, m: u32) -> bool {
    let (ny, nm) = if m == 12 { (y + 1, 1) } else { (y, m + 1) };
    matches!((tai_minus_utc(y, m), tai_minus_utc(ny, nm)), (Some(a), Some(b)) if b > a)
}

impl UtcTime {
    /// Parses `YYYY-MM-DDTHH:MM:SS[.fff](Z|±HH:MM)`; the seconds field may be
    /// 60 only at a real leap second. Times before 1972 (no leap-second
    /// table) are refused.
    pub fn parse(input: &str) -> Result<Self> {
        let bad = |reason: &str| Error::Time {
            input: input.to_string(),
            reason: reason.to_string(),
        };
        let s = input.trim();
        let (body, offset_min) =
            if let Some(b) = s.strip_suffix('Z').or_else(|| s.strip_suffix('z')) {
                (b, 0i64)
            } else if s.len() > 6
                && matches!(&s[s.len() - 6..s.len() - 5], "+" | "-")
                && &s[s.len() - 3..s.len() - 2] == ":"
            {
                let sign = if &s[s.len() - 6..s.len() - 5] == "-" {
                    -1
                } else {
                    1
                };
                let hh: i64 = s[s.len() - 5..s.len() - 3]
                    .parse()
                    .map_err(|_| bad("malformed offset"))?;
                let mm: i64 = s[s.len() - 2..]
                    .parse()
                    .map_err(|_| bad("malformed offset"))?;
                if hh > 23 || mm > 59 {
                    return Err(bad("offset out of range"));
                }
                (&s[..s.len() - 6], sign * (hh * 60 + mm))
            } else {
                return Err(bad(
                    "expected YYYY-MM-DDTHH:MM:SS with Z or ±HH:MM (e.g. 2015-04-15T23:10:00Z)",
                ));
            };
        let (date, clock) = body
            .split_once(['T', 't', ' '])
            .ok_or_else(|| bad("expected a date and a time separated by T"))?;
        let dp: Vec<&str> = date.split('-').collect();
        let tp: Vec<&str> = clock.split(':').collect();
        if dp.len() != 3
            || tp.len() != 3
            || dp[0].len() != 4
            || dp[1].len() != 2
            || dp[2].len() != 2
        {
            return Err(bad("expected YYYY-MM-DDTHH:MM:SS"));
        }
        let num = |x: &str, what: &str| {
            x.parse::<u32>()
                .map_err(|_| bad(&format!("malformed {what}")))
        };
        let (y, mo, d) = (
            num(dp[0], "year")? as i32,
            num(dp[1], "month")?,
            num(dp[2], "day")?,
        );
        let (h, mi) = (num(tp[0], "hour")?, num(tp[1], "minute")?);
        let sec: f64 = tp[2].parse().map_err(|_| bad("malformed seconds"))?;
        if !(1..=12).contains(&mo) {
            return Err(bad(&format!("month {mo} out of range 1–12")));
        }
        if d < 1 || d > days_in_month(y, mo) {
            return Err(bad(&format!("day {d} out of range for {y}-{mo:02}")));
        }
        if h > 23 || mi > 59 || !(0.0..61.0).contains(&sec) || !sec.is_finite() {
            return Err(bad("time of day out of range"));
        }
        if sec >= 60.0 {
            let last_minute = h == 23 && mi == 59 && d == days_in_month(y, mo) && offset_min == 0;
            if !(last_minute && leap_second_at_end_of(y, mo)) {
                return Err(bad("second 60 is only valid at a leap second (23:59:60Z)"));
            }
        }
        let tai = tai_minus_utc(y, mo)
            .ok_or_else(|| bad("before 1972, outside the leap-second table"))?;
        let mut day = days_from_civil(y as i64, mo, d);
        let mut sod = (h * 3600 + mi * 60) as f64 + sec - (offset_min * 60) as f64;
        // Normalise an offset that moves the instant to another UTC day.
        while sod < 0.0 {
            day -= 1;
            sod += 86_400.0;
        }
        while sod >= 86_400.0 && sec < 60.0 {
            day += 1;
            sod -= 86_400.0;
        }
        let (cy, cm) = civil_month(day);
        let tai = if offset_min == 0 {
            tai
        } else {
            tai_minus_utc(cy, cm).unwrap_or(tai)
        };
        Ok(UtcTime {
            day,
            seconds_of_day: sod,
            tai_minus_utc: tai,
        })
    }

    /// Milliseconds since 1970-01-01T00:00:00Z in POSIX counting (a leap
    /// second shares its value with the next day's first second).
    pub fn posix_ms(&self) -> f64 {
        (self.day as f64 * 86_400.0 + self.seconds_of_day.min(86_400.0)) * 1000.0
    }

    /// Julian date of the UTC instant (Mars24 step A-2).
    pub fn julian_date_ut(&self) -> f64 {
        2_440_587.5 + self.posix_ms() / 8.64e7
    }

    /// TT − UTC = 32.184 s + (TAI − UTC), seconds.
    pub fn tt_minus_utc(&self) -> f64 {
        32.184 + self.tai_minus_utc
    }

    /// Julian date in Terrestrial Time (Mars24 step A-5), counting a leap
    /// second as the full second it is.
    pub fn julian_date_tt(&self) -> f64 {
        let seconds = self.day as f64 * 86_400.0 + self.seconds_of_day + self.tt_minus_utc();
        2_440_587.5 + seconds / 86_400.0
    }

    /// The instant `seconds` later (UTC seconds; a leap second inside the
    /// interval is not counted).
    pub fn plus_seconds(&self, seconds: f64) -> UtcTime {
        if seconds == 0.0 {
            // Exactly this instant, a leap second included.
            return *self;
        }
        let total = self.seconds_of_day.min(86_399.999_999) + seconds;
        let day = self.day + total.div_euclid(86_400.0) as i64;
        let (y, m) = civil_month(day);
        UtcTime {
            day,
            seconds_of_day: total.rem_euclid(86_400.0),
            tai_minus_utc: tai_minus_utc(y, m).unwrap_or(self.tai_minus_utc),
        }
    }

    /// UTC seconds from `earlier` to this instant (leap seconds in between
    /// not counted, as [`Self::plus_seconds`]).
    pub fn seconds_since(&self, earlier: &UtcTime) -> f64 {
        (self.day - earlier.day) as f64 * 86_400.0 + self.seconds_of_day - earlier.seconds_of_day
    }

    /// ISO 8601 text of the instant (to the millisecond, Z); a leap second
    /// is written as 23:59:60, so the text parses back to the instant.
    pub fn to_iso(&self) -> String {
        let (y, m, d) = civil_from_days(self.day);
        let ms = (self.seconds_of_day * 1000.0).round() as i64;
        if self.seconds_of_day >= 86_400.0 {
            let milli = (ms - 86_400_000).clamp(0, 999);
            return format!("{y:04}-{m:02}-{d:02}T23:59:60.{milli:03}Z");
        }
        if ms >= 86_400_000 {
            // Rounds up to the next day's midnight.
            let (y, m, d) = civil_from_days(self.day + 1);
            return format!("{y:04}-{m:02}-{d:02}T00:00:00.000Z");
        }
        let (h, mi, sec, milli) = (ms / 3_600_000, ms / 60_000 % 60, ms / 1000 % 60, ms % 1000);
        format!("{y:04}-{m:02}-{d:02}T{h:02}:{mi:02}:{sec:02}.{milli:03}Z")
    }

    /// Hours since 00:00 UTC of the instant's day.
    pub fn utc_hours(&self) -> f64 {
        self.seconds_of_day / 3600.0
    }
}

/// (year, month, day) of a day count since 1970-01-01 (inverse of
/// `days_from_civil`, same algorithm).
fn civil_from_days(day: i64) -> (i32, u32, u32) {
    let z = day + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let y = (yoe + era * 400 + if m <= 2 { 1 } else { 0 }) as i32;
    (y, m, d)
}

fn civil_month(day: i64) -> (i32, u32) {
    let (y, m, _) = civil_from_days(day);
    (y, m)
}
