//! Table files and the table cache.
//!
//! A table folder holds one `.npy` file per table and `manifest.json` with
//! the parameters, settings, shapes, axes, units and a checksum per file
//! (layout documented in `docs/tables.md`). Files are written under a
//! temporary name and renamed, the manifest last, so a folder with a
//! manifest is complete.

pub mod cache;
pub mod input;
pub mod npy;
pub mod output;
pub mod table_files;

/// FNV-1a 64-bit hash: a stable, dependency-free digest for cache keys and
/// file checksums (corruption detection, not security).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}
