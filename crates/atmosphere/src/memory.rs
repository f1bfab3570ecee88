//! Memory checks before large allocations: a size that does not fit is
//! refused with the figure, instead of an abort in the allocator.

use crate::error::{Error, Result};

/// Bytes of memory available now (`MemAvailable` of `/proc/meminfo`), or
/// `None` where that is unknown.
pub fn available_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kb.checked_mul(1024)
}

/// Refuses `need` bytes (`None`: the size overflowed) for `what` if they
/// exceed the available memory (16 GiB assumed where it is unknown).
pub fn check(what: &str, need: Option<u64>) -> Result<()> {
    let avail = available_bytes().unwrap_or(16 << 30);
    let gib = |b: u64| b as f64 / (1u64 << 30) as f64;
    match need {
        None => Err(Error::invalid(
            what,
            "the size overflows 64-bit arithmetic".to_string(),
        )),
        Some(n) if n > avail => Err(Error::invalid(
            what,
            format!(
                "needs {:.1} GiB, only {:.1} GiB of memory is available",
                gib(n),
                gib(avail)
            ),
        )),
        Some(_) => Ok(()),
    }
}
