//! The radiance probe's protocol (`aresky query`): one JSON object per
//! line in, one JSON object per line out. Every answer is total: a line
//! whose inputs are out of range, or whose result would not be finite, gets
//! `{"id":…,"error":"line N: …"}`, and JSON `null` never stands for a
//! number. A field the kind does not take is an error (a typo is not
//! ignored), and so is a position more than 20 km below the datum.

use super::AtmosphereModel;
use crate::physics::geometry::unit_direction;
use glam::DVec3;
use serde_json::{json, Map, Value};

/// Farthest position accepted, metres from the planet centre (6.7 AU).
/// Beyond it a direction's last bit (1e-16 rad) spans more than the
/// atmosphere's thickness at the planet, so no answer is meaningful.
pub const MAX_POSITION_M: f64 = 1.0e12;

/// Closest a camera or surface point may be to the planet centre, metres
/// (its zenith is undefined there).
pub const MIN_POSITION_M: f64 = 1.0;

/// Deepest a position may lie below the datum, metres. The deepest
/// terrain is 11 km below Earth's datum and 8.2 km below Mars's (Hellas);
/// a point deeper is a mistake (a radius in km, the wrong planet), not a
/// place, and is refused rather than clamped to the ground.
pub const MAX_DEPTH_BELOW_DATUM_M: f64 = 20_000.0;

/// A query or answer object.
pub type Fields = Map<String, Value>;

pub fn field<'a>(q: &'a Fields, name: &str) -> Result<&'a Value, String> {
    q.get(name).ok_or_else(|| format!("missing field `{name}`"))
}

pub fn number(q: &Fields, name: &str) -> Result<f64, String> {
    let v = field(q, name)?
        .as_f64()
        .ok_or_else(|| format!("`{name}` must be a number"))?;
    if !v.is_finite() {
        return Err(format!("`{name}` must be finite"));
    }
    Ok(v)
}

pub fn vector(q: &Fields, name: &str) -> Result<DVec3, String> {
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

/// A position in metres, at most [`MAX_POSITION_M`] from the centre.
pub fn position(q: &Fields, name: &str) -> Result<DVec3, String> {
    let v = vector(q, name)?;
    if v.abs().max_element() > MAX_POSITION_M || v.length() > MAX_POSITION_M {
        return Err(format!(
            "`{name}` is too large: positions must lie within {MAX_POSITION_M:e} m of the planet centre"
        ));
    }
    Ok(v)
}

/// A position that is not (within 1 m) the planet centre.
pub fn off_centre_position(q: &Fields, name: &str) -> Result<DVec3, String> {
    let v = position(q, name)?;
    if v.length() < MIN_POSITION_M {
        return Err(format!(
            "`{name}` must be at least {MIN_POSITION_M} m from the planet centre"
        ));
    }
    Ok(v)
}

/// Refuses `v` (field `name`) more than [`MAX_DEPTH_BELOW_DATUM_M`] below
/// the datum sphere of radius `datum_radius_m`.
pub fn not_underground(v: DVec3, name: &str, datum_radius_m: f64) -> Result<DVec3, String> {
    let depth = datum_radius_m - v.length();
    if depth > MAX_DEPTH_BELOW_DATUM_M {
        return Err(format!(
            "`{name}` is {:.0} m below the datum: positions may lie at most {MAX_DEPTH_BELOW_DATUM_M} m below it (radius {datum_radius_m} m)",
            depth
        ));
    }
    Ok(v)
}

/// [`position`] no deeper than [`MAX_DEPTH_BELOW_DATUM_M`] below the datum.
pub fn position_above_floor(q: &Fields, name: &str, datum_radius_m: f64) -> Result<DVec3, String> {
    not_underground(position(q, name)?, name, datum_radius_m)
}

/// The fields every query may have.
pub const COMMON_KEYS: [&str; 2] = ["id", "kind"];

/// Refuses a field that is neither in [`COMMON_KEYS`] nor in `keys` (the
/// kind's own): a typo such as `"veiw"` would otherwise be ignored.
pub fn check_keys(q: &Fields, kind: &str, keys: &[&str]) -> Result<(), String> {
    match q
        .keys()
        .find(|k| !COMMON_KEYS.contains(&k.as_str()) && !keys.contains(&k.as_str()))
    {
        None => Ok(()),
        Some(k) => {
            let known: Vec<&str> = COMMON_KEYS.iter().chain(keys).copied().collect();
            Err(format!(
                "unknown field `{k}` for kind `{kind}` (it takes: {})",
                known.join(", ")
            ))
        }
    }
}

/// The fields each kind of `aresky query` takes besides `id` and `kind`.
pub fn query_keys(kind: &str) -> Option<&'static [&'static str]> {
    Some(match kind {
        "sky" => &["camera", "view", "sun"],
        "sky_to_point" => &["camera", "point", "sun"],
        "irradiance" => &["point", "normal", "sun"],
        "transmittance_to_top" => &["r", "mu"],
        "transmittance" => &["from", "to"],
        "solar_radiance" | "atmosphere" => &[],
        _ => return None,
    })
}

/// A direction of any non-zero length (normalised without overflow).
pub fn direction(q: &Fields, name: &str) -> Result<DVec3, String> {
    unit_direction(vector(q, name)?).ok_or_else(|| format!("`{name}` must be a non-zero direction"))
}

fn arr(v: DVec3) -> Value {
    json!(v.to_array())
}

/// Whether every number in `v` is finite (serde_json writes NaN as null).
pub fn all_finite(v: &Value) -> bool {
    match v {
        Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
        Value::Null => false,
        Value::Array(a) => a.iter().all(all_finite),
        Value::Object(o) => o.values().all(all_finite),
        Value::Bool(_) | Value::String(_) => true,
    }
}

/// The kinds of query, for error messages.
pub const KINDS: &str =
    "sky, sky_to_point, irradiance, transmittance_to_top, transmittance, solar_radiance, atmosphere";

/// Answers one query object: the fields of the answer, or why not.
pub fn answer(model: &AtmosphereModel, q: &Fields) -> Result<Fields, String> {
    let kind = field(q, "kind")?
        .as_str()
        .ok_or("`kind` must be a string")?;
    let keys = query_keys(kind).ok_or_else(|| format!("unknown kind `{kind}` ({KINDS})"))?;
    check_keys(q, kind, keys)?;
    let datum = model.datum_radius_m;
    let camera = |name| not_underground(off_centre_position(q, name)?, name, datum);
    let position = |name| position_above_floor(q, name, datum);
    let mut out = Map::new();
    match kind {
        "sky" => {
            let s = model.sky_radiance(
                camera("camera")?,
                direction(q, "view")?,
                direction(q, "sun")?,
            );
            out.insert("radiance".into(), arr(s.radiance));
            out.insert("transmittance".into(), arr(s.transmittance));
        }
        "sky_to_point" => {
            let s = model.sky_radiance_to_point(
                camera("camera")?,
                position("point")?,
                direction(q, "sun")?,
            );
            out.insert("radiance".into(), arr(s.radiance));
            out.insert("transmittance".into(), arr(s.transmittance));
        }
        "irradiance" => {
            let (sun, sky) = model.sun_and_sky_irradiance(
                camera("point")?,
                direction(q, "normal")?,
                direction(q, "sun")?,
            );
            out.insert("sun".into(), arr(sun));
            out.insert("sky".into(), arr(sky));
        }
        "transmittance_to_top" => {
            let r = number(q, "r")?;
            let mu = number(q, "mu")?;
            if !(-1.0..=1.0).contains(&mu) {
                return Err(format!("`mu` must lie in [-1, 1], got {mu}"));
            }
            let floor = datum - MAX_DEPTH_BELOW_DATUM_M;
            if !(r >= floor && r <= MAX_POSITION_M) {
                return Err(format!(
                    "`r` must lie in [{floor}, {MAX_POSITION_M:e}] metres (at most {MAX_DEPTH_BELOW_DATUM_M} m below the datum), got {r}"
                ));
            }
            out.insert(
                "transmittance".into(),
                arr(model.transmittance_to_top(r, mu)),
            );
        }
        "transmittance" => {
            let t = model.transmittance_between(position("from")?, position("to")?);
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
        other => unreachable!("`{other}`: query_keys knows only the kinds above"),
    }
    Ok(out)
}

/// Answers one input line (1-based `line_number`, raw bytes: invalid UTF-8
/// is an error for that line only). Returns the answer object and whether
/// it is an error. `None` for a blank line, which gets no answer.
pub fn answer_line(
    model: &AtmosphereModel,
    line: &[u8],
    line_number: usize,
) -> Option<(Value, bool)> {
    answer_line_with(line, line_number, |q| answer(model, q))
}

/// [`answer_line`] with another answering function (`aresky truth` uses
/// the same lines): the line's id is echoed, errors are prefixed with the
/// line number, and an answer with a non-finite number becomes an error.
pub fn answer_line_with(
    line: &[u8],
    line_number: usize,
    answer: impl Fn(&Fields) -> Result<Fields, String>,
) -> Option<(Value, bool)> {
    let err = |e: String| format!("line {line_number}: {e}");
    let checked = |q: &Fields| {
        let out = answer(q)?;
        let v = Value::Object(out);
        if !all_finite(&v) {
            return Err(format!("the result is not finite for these inputs: {v}"));
        }
        let Value::Object(out) = v else {
            unreachable!("built as an object")
        };
        Ok(out)
    };
    let (id, result) = match std::str::from_utf8(line) {
        Err(e) => (None, Err(err(format!("not valid UTF-8: {e}")))),
        Ok(text) if text.trim().is_empty() => return None,
        Ok(text) => match serde_json::from_str::<Value>(text) {
            Ok(Value::Object(q)) => (q.get("id").cloned(), checked(&q).map_err(err)),
            Ok(_) => (None, Err(err("a query must be a JSON object".into()))),
            Err(e) => (None, Err(err(format!("invalid JSON: {e}")))),
        },
    };
    // An answer has an id only where its query had one (never `null`).
    let mut obj = Map::new();
    if let Some(id) = id.filter(|id| !id.is_null()) {
        obj.insert("id".into(), id);
    }
    let failed = result.is_err();
    match result {
        Ok(fields) => obj.extend(fields),
        Err(e) => {
            obj.insert("error".into(), Value::String(e));
        }
    }
    Some((Value::Object(obj), failed))
}
