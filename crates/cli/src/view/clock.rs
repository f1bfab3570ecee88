//! The view's clock: UTC now, from the system clock.

use aresky_ephemeris::UtcTime;

/// The civil date of a day count since 1970-01-01 (proleptic Gregorian;
/// Hinnant's algorithm).
fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let y = yoe + era * 400 + i64::from(m <= 2);
    (y, m, d)
}

/// UTC of the POSIX time `seconds` (leap seconds aside, as POSIX has them).
pub fn utc_of_posix(seconds: i64) -> UtcTime {
    let (days, secs) = (seconds.div_euclid(86_400), seconds.rem_euclid(86_400));
    let (y, m, d) = civil_from_days(days);
    let iso = format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        secs / 3600,
        secs / 60 % 60,
        secs % 60
    );
    UtcTime::parse(&iso).expect("a formatted date parses")
}

/// UTC now.
pub fn now() -> UtcTime {
    let s = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs() as i64);
    utc_of_posix(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn posix_times_become_their_dates() {
        let iso = |s: &str| UtcTime::parse(s).unwrap().to_iso();
        assert_eq!(
            utc_of_posix(1_709_210_096).to_iso(),
            iso("2024-02-29T12:34:56Z")
        );
        // 2000-03-01 (after a leap day in a century year divisible by 400).
        assert_eq!(
            utc_of_posix(951_868_800).to_iso(),
            iso("2000-03-01T00:00:00Z")
        );
        // The POSIX clock and UtcTime agree on the milliseconds.
        let t = utc_of_posix(1_797_500_000);
        assert!(
            (t.posix_ms() - 1_797_500_000_000.0).abs() < 1.0,
            "{}",
            t.posix_ms()
        );
    }
}
