//! `aresky truth`'s protocol: the JSON-Lines queries of `aresky query`
//! (`sky`, `sky_to_point`, `irradiance`, `transmittance`), answered by
//! Monte Carlo with, per channel, `radiance` (all orders; paths cut at 60
//! events), `standard_error`, `orders` (orders 1–10) and
//! `orders_standard_error`, `peak_only` (orders ≥ 2 of light scattered
//! only inside the forward peak, θ < `peak_angle_deg`, the angle at which
//! default tables truncate it: the light δ-M counts as the direct beam),
//! `largest_path_share`, `paths` and `outlier_dominated`
//! ([`Estimate::outlier_dominated`]).

use crate::{Estimate, Reference, StopRule};
use aresky_atmosphere::evaluate::query::{
    answer_line_with, check_keys, direction, not_underground, off_centre_position,
    position_above_floor, query_keys, Fields,
};
use glam::DVec3;
use serde_json::{json, Value};

fn arr(v: DVec3) -> Value {
    json!(v.to_array())
}

fn put_estimate(out: &mut Fields, key: &str, e: &Estimate, peak_deg: DVec3) {
    let list = |v: &[DVec3]| Value::Array(v.iter().map(|o| arr(*o)).collect());
    out.insert(key.into(), arr(e.mean));
    out.insert("standard_error".into(), arr(e.standard_error));
    out.insert("orders".into(), list(&e.orders));
    out.insert(
        "orders_standard_error".into(),
        list(&e.orders_standard_error),
    );
    out.insert("peak_only".into(), arr(e.peak));
    out.insert("peak_angle_deg".into(), arr(peak_deg));
    out.insert("paths".into(), json!(e.paths));
    out.insert("largest_path_share".into(), arr(e.largest_path_share()));
    out.insert("outlier_dominated".into(), json!(e.outlier_dominated()));
}

/// The kinds `aresky truth` answers.
pub const KINDS: &str = "sky, sky_to_point, irradiance, transmittance";

/// Answers one query; `stream` (the line number) seeds its paths.
pub fn answer(
    reference: &Reference,
    q: &Fields,
    rule: &StopRule,
    stream: u64,
) -> Result<Fields, String> {
    let kind = q
        .get("kind")
        .ok_or("missing field `kind`")?
        .as_str()
        .ok_or("`kind` must be a string")?;
    let keys = match kind {
        "sky" | "sky_to_point" | "irradiance" | "transmittance" => {
            query_keys(kind).expect("a query kind")
        }
        other => return Err(format!("unknown kind `{other}` ({KINDS})")),
    };
    check_keys(q, kind, keys)?;
    let datum = reference.params().bottom_radius_m;
    let camera = |name| not_underground(off_centre_position(q, name)?, name, datum);
    let position = |name| position_above_floor(q, name, datum);
    let peak_deg = reference.peak_angles().map(f64::to_degrees);
    let mut out = Fields::new();
    match kind {
        "sky" => {
            let (e, t) = reference.sky(
                camera("camera")?,
                direction(q, "view")?,
                direction(q, "sun")?,
                rule,
                stream,
            );
            put_estimate(&mut out, "radiance", &e, peak_deg);
            out.insert("transmittance".into(), arr(t));
        }
        "sky_to_point" => {
            let (e, t) = reference.sky_to_point(
                camera("camera")?,
                position("point")?,
                direction(q, "sun")?,
                rule,
                stream,
            );
            put_estimate(&mut out, "radiance", &e, peak_deg);
            out.insert("transmittance".into(), arr(t));
        }
        "irradiance" => {
            let (sun, sky) = reference.irradiance(
                camera("point")?,
                direction(q, "normal")?,
                direction(q, "sun")?,
                rule,
                stream,
            );
            out.insert("sun".into(), arr(sun));
            put_estimate(&mut out, "sky", &sky, peak_deg);
        }
        "transmittance" => {
            let t = reference.transmittance(position("from")?, position("to")?);
            out.insert("transmittance".into(), arr(t));
        }
        other => unreachable!("`{other}`: refused above"),
    }
    Ok(out)
}

/// Answers one input line (see `aresky_atmosphere::evaluate::query`).
pub fn answer_line(
    reference: &Reference,
    line: &[u8],
    line_number: usize,
    rule: &StopRule,
) -> Option<(Value, bool)> {
    answer_line_with(line, line_number, |q| {
        answer(reference, q, rule, line_number as u64)
    })
}
