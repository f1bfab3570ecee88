//! The fuzz targets: one function per input format, bytes in.

use aresky_atmosphere::evaluate::query::answer_line;
use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::file::{parse_atmosphere_toml, to_toml_string};
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::scattering_density::DensityQuadrature;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_atmosphere::tables::TableResolution;
use aresky_composite::{composite, CompositeSettings, Inputs, LinearImage, Unprojector};
use glam::DVec3;
use serde_json::Value;
use std::path::Path;
use std::sync::OnceLock;

/// The target names, in the order of `seeds/`.
pub const NAMES: [&str; 9] = [
    "atmosphere_toml",
    "phase_table",
    "scene_toml",
    "camera_toml",
    "exr_input",
    "npy_table",
    "manifest_json",
    "query_line",
    "composite_inputs",
];

/// Runs the target called `name` on `data`.
pub fn run(name: &str, data: &[u8]) {
    match name {
        "atmosphere_toml" => atmosphere_toml(data),
        "phase_table" => phase_table(data),
        "scene_toml" => scene_toml(data),
        "camera_toml" => camera_toml(data),
        "exr_input" => exr_input(data),
        "npy_table" => npy_table(data),
        "manifest_json" => manifest_json(data),
        "query_line" => query_line(data),
        "composite_inputs" => composite_inputs(data),
        other => panic!("no fuzz target `{other}`"),
    }
}

/// Table sizes a fuzzer can afford per input (milliseconds).
fn tiny_settings() -> PrecomputeSettings {
    PrecomputeSettings {
        resolution: TableResolution {
            transmittance_mu: 16,
            transmittance_r: 4,
            irradiance_mu_s: 4,
            irradiance_r: 2,
            scattering_r: 2,
            scattering_mu: 4,
            scattering_mu_s: 2,
            scattering_nu: 2,
        },
        scattering_orders: 2,
        transmittance_gauss_order: 2,
        scattering_gauss_order: 2,
        density: DensityQuadrature {
            polar: 4,
            azimuth: 4,
            kernel_polar_subsamples: 1,
            kernel_azimuth_samples: 8,
        },
        irradiance_polar: 2,
        irradiance_azimuth: 4,
        ..PrecomputeSettings::with_orders(2)
    }
}

/// A small Mars model, computed once per process.
fn model() -> &'static AtmosphereModel {
    static M: OnceLock<AtmosphereModel> = OnceLock::new();
    M.get_or_init(|| {
        let p = preset("mars-collienne").expect("preset");
        let s = PrecomputeSettings {
            resolution: TableResolution::small(),
            ..PrecomputeSettings::with_orders(2)
        };
        AtmosphereModel::new(p.clone(), precompute(&p, &s, &|_| {}).expect("tables"))
    })
}

fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}

fn assert_finite(what: &str, v: DVec3) {
    assert!(v.is_finite(), "{what}: {v}");
}

/// Atmosphere TOML: parse; an accepted file writes back to itself, has
/// finite coefficients and phase, and precomputes to finite tables or a
/// named error.
pub fn atmosphere_toml(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let Ok(p) = parse_atmosphere_toml(text, "fuzz.toml") else {
        return;
    };
    let back = parse_atmosphere_toml(&to_toml_string(&p), "round-trip")
        .expect("an accepted atmosphere writes back to a valid file");
    // Dust's Mie coefficients are rederived on parse, to rounding.
    if p.dust.is_none() {
        assert_eq!(back, p, "round trip");
    }
    for h in [0.0, 1.0, 1e3, 1e5, p.top_radius_m - p.bottom_radius_m] {
        assert_finite("extinction", p.extinction_at(h));
    }
    for nu in [-1.0, -0.3, 0.0, 0.7, 1.0] {
        assert_finite("mie phase", p.mie_phase(nu));
    }
    if let Ok(t) = precompute(&p, &tiny_settings(), &|_| {}) {
        for (name, d) in [
            ("optical depth", &t.optical_depth.data),
            ("irradiance", &t.irradiance.data),
            ("scattering", &t.scattering.data),
            ("single mie", &t.single_mie_scattering.data),
        ] {
            assert!(d.iter().all(|v| v.is_finite()), "{name} table not finite");
        }
    }
}

/// A tabulated aerosol phase function (the `phase = { model = "tabulated",
/// … }` value of an atmosphere file): accepted tables evaluate finite and
/// non-negative at every angle.
pub fn phase_table(data: &[u8]) {
    let Some(phase) = text(data) else { return };
    if phase.contains('\n') {
        return; // one TOML value
    }
    let file = format!(
        "name = \"phase\"\nbottom_radius = 3389500.0\ntop_radius = 3469500.0\n\
         wavelengths = [680.0, 550.0, 440.0]\nsolar_irradiance = [0.6, 0.6, 0.6]\n\
         sun_angular_radius = 0.003\nmax_sun_zenith_angle = 120.0\nground_albedo = [0.2, 0.2, 0.2]\n\
         [mie]\nscattering = [3e-6, 3e-6, 3e-6]\nextinction = [3e-6, 3e-6, 3e-6]\n\
         phase = {phase}\ndensity = [{{ exp_term = 1.0, exp_scale = -3.125e-4 }}]\n"
    );
    let Ok(p) = parse_atmosphere_toml(&file, "phase.toml") else {
        return;
    };
    for i in 0..=360 {
        let nu = (i as f64 * std::f64::consts::PI / 360.0).cos();
        let v = p.mie_phase(nu);
        assert!(v.is_finite() && v.min_element() >= 0.0, "phase({nu}) = {v}");
    }
}

/// Scene TOML: accepted scenes place an invertible camera in every frame
/// of their sequence, with a finite sun.
pub fn scene_toml(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let Ok(scene) = aresky_scene::Scene::parse(text, "fuzz.toml") else {
        return;
    };
    let n = if scene.sequence.is_some() { 3 } else { 1 };
    for i in 0..n {
        let Ok((camera, sun)) = scene.at_frame(i, n) else {
            continue;
        };
        for radius in [3389500.0, 6360000.0] {
            let placed = camera.place(radius, 0.0);
            Unprojector::new(&placed.frame).expect("a placed camera is invertible");
            if let Ok((s, factor)) = sun.direction(&placed) {
                assert!(s.is_finite() && factor.is_finite(), "sun {s} × {factor}");
            }
        }
    }
}

/// Camera TOML of `aresky composite`: an accepted camera composites a
/// small frame to finite pixels, or is refused with an error.
pub fn camera_toml(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let Ok((camera, planet)) = aresky_cli::camera_file::parse_camera(text, Path::new("cam.toml"))
    else {
        return;
    };
    let (w, h) = (4, 3);
    let color = LinearImage {
        width: w,
        height: h,
        data: vec![[0.02, 0.01, 0.005]; w * h],
    };
    let far = camera.depth.far_plane_depth() as f32;
    let depth: Vec<f32> = (0..w * h)
        .map(|i| [far, 0.5, 0.9, 0.999, 1e-4, 0.0][i % 6])
        .collect();
    let settings = CompositeSettings::new(DVec3::new(0.3, 0.2, 0.9));
    let inputs = Inputs {
        color: &color,
        depth: &depth,
        normals: None,
        sun_visibility: None,
    };
    if let Ok(img) = composite(model(), &camera, &planet, &settings, &inputs) {
        for px in &img.data {
            assert!(px.iter().all(|v| v.is_finite()), "pixel {px:?}");
        }
    }
}

/// EXR inputs: decoded images have as many samples as pixels per channel.
pub fn exr_input(data: &[u8]) {
    let path = Path::new("in.exr");
    let Ok(img) = aresky_cli::image_io::ExrChannels::parse(data, path) else {
        return;
    };
    for (name, c) in &img.channels {
        assert_eq!(c.len(), img.width * img.height, "channel {name}");
    }
    if let Ok(rgb) = img.rgb(path) {
        assert_eq!(rgb.data.len(), img.width * img.height);
    }
}

/// `.npy` tables: a decoded array has as many values as its shape says.
pub fn npy_table(data: &[u8]) {
    let Ok((shape, values)) = aresky_atmosphere::io::npy::decode_f32(data, Path::new("t.npy"))
    else {
        return;
    };
    let n = shape
        .iter()
        .try_fold(1usize, |a, &d| a.checked_mul(d))
        .expect("an accepted shape does not overflow");
    assert_eq!(n, values.len(), "shape {shape:?}");
}

/// Table-folder manifests: accepted ones name their tables and settings.
pub fn manifest_json(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let Ok(m) = aresky_atmosphere::io::table_files::parse_manifest(text, Path::new("m.json"))
    else {
        return;
    };
    // The settings a manifest carries are checked before they are used.
    let _ = m.settings.validate();
    let _ = parse_atmosphere_toml(&m.atmosphere_toml, "manifest");
}

/// Query lines: every line gets one answer, never a null number.
pub fn query_line(data: &[u8]) {
    let Some((answer, failed)) = answer_line(model(), data, 1) else {
        return;
    };
    let obj = answer.as_object().expect("an answer is an object");
    assert!(obj.get("id").is_none_or(|id| !id.is_null()), "a null id");
    assert_eq!(failed, obj.contains_key("error"));
    fn finite(v: &Value) -> bool {
        match v {
            Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
            Value::Null => false,
            Value::Array(a) => a.iter().all(finite),
            Value::Object(o) => o.values().all(finite),
            _ => true,
        }
    }
    for (k, v) in obj {
        if k != "id" {
            assert!(finite(v), "{k} = {v} in {answer}");
        }
    }
}

/// Splits `aresky composite`'s three EXR inputs out of one fuzz input:
/// two little-endian u32 lengths (colour, depth), then the colour, the
/// depth and the normals bytes. See [`composite_inputs_seed`].
pub fn split_composite_inputs(data: &[u8]) -> Option<[&[u8]; 3]> {
    let len = |i: usize| -> Option<usize> {
        Some(u32::from_le_bytes(data.get(4 * i..4 * i + 4)?.try_into().ok()?) as usize)
    };
    let (a, b) = (len(0)?, len(1)?);
    let rest = data.get(8..)?;
    let color = rest.get(..a)?;
    let depth = rest.get(a..a.checked_add(b)?)?;
    let normals = &rest[a + b..];
    Some([color, depth, normals])
}

/// A seed of [`composite_inputs`] from three EXR files.
pub fn composite_inputs_seed(color: &[u8], depth: &[u8], normals: &[u8]) -> Vec<u8> {
    let mut v = Vec::new();
    v.extend_from_slice(&(color.len() as u32).to_le_bytes());
    v.extend_from_slice(&(depth.len() as u32).to_le_bytes());
    for part in [color, depth, normals] {
        v.extend_from_slice(part);
    }
    v
}

/// The largest frame the composite target composites (a fuzzer's input
/// must take milliseconds; larger ones are only decoded and checked).
const COMPOSITE_FUZZ_MAX_PIXELS: usize = 4096;

/// `aresky composite`'s colour, depth and normals EXRs together, through
/// the command's own assembly (`CompositeBuffers::from_exr`) and the
/// composite in both surface modes with the exported camera: each is
/// refused with an error or gives finite pixels.
pub fn composite_inputs(data: &[u8]) {
    use aresky_cli::composite_cmd::CompositeBuffers;
    use aresky_cli::image_io::ExrChannels;
    use aresky_composite::SurfaceMode;
    let Some([c, d, n]) = split_composite_inputs(data) else {
        return;
    };
    let paths = [
        Path::new("color.exr"),
        Path::new("depth.exr"),
        Path::new("normals.exr"),
    ];
    let (Ok(color), Ok(depth)) = (
        ExrChannels::parse(c, paths[0]),
        ExrChannels::parse(d, paths[1]),
    ) else {
        return;
    };
    let normals = match n.is_empty() {
        true => None,
        false => match ExrChannels::parse(n, paths[2]) {
            Ok(x) => Some((x, paths[2])),
            Err(_) => return,
        },
    };
    let Ok(buffers) = CompositeBuffers::from_exr((color, paths[0]), (depth, paths[1]), normals)
    else {
        return;
    };
    let (w, h) = (buffers.color.width, buffers.color.height);
    assert_eq!(buffers.depth.len(), w * h, "depth samples");
    if let Some(n) = &buffers.normals {
        assert_eq!(n.len(), w * h, "normal samples");
    }
    if w * h > COMPOSITE_FUZZ_MAX_PIXELS {
        return;
    }
    let (camera, planet) = aresky_cli::camera_file::parse_camera(
        include_str!("../seeds/camera_toml/reversed-z.toml"),
        Path::new("camera.toml"),
    )
    .expect("the seed camera parses");
    for surface in [SurfaceMode::LitColor, SurfaceMode::Albedo] {
        let settings = CompositeSettings {
            surface,
            ..CompositeSettings::new(DVec3::new(0.3, 0.2, 0.9))
        };
        if let Ok(img) = composite(model(), &camera, &planet, &settings, &buffers.inputs()) {
            for px in &img.data {
                assert!(
                    px.iter().all(|v| v.is_finite()),
                    "pixel {px:?} ({surface:?})"
                );
            }
        }
    }
}
