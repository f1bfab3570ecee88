//! The table cache: one folder per cache key under `ARESKY_CACHE_DIR`
//! (default `$XDG_CACHE_HOME/aresky` or `~/.cache/aresky`). An entry that is
//! missing, stale or corrupt is recomputed and replaced, never trusted.

use super::output::remove_stale_temporaries;
use super::table_files::{cache_key, read_tables, write_tables};
use crate::error::{Error, Result};
use crate::params::AtmosphereParameters;
use crate::precompute::{precompute_groups, PrecomputeSettings, Stage};
use crate::tables::TableSet;
use std::path::{Path, PathBuf};

/// A variable that is set and not empty (an empty `ARESKY_CACHE_DIR=` is
/// unset, not the current folder).
fn non_empty_var(name: &str) -> Option<std::ffi::OsString> {
    std::env::var_os(name).filter(|v| !v.is_empty())
}

/// The cache folder from the environment.
pub fn cache_dir() -> PathBuf {
    if let Some(d) = non_empty_var("ARESKY_CACHE_DIR") {
        return PathBuf::from(d);
    }
    if let Some(d) = non_empty_var("XDG_CACHE_HOME") {
        return PathBuf::from(d).join("aresky");
    }
    if let Some(h) = non_empty_var("HOME") {
        return PathBuf::from(h).join(".cache").join("aresky");
    }
    std::env::temp_dir().join("aresky-cache")
}

/// How the tables were obtained.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CacheOutcome {
    Loaded,
    /// Computed; `reason` says why the cache was not used.
    Computed {
        reason: String,
    },
}

/// Loads the tables from the cache in [`cache_dir`], or computes and stores
/// them. With `use_cache` false, always computes (and refreshes the entry).
/// A cache that cannot be written is reported in the outcome, not fatal.
pub fn load_or_compute(
    params: &AtmosphereParameters,
    settings: &PrecomputeSettings,
    use_cache: bool,
    progress: &(dyn Fn(Stage) + Sync),
) -> Result<(TableSet, CacheOutcome)> {
    load_or_compute_in(&cache_dir(), params, settings, use_cache, progress)
}

/// [`load_or_compute`] with an explicit cache folder.
pub fn load_or_compute_in(
    cache_root: &Path,
    params: &AtmosphereParameters,
    settings: &PrecomputeSettings,
    use_cache: bool,
    progress: &(dyn Fn(Stage) + Sync),
) -> Result<(TableSet, CacheOutcome)> {
    let mut sets = load_or_compute_groups_in(
        cache_root,
        std::slice::from_ref(params),
        settings,
        use_cache,
        progress,
    )?;
    Ok(sets.pop().expect("one group"))
}

/// [`load_or_compute`] for the wavelength groups of one atmosphere (an
/// entry per group): the groups the cache lacks are computed together
/// (`precompute_groups`), in group order.
pub fn load_or_compute_groups(
    groups: &[AtmosphereParameters],
    settings: &PrecomputeSettings,
    use_cache: bool,
    progress: &(dyn Fn(Stage) + Sync),
) -> Result<Vec<(TableSet, CacheOutcome)>> {
    load_or_compute_groups_in(&cache_dir(), groups, settings, use_cache, progress)
}

/// [`load_or_compute_groups`] with an explicit cache folder.
pub fn load_or_compute_groups_in(
    cache_root: &Path,
    groups: &[AtmosphereParameters],
    settings: &PrecomputeSettings,
    use_cache: bool,
    progress: &(dyn Fn(Stage) + Sync),
) -> Result<Vec<(TableSet, CacheOutcome)>> {
    load_or_compute_groups_with(cache_root, groups, settings, use_cache, |missing| {
        precompute_groups(missing, settings, progress)
    })
}

/// [`load_or_compute_groups_in`] with the groups missing from the cache
/// computed by `compute` (in their order; another device's precomputation,
/// e.g. the GPU's), which is called at most once and not at all when every
/// group is cached.
pub fn load_or_compute_groups_with<E: From<crate::error::Error>>(
    cache_root: &Path,
    groups: &[AtmosphereParameters],
    settings: &PrecomputeSettings,
    use_cache: bool,
    compute: impl FnOnce(&[AtmosphereParameters]) -> std::result::Result<Vec<TableSet>, E>,
) -> std::result::Result<Vec<(TableSet, CacheOutcome)>, E> {
    let dirs: Vec<_> = groups
        .iter()
        .map(|p| cache_root.join(cache_key(p, settings)))
        .collect();
    // Each group's cached tables, or why they must be computed.
    let found: Vec<std::result::Result<TableSet, String>> = groups
        .iter()
        .zip(&dirs)
        .map(|(p, dir)| {
            if !use_cache {
                Err("cache disabled".to_string())
            } else if !dir.exists() {
                Err("not in cache".to_string())
            } else {
                read_tables(dir, p, settings).map_err(|e| format!("cache entry rejected: {e}"))
            }
        })
        .collect();
    let missing: Vec<usize> = (0..groups.len()).filter(|&g| found[g].is_err()).collect();
    let to_compute: Vec<AtmosphereParameters> =
        missing.iter().map(|&g| groups[g].clone()).collect();
    let computed = if to_compute.is_empty() {
        Vec::new()
    } else {
        compute(&to_compute)?
    };
    if computed.len() != to_compute.len() {
        return Err(crate::error::Error::invalid(
            "groups",
            format!(
                "{} table sets computed for {} missing groups",
                computed.len(),
                to_compute.len()
            ),
        )
        .into());
    }
    let mut computed = computed.into_iter();
    let mut out = Vec::with_capacity(groups.len());
    for (g, f) in found.into_iter().enumerate() {
        out.push(match f {
            Ok(t) => (t, CacheOutcome::Loaded),
            Err(reason) => {
                let tables = computed.next().expect("computed every missing group");
                let reason = match store(&dirs[g], &groups[g], settings, &tables) {
                    Ok(()) => reason,
                    Err(e) => format!("{reason}; could not write cache: {e}"),
                };
                (tables, CacheOutcome::Computed { reason })
            }
        });
    }
    Ok(out)
}

/// Writes an entry into a temporary folder, then renames it into place.
fn store(
    dir: &Path,
    params: &AtmosphereParameters,
    settings: &PrecomputeSettings,
    tables: &TableSet,
) -> Result<()> {
    let parent = dir.parent().expect("cache entry has a parent");
    std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
    // Entries half-written by runs that were killed.
    remove_stale_temporaries(parent);
    let tmp = parent.join(format!(
        ".{}.tmp{}",
        dir.file_name().unwrap().to_string_lossy(),
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&tmp);
    write_tables(&tmp, params, settings, tables)?;
    if dir.exists() {
        std::fs::remove_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    }
    std::fs::rename(&tmp, dir).map_err(|e| {
        let _ = std::fs::remove_dir_all(&tmp);
        Error::io(dir, e)
    })
}
