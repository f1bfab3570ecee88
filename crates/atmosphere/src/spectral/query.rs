//! `aresky query` for a spectral atmosphere: each group answers as a
//! three-wavelength atmosphere does, the groups' per-channel values become
//! one value per wavelength (ascending, as the atmosphere lists them), and
//! photometric quantities are added: `luminance` (cd m⁻²) and `xyz` (CIE
//! 1931 2°, Y = luminance) for radiances, `sun_illuminance` and
//! `sky_illuminance` (lux) for irradiances.

use super::SpectralModel;
use crate::evaluate::query::{answer as answer_group, Fields};
use serde_json::{json, Value};

/// The numbers of a 3-element JSON array.
fn triple(v: &Value) -> Option<[f64; 3]> {
    let a = v.as_array()?;
    (a.len() == 3)
        .then(|| a.iter().map(Value::as_f64).collect::<Option<Vec<_>>>())
        .flatten()
        .map(|v| [v[0], v[1], v[2]])
}

/// Answers one query object for `model`.
pub fn answer(model: &SpectralModel, q: &Fields) -> Result<Fields, String> {
    let answers = model
        .groups
        .iter()
        .map(|g| answer_group(g, q))
        .collect::<Result<Vec<_>, _>>()?;
    let set = &model.atmosphere.wavelengths_nm;
    let mut out = answers[0].clone();
    for (key, value) in out.iter_mut() {
        if triple(value).is_none() {
            continue;
        }
        let triples = answers
            .iter()
            .map(|a| a.get(key).and_then(triple).map(glam::DVec3::from_array))
            .collect::<Option<Vec<_>>>()
            .ok_or("groups answered differently")?;
        *value = json!(set.from_groups(|g| triples[g]));
    }
    let spectrum = |key: &str| -> Option<Vec<f64>> {
        out.get(key)?
            .as_array()?
            .iter()
            .map(Value::as_f64)
            .collect::<Option<Vec<_>>>()
    };
    let scale = model.candela_per_unit();
    let kind = q.get("kind").and_then(Value::as_str).unwrap_or_default();
    let mut extra = Vec::new();
    match kind {
        "sky" | "sky_to_point" | "solar_radiance" => {
            if let Some(l) = spectrum("radiance") {
                let xyz = model.xyz(&l).map(|v| v * scale);
                extra.push(("luminance", json!(xyz[1])));
                extra.push(("xyz", json!(xyz)));
            }
        }
        "irradiance" => {
            for (key, name) in [("sun", "sun_illuminance"), ("sky", "sky_illuminance")] {
                if let Some(e) = spectrum(key) {
                    extra.push((name, json!(model.xyz(&e)[1] * scale)));
                }
            }
        }
        _ => {}
    }
    if kind == "atmosphere" {
        out.insert("name".into(), json!(model.atmosphere.name));
    }
    for (k, v) in extra {
        out.insert(k.into(), v);
    }
    Ok(out)
}
