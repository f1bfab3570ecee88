//! Every built-in scene, rendered small, against what the photographs and
//! the measured facts (`shared/reference`) say: lit ground under a bright
//! sky, a butterscotch day sky on Mars, a blue sunset aureole.

mod common;

use aresky_atmosphere::physics::spectra::cie_1931_2deg;
use aresky_scene::scene::BUILTIN_NAMES;
use common::{exr_channels, Channels};
use std::path::Path;
use std::process::{Command, Output};

fn aresky(args: &[&str], cache: &Path, stdin: Option<&str>) -> Output {
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_aresky"))
        .args(args)
        .env("ARESKY_CACHE_DIR", cache)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut input = child.stdin.take().unwrap();
    input.write_all(stdin.unwrap_or("").as_bytes()).unwrap();
    drop(input);
    let o = child.wait_with_output().unwrap();
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn channel<'a>(c: &'a [(String, Vec<f32>)], name: &str) -> &'a [f32] {
    &c.iter().find(|(n, _)| n == name).unwrap().1
}

/// Linear sRGB → CIE xy (IEC 61966-2-1 matrix).
fn xy(rgb: [f64; 3]) -> [f64; 2] {
    let x = 0.4124 * rgb[0] + 0.3576 * rgb[1] + 0.1805 * rgb[2];
    let y = 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
    let z = 0.0193 * rgb[0] + 0.1192 * rgb[1] + 0.9505 * rgb[2];
    [x / (x + y + z), y / (x + y + z)]
}

/// Dominant wavelength (nm) and excitation purity of chromaticity `c`
/// against the D65 white: where the ray from the white through `c` meets
/// the CIE 1931 spectral locus (380–700 nm, 0.25 nm steps).
fn dominant_wavelength(c: [f64; 2]) -> (f64, f64) {
    let white = [0.3127, 0.3290];
    let cmf = cie_1931_2deg();
    let angle = |p: [f64; 2]| (p[1] - white[1]).atan2(p[0] - white[0]);
    let target = angle(c);
    let mut best = (f64::INFINITY, 0.0, 0.0);
    for i in 0..=1280 {
        let nm = 380.0 + 0.25 * i as f64;
        let v = [cmf[0].at(nm), cmf[1].at(nm), cmf[2].at(nm)];
        let s = v[0] + v[1] + v[2];
        let p = [v[0] / s, v[1] / s];
        let mut d = (angle(p) - target).abs();
        d = d.min(std::f64::consts::TAU - d);
        if d < best.0 {
            let r = |q: [f64; 2]| ((q[0] - white[0]).powi(2) + (q[1] - white[1]).powi(2)).sqrt();
            best = (d, nm, r(c) / r(p));
        }
    }
    (best.1, best.2)
}

/// A built-in scene at 96×54 on small tables, CPU, undithered; returns the
/// PNG's pixels and the EXR's channels.
fn render(name: &str, dir: &Path) -> (Vec<[u8; 3]>, Channels) {
    let (png, exr) = (
        dir.join(format!("{name}.png")),
        dir.join(format!("{name}.exr")),
    );
    let args = [
        "render",
        name,
        "-o",
        png.to_str().unwrap(),
        "--exr",
        exr.to_str().unwrap(),
        "--width",
        "96",
        "--height",
        "54",
        "--resolution",
        "small",
        "--device",
        "cpu",
        "--no-dither",
    ];
    aresky(&args, dir, None);
    let img = image::open(&png).unwrap().to_rgb8();
    let pixels = img.pixels().map(|p| p.0).collect();
    (pixels, exr_channels(&exr))
}

/// The measured day sky (Maki 1999; Bell 2006): "yellowish brown",
/// "butterscotch", Munsell hues around 10YR. 5YR–5Y, the yellow-red to
/// yellow hues of every "yellowish brown" and "brownish orange" of the
/// ISCC–NBS names, have dominant wavelengths of about 577–595 nm; a brown
/// is neither grey nor saturated: excitation purity 0.1–0.6.
const BUTTERSCOTCH_NM: (f64, f64) = (575.0, 597.0);
const BUTTERSCOTCH_PURITY: (f64, f64) = (0.1, 0.6);

#[test]
fn built_in_scenes_have_lit_ground_and_a_butterscotch_day_sky_on_mars() {
    let dir = tempfile::tempdir().unwrap();
    for name in BUILTIN_NAMES {
        let (png, exr) = render(name, dir.path());
        let distance = channel(&exr, "Z");
        let sky: Vec<usize> = (0..png.len())
            .filter(|&i| !distance[i].is_finite())
            .collect();
        let ground: Vec<usize> = (0..png.len())
            .filter(|&i| distance[i].is_finite())
            .collect();
        let bright = |i: &usize| *png[*i].iter().max().unwrap();
        let sky_level = sky.iter().map(|i| bright(i) as f64).sum::<f64>() / sky.len().max(1) as f64;
        let black = ground.iter().filter(|i| bright(i) < 2).count();
        let fraction = black as f64 / ground.len().max(1) as f64;
        println!(
            "{name}: sky {sky_level:.1}/255, {} ground pixels, {:.2} % below 2/255",
            ground.len(),
            100.0 * fraction
        );
        if sky_level > 20.0 {
            assert!(
                fraction <= 0.01,
                "{name}: {:.1} % of the ground is black",
                100.0 * fraction
            );
        }
        // The Mars day skies: the mean sky colour, linear sRGB.
        if ["mars-noon", "mars-noon-jezero", "mars-mount-sharp"].contains(&name) {
            let mean = |c: &str| {
                let v = channel(&exr, c);
                sky.iter().map(|&i| v[i] as f64).sum::<f64>() / sky.len() as f64
            };
            let c = xy([mean("R"), mean("G"), mean("B")]);
            let (nm, purity) = dominant_wavelength(c);
            println!(
                "  day sky xy ({:.4}, {:.4}): {nm:.1} nm, purity {purity:.2}",
                c[0], c[1]
            );
            assert!(
                (BUTTERSCOTCH_NM.0..=BUTTERSCOTCH_NM.1).contains(&nm)
                    && (BUTTERSCOTCH_PURITY.0..=BUTTERSCOTCH_PURITY.1).contains(&purity),
                "{name}: xy {c:?} ({nm} nm, purity {purity}) is not butterscotch"
            );
        }
    }
}

/// Unit vector at `elevation_deg` above the horizon, `azimuth_deg` from
/// +x toward +y, for a camera on the +z axis.
fn dir(elevation_deg: f64, azimuth_deg: f64) -> [f64; 3] {
    let (e, a) = (elevation_deg.to_radians(), azimuth_deg.to_radians());
    [e.cos() * a.cos(), e.cos() * a.sin(), e.sin()]
}

/// Blue over red (linear sRGB) of a query answer's `xyz`.
fn blue_over_red(answer: &serde_json::Value) -> f64 {
    let x: Vec<f64> = answer["xyz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let r = 3.2406 * x[0] - 1.5372 * x[1] - 0.4986 * x[2];
    let b = 0.0557 * x[0] - 0.2040 * x[1] + 1.0570 * x[2];
    b / r
}

/// At the sunsets of sol 956 (Curiosity) and sol 24 (Pathfinder), from the
/// sun of the date and the site's ground: the sky within 3° of the sun is
/// bluer than sunlight (blue/red relative to the sun's > 1), and 90° from
/// it redder (< 0.7).
#[test]
fn sunset_skies_have_a_blue_aureole_and_are_red_away_from_the_sun() {
    let dir_path = tempfile::tempdir().unwrap();
    let cache = dir_path.path();
    for (scene, utc, site, ground_m) in [
        (
            "mars-sunset-gale-sol956",
            "2015-04-15T15:52:00Z",
            "gale",
            -4510.0,
        ),
        (
            "mars-pathfinder-sol24",
            "1997-07-28T23:36:00Z",
            "ares-vallis",
            -3740.0,
        ),
    ] {
        let sun = aresky(&["sun", "--utc", utc, "--site", site], cache, None);
        let sun: serde_json::Value = serde_json::from_slice(&sun.stdout).unwrap();
        let elevation = 90.0 - sun["solar_zenith"].as_f64().unwrap();
        assert!(
            (0.5..6.0).contains(&elevation),
            "{scene}: sun {elevation}° up"
        );
        let r = 3_389_500.0 + ground_m + 2.0;
        let s = dir(elevation, 0.0);
        let mut lines = vec![serde_json::json!({"id": "sun", "kind": "solar_radiance"})];
        for (id, e, a) in [
            ("1.5", elevation + 1.5, 0.0),
            ("3", elevation + 3.0, 0.0),
            ("side 2", elevation, 2.0),
            ("90", elevation, 90.0),
        ] {
            lines.push(serde_json::json!({
                "id": id, "kind": "sky", "camera": [0.0, 0.0, r], "view": dir(e, a), "sun": s
            }));
        }
        let input: String = lines.iter().map(|l| format!("{l}\n")).collect();
        let ground = format!("{ground_m}");
        let out = aresky(
            &[
                "query",
                "--atmosphere",
                "mars",
                "--orders",
                "auto",
                "--resolution",
                "small",
                "--ground-elevation-m",
                &ground,
            ],
            cache,
            Some(&input),
        );
        let answers: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout)
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        let sun_ratio = blue_over_red(&answers[0]);
        for a in &answers[1..] {
            let id = a["id"].as_str().unwrap();
            let relative = blue_over_red(a) / sun_ratio;
            println!("{scene} (sun {elevation:.2}° up): {id}° from the sun, blue/red ÷ the sun's {relative:.3}");
            if id == "90" {
                assert!(relative < 0.7, "{scene}: 90° from the sun {relative}");
            } else {
                assert!(relative > 1.0, "{scene}: {id}° from the sun {relative}");
            }
        }
    }
}

/// A ground outside the atmosphere is refused, naming the option.
#[test]
fn an_impossible_ground_elevation_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    for bad in ["1e6", "-2e5", "NaN"] {
        let o = Command::new(env!("CARGO_BIN_EXE_aresky"))
            .args([
                "query",
                "--atmosphere",
                "mars",
                "--resolution",
                "small",
                "--orders",
                "1",
            ])
            .args(["--ground-elevation-m", bad])
            .env("ARESKY_CACHE_DIR", dir.path())
            .stdin(std::process::Stdio::null())
            .output()
            .unwrap();
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{bad}: accepted");
        assert!(
            e.contains("--ground-elevation-m") && e.contains("ground_elevation_m"),
            "{bad}: {e}"
        );
        assert!(!e.contains("panicked"), "{e}");
    }
}

#[test]
fn render_help_names_every_built_in_scene() {
    let dir = tempfile::tempdir().unwrap();
    let o = aresky(&["render", "--help"], dir.path(), None);
    let help = String::from_utf8_lossy(&o.stdout).replace(['\n', ' '], "");
    for name in BUILTIN_NAMES {
        assert!(help.contains(name), "`aresky render --help` lacks {name}");
    }
}
