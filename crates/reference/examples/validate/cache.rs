//! The truth's answers, kept in `docs/validation/truth.json` by key
//! (atmosphere, parameters, case, precision): the truth does not depend on
//! the tables, so after a change to them the report reruns in minutes.
//!
//! An entry holds the mean, its σ and the number of paths; a detailed one
//! (the worst cases') also the orders 1–10 with their σ, the peak-only
//! light and its angle, and the estimator's `METHOD_VERSION`. A detailed
//! answer of another version or peak angle is run again.

use anyhow::{Context, Result};
use aresky_reference::paths::REPORTED_ORDERS;
use aresky_reference::{Estimate, METHOD_VERSION};
use glam::DVec3;
use serde_json::{json, Map, Value};
use std::path::{Path, PathBuf};

fn vec3(v: &Value) -> Option<DVec3> {
    let a = v.as_array()?;
    Some(DVec3::new(
        a.first()?.as_f64()?,
        a.get(1)?.as_f64()?,
        a.get(2)?.as_f64()?,
    ))
}

fn vec3s<const N: usize>(v: &Value) -> Option<[DVec3; N]> {
    let a = v.as_array()?;
    let list: Vec<DVec3> = a.iter().map(vec3).collect::<Option<_>>()?;
    list.try_into().ok()
}

fn list(v: &[DVec3]) -> Value {
    Value::Array(v.iter().map(|o| json!(o.to_array())).collect())
}

/// The cached answers, by key.
pub struct TruthCache {
    path: PathBuf,
    entries: Map<String, Value>,
}

impl TruthCache {
    pub fn load(path: &Path) -> Result<Self> {
        let entries = match std::fs::read_to_string(path) {
            Ok(s) => serde_json::from_str::<Map<String, Value>>(&s)
                .with_context(|| format!("{}: not a truth cache", path.display()))?,
            Err(_) => Map::new(),
        };
        Ok(TruthCache {
            path: path.into(),
            entries,
        })
    }

    /// The mean and its σ under `key`, from `run` (mean, σ, paths) if
    /// there is none.
    pub fn get_or(
        &mut self,
        key: &str,
        run: impl FnOnce() -> (DVec3, DVec3, u64),
    ) -> (DVec3, DVec3) {
        if let Some(e) = self.entries.get(key) {
            if let (Some(m), Some(s)) = (vec3(&e["mean"]), vec3(&e["standard_error"])) {
                return (m, s);
            }
        }
        let (m, s, paths) = run();
        self.entries.insert(
            key.into(),
            json!({"mean": m.to_array(), "standard_error": s.to_array(), "paths": paths}),
        );
        (m, s)
    }

    /// The whole estimate under `key` of this method and peak angle
    /// (radians per channel), from `run` if the entry lacks it; `run`'s
    /// answer replaces the entry's mean and σ too, so that the report's
    /// rows and their breakdown come from the same paths.
    pub fn detailed_or(
        &mut self,
        key: &str,
        peak_angles: DVec3,
        run: impl FnOnce() -> Estimate,
    ) -> Estimate {
        let degrees = peak_angles.map(f64::to_degrees);
        if let Some(e) = self.entries.get(key) {
            let current = e["method"].as_u64() == Some(METHOD_VERSION as u64)
                && vec3(&e["peak_angle_deg"])
                    .is_some_and(|a| (a - degrees).abs().max_element() < 1e-9);
            let read = || {
                Some(Estimate {
                    mean: vec3(&e["mean"])?,
                    standard_error: vec3(&e["standard_error"])?,
                    orders: vec3s::<REPORTED_ORDERS>(&e["orders"])?,
                    orders_standard_error: vec3s::<REPORTED_ORDERS>(&e["orders_standard_error"])?,
                    peak: vec3(&e["peak_only"])?,
                    largest: vec3(&e["largest"])?,
                    paths: e["paths"].as_u64()?,
                })
            };
            if let Some(found) = current.then(read).flatten() {
                return found;
            }
        }
        let e = run();
        self.entries.insert(
            key.into(),
            json!({
                "mean": e.mean.to_array(),
                "standard_error": e.standard_error.to_array(),
                "paths": e.paths,
                "orders": list(&e.orders),
                "orders_standard_error": list(&e.orders_standard_error),
                "peak_only": e.peak.to_array(),
                "largest": e.largest.to_array(),
                "peak_angle_deg": degrees.to_array(),
                "method": METHOD_VERSION,
            }),
        );
        e
    }

    /// Written whole to a temporary file, then renamed over the cache.
    pub fn save(&self) -> Result<()> {
        if let Some(dir) = self.path.parent() {
            std::fs::create_dir_all(dir)?;
        }
        let tmp = self.path.with_extension("json.tmp");
        std::fs::write(&tmp, serde_json::to_string_pretty(&self.entries)?)?;
        std::fs::rename(&tmp, &self.path)?;
        Ok(())
    }
}
