//! `aresky query`: the radiance probe. JSON Lines in, one JSON line out per
//! query; a bad line gets `{"id":…,"error":…}` and the rest go on.

use crate::options::AtmosphereArgs;
use anyhow::Result;
use aresky_atmosphere::evaluate::AtmosphereModel;
use clap::Args;
use glam::DVec3;
use serde_json::{json, Map, Value};
use std::io::{BufRead, Write};
use std::process::ExitCode;

#[derive(Args, Debug)]
pub struct QueryArgs {
    #[command(flatten)]
    pub atmosphere: AtmosphereArgs,
}

fn field<'a>(q: &'a Map<String, Value>, name: &str) -> Result<&'a Value, String> {
    q.get(name).ok_or_else(|| format!("missing field `{name}`"))
}

fn number(q: &Map<String, Value>, name: &str) -> Result<f64, String> {
    let v = field(q, name)?
        .as_f64()
        .ok_or_else(|| format!("`{name}` must be a number"))?;
    if !v.is_finite() {
        return Err(format!("`{name}` must be finite"));
    }
    Ok(v)
}

fn vector(q: &Map<String, Value>, name: &str) -> Result<DVec3, String> {
    let a = field(q, name)?
        .as_array()
        .filter(|a| a.len() == 3)
        .ok_or_else(|| format!("`{name}` must be an array of 3 numbers"))?;
    let mut v = [0.0; 3];
    for (i, x) in a.iter().enumerate() {
        v[i] = x
            .as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("`{name}[{i}]` must be a finite number"))?;
    }
    Ok(DVec3::from_array(v))
}

fn direction(q: &Map<String, Value>, name: &str) -> Result<DVec3, String> {
    let v = vector(q, name)?;
    let len = v.length();
    if !(len > 0.0 && len.is_finite()) {
        return Err(format!("`{name}` must be a non-zero direction"));
    }
    Ok(v / len)
}

fn arr(v: DVec3) -> Value {
    json!(v.to_array())
}

/// Answers one query object.
fn answer(model: &AtmosphereModel, q: &Map<String, Value>) -> Result<Map<String, Value>, String> {
    let kind = field(q, "kind")?
        .as_str()
        .ok_or("`kind` must be a string")?;
    let mut out = Map::new();
    match kind {
        "sky" => {
            let s = model.sky_radiance(vector(q, "camera")?, direction(q, "view")?, direction(q, "sun")?);
            out.insert("radiance".into(), arr(s.radiance));
            out.insert("transmittance".into(), arr(s.transmittance));
        }
        "sky_to_point" => {
            let s = model.sky_radiance_to_point(vector(q, "camera")?, vector(q, "point")?, direction(q, "sun")?);
            out.insert("radiance".into(), arr(s.radiance));
            out.insert("transmittance".into(), arr(s.transmittance));
        }
        "irradiance" => {
            let point = vector(q, "point")?;
            if point.length() == 0.0 {
                return Err("`point` must not be the planet centre".into());
            }
            let (sun, sky) = model.sun_and_sky_irradiance(point, direction(q, "normal")?, direction(q, "sun")?);
            out.insert("sun".into(), arr(sun));
            out.insert("sky".into(), arr(sky));
        }
        "transmittance_to_top" => {
            let r = number(q, "r")?;
            let mu = number(q, "mu")?;
            if !(-1.0..=1.0).contains(&mu) {
                return Err(format!("`mu` must lie in [-1, 1], got {mu}"));
            }
            if r <= 0.0 {
                return Err(format!("`r` must be > 0 metres, got {r}"));
            }
            out.insert("transmittance".into(), arr(model.transmittance_to_top(r, mu)));
        }
        "transmittance" => {
            let t = model.transmittance_between(vector(q, "from")?, vector(q, "to")?);
            out.insert("transmittance".into(), arr(t));
        }
        "solar_radiance" => {
            out.insert("radiance".into(), arr(model.solar_radiance()));
        }
        "atmosphere" => {
            let p = &model.params;
            out.insert("name".into(), json!(p.name));
            out.insert("bottom_radius".into(), json!(p.bottom_radius_m));
            out.insert("top_radius".into(), json!(p.top_radius_m));
            out.insert("wavelengths".into(), arr(p.wavelengths_nm));
            out.insert("solar_irradiance".into(), arr(p.solar_irradiance));
            out.insert("ground_albedo".into(), arr(p.ground_albedo));
            out.insert("sun_angular_radius".into(), json!(p.sun_angular_radius_rad));
        }
        other => {
            return Err(format!(
                "unknown kind `{other}` (sky, sky_to_point, irradiance, transmittance_to_top, transmittance, solar_radiance, atmosphere)"
            ))
        }
    }
    Ok(out)
}

pub fn run(args: QueryArgs) -> Result<ExitCode> {
    let params = args.atmosphere.params()?;
    let settings = args.atmosphere.settings()?;
    let tables = args.atmosphere.tables(&params, &settings)?;
    let model = AtmosphereModel::new(params, tables);
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let mut failures = 0usize;
    for (n, line) in stdin.lock().lines().enumerate() {
        let line = line?;
        if line.trim().is_empty() {
            continue;
        }
        let parsed: Result<Value, _> = serde_json::from_str(&line);
        let (id, result) = match parsed {
            Ok(Value::Object(q)) => (
                q.get("id").cloned(),
                answer(&model, &q).map_err(|e| format!("line {}: {e}", n + 1)),
            ),
            Ok(_) => (
                None,
                Err(format!("line {}: a query must be a JSON object", n + 1)),
            ),
            Err(e) => (None, Err(format!("line {}: invalid JSON: {e}", n + 1))),
        };
        let mut obj = Map::new();
        obj.insert("id".into(), id.unwrap_or(Value::Null));
        match result {
            Ok(fields) => obj.extend(fields),
            Err(e) => {
                failures += 1;
                obj.insert("error".into(), Value::String(e));
            }
        }
        writeln!(out, "{}", Value::Object(obj))?;
    }
    out.flush()?;
    if failures > 0 {
        eprintln!("aresky query: {failures} line(s) failed");
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}
