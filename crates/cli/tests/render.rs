//! `aresky render` and `aresky composite` end to end, and their bad input.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn aresky(args: &[&str], cache: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_aresky"))
        .args(args)
        .env("ARESKY_CACHE_DIR", cache)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The mars-noon scene at 64×36 with 2 orders, written to `dir`.
fn small_scene(dir: &Path, extra: &str) -> PathBuf {
    let text = include_str!("../../../scenes/mars-noon.toml")
        .replace("orders = \"auto\"", "orders = 2")
        .replace("width = 1280", "width = 64")
        .replace("height = 720", "height = 36");
    let path = dir.join("scene.toml");
    std::fs::write(&path, format!("{text}\n{extra}")).unwrap();
    path
}

/// `aresky render SCENE -o PNG --resolution small --device cpu EXTRA…`
fn render_small(scene: &Path, png: &Path, extra: &[&str], cache: &Path) -> Output {
    let mut args = vec![
        "render",
        scene.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
        "--resolution",
        "small",
        "--device",
        "cpu",
    ];
    args.extend_from_slice(extra);
    aresky(&args, cache)
}

fn exr_rgb(path: &Path) -> (Vec<String>, Vec<Vec<f32>>) {
    common::exr_channels(path).into_iter().unzip()
}

/// Runs the exported `aresky composite` command `cmd` into `out` and checks
/// that it gives the rendered colour channels (EXR order B G R).
fn assert_composite_reproduces(cmd: &str, out: &Path, rendered: &[Vec<f32>], cache: &Path) {
    let mut args: Vec<String> = cmd.split_whitespace().skip(1).map(String::from).collect();
    let n = args.len();
    args[n - 1] = out.to_str().unwrap().to_string();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = aresky(&args, cache);
    assert!(o.status.success(), "{}", stderr(&o));
    let (_, again) = exr_rgb(out);
    for c in 0..3 {
        for (a, b) in again[c].iter().zip(&rendered[c]) {
            assert!((a - b).abs() <= 1e-6 * b.abs().max(1e-6), "{a} vs {b}");
        }
    }
}

#[test]
fn render_then_composite_reproduces_the_image() {
    let dir = tempfile::tempdir().unwrap();
    let scene = small_scene(dir.path(), "");
    let png = dir.path().join("out.png");
    let exr = dir.path().join("out.exr");
    let inputs = dir.path().join("inputs");
    // The three-wavelength path (the spectral one has its own test below).
    let o = render_small(
        &scene,
        &png,
        &[
            "--wavelengths",
            "rgb",
            "--exr",
            exr.to_str().unwrap(),
            "--export-inputs",
            inputs.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(&png).unwrap();
    assert_eq!((img.width(), img.height()), (64, 36));
    let (names, rendered) = exr_rgb(&exr);
    assert_eq!(names, ["B", "G", "R", "Z"]);
    // The renderer's own buffers through `aresky composite` give the same image.
    let cmd = std::fs::read_to_string(inputs.join("composite-command.txt")).unwrap();
    assert_composite_reproduces(
        &cmd,
        &dir.path().join("composited.exr"),
        &rendered,
        dir.path(),
    );
    // Sky at the top is brighter in red than in blue (butterscotch Mars).
    let (r, b) = (rendered[2][10], rendered[0][10]);
    assert!(r > b, "Mars sky: red {r} must exceed blue {b}");
}

/// Linear sRGB → CIE xy (IEC 61966-2-1).
fn xy(rgb: [f64; 3]) -> [f64; 2] {
    let m = [
        [0.4124, 0.3576, 0.1805],
        [0.2126, 0.7152, 0.0722],
        [0.0193, 0.1192, 0.9505],
    ];
    let xyz: Vec<f64> = m
        .iter()
        .map(|r| r[0] * rgb[0] + r[1] * rgb[1] + r[2] * rgb[2])
        .collect();
    let s: f64 = xyz.iter().sum();
    [xyz[0] / s, xyz[1] / s]
}

#[test]
fn a_spectral_render_is_reproduced_by_composite_and_its_sky_is_butterscotch() {
    let dir = tempfile::tempdir().unwrap();
    let scene = small_scene(dir.path(), "");
    let (png, exr) = (dir.path().join("s.png"), dir.path().join("s.exr"));
    let inputs = dir.path().join("inputs");
    let o = render_small(
        &scene,
        &png,
        &[
            "--wavelengths",
            "15",
            "--exr",
            exr.to_str().unwrap(),
            "--export-inputs",
            inputs.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let (_, rendered) = exr_rgb(&exr);
    let cmd = std::fs::read_to_string(inputs.join("composite-command.txt")).unwrap();
    assert!(cmd.contains("--wavelengths 15"), "{cmd}");
    assert_composite_reproduces(&cmd, &dir.path().join("c.exr"), &rendered, dir.path());
    // The sky near the top of the frame (τ 0.5, sun high): yellowish-brown,
    // x and y above the D65 white's (0.3127, 0.3290).
    let sky = [rendered[2][10], rendered[1][10], rendered[0][10]].map(f64::from);
    let [x, y] = xy(sky);
    println!("spectral sky xy {x:.4} {y:.4}");
    assert!(x > 0.33 && y > 0.33 && x < 0.45, "xy {x} {y}");
    // The same frame as photometric CIE XYZ: Y = the sRGB image's Y ×
    // 683 lm/W × ∫ȳ over the 15 bins.
    let xyz_exr = dir.path().join("xyz.exr");
    let o = render_small(
        &scene,
        &dir.path().join("xyz.png"),
        &[
            "--wavelengths",
            "15",
            "--color-space",
            "xyz",
            "--photometric",
            "--exr",
            xyz_exr.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let (names, xyz) = exr_rgb(&xyz_exr);
    let mut sorted = names.clone();
    sorted.sort();
    assert_eq!(sorted, ["X", "Y", "Z", "distance"], "{names:?}");
    let col = |n: &str| names.iter().position(|c| c == n).unwrap();
    let weights = aresky_atmosphere::physics::spectra::xyz_weights(
        &aresky_atmosphere::spectral::visible_wavelengths_nm(15),
    );
    let cd = 683.0 * weights.iter().map(|w| w[1]).sum::<f64>();
    for i in [10, 500, 2000] {
        let y = 0.2126 * rendered[2][i] as f64
            + 0.7152 * rendered[1][i] as f64
            + 0.0722 * rendered[0][i] as f64;
        let got = xyz[col("Y")][i] as f64;
        assert!(
            (got / (y * cd) - 1.0).abs() < 1e-3,
            "pixel {i}: Y {got} vs {}",
            y * cd
        );
    }
    // One channel per wavelength, integrated with the CIE tables, gives the
    // colour of the precomputed-luminance image (two independent paths: 15
    // composites against one of the folded tables).
    let spec_exr = dir.path().join("spec.exr");
    let o = render_small(
        &scene,
        &dir.path().join("spec.png"),
        &[
            "--wavelengths",
            "15",
            "--spectral",
            "--exr",
            spec_exr.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let (names, values) = exr_rgb(&spec_exr);
    let wavelengths = aresky_atmosphere::spectral::visible_wavelengths_nm(15);
    let channel = |n: &str| {
        &values[names
            .iter()
            .position(|c| c == n)
            .unwrap_or_else(|| panic!("{n} in {names:?}"))]
    };
    let spectra: Vec<&Vec<f32>> = wavelengths
        .iter()
        .map(|nm| channel(&format!("spectral.{nm:.1}")))
        .collect();
    let norm: f64 = weights.iter().map(|w| w[1]).sum();
    use aresky_atmosphere::physics::color::{apply, delta_e_2000, xyz_to_lab, LINEAR_SRGB_TO_XYZ};
    // [sky, ground]: (ΔE00, luminance error).
    let mut worst = [(0.0f64, 0.0f64); 2];
    for i in (0..64 * 36).step_by(7) {
        let mut xyz = [0.0; 3];
        for (s, w) in spectra.iter().zip(&weights) {
            for c in 0..3 {
                xyz[c] += s[i] as f64 * w[c] / norm;
            }
        }
        let rgb = [channel("R")[i], channel("G")[i], channel("B")[i]].map(f64::from);
        let folded = apply(&LINEAR_SRGB_TO_XYZ, rgb);
        let white = apply(&LINEAR_SRGB_TO_XYZ, [xyz[1]; 3]);
        let de = delta_e_2000(xyz_to_lab(xyz, white), xyz_to_lab(folded, white));
        let dy = (folded[1] / xyz[1] - 1.0).abs();
        let w = &mut worst[usize::from(channel("Z")[i].is_finite())];
        *w = (w.0.max(de), w.1.max(dy));
    }
    println!(
        "spectral channels vs precomputed luminance: sky ΔE00 ≤ {:.2}, luminance ≤ {:.2} %; ground ΔE00 ≤ {:.2}, luminance ≤ {:.2} %",
        worst[0].0,
        100.0 * worst[0].1,
        worst[1].0,
        100.0 * worst[1].1
    );
    // The folded model reads the classic tables (`luminance_model`); the
    // spectral channels read each group's multiple-scattering pair with
    // the Mie quotient (`tables::MieQuotient`), which the classic S table
    // interpolates in ν: 4.0 % apart in luminance here, 0.8 % with the
    // quotient left out of the pair (measured).
    assert!(worst[0].0 < 2.0 && worst[0].1 < 0.05, "sky: {:?}", worst[0]);
    // The ground differs more: its palette is three samples of reflectance
    // at 680/550/440 nm, which the spectral path interpolates in
    // wavelength and the folded path reads as linear sRGB.
    assert!(
        worst[1].0 < 6.0 && worst[1].1 < 0.10,
        "ground: {:?}",
        worst[1]
    );
    // Three-wavelength atmospheres have no spectral form; N < 3 is refused;
    // CIE outputs need CIE colour.
    let collienne = small_scene(dir.path(), "");
    let text = std::fs::read_to_string(&collienne)
        .unwrap()
        .replace("atmosphere = \"mars\"", "atmosphere = \"mars-collienne\"");
    std::fs::write(&collienne, text).unwrap();
    for (extra, want) in [
        (vec!["--wavelengths", "15"], "three wavelengths only"),
        (vec!["--wavelengths", "2"], "expected 3 to 96, or rgb"),
        (vec!["--color-space", "xyz"], "needs CIE colour"),
        (vec!["--photometric"], "needs CIE colour"),
        (vec!["--spectral"], "--spectral: needs"),
    ] {
        let bad = dir.path().join("bad.png");
        let o = render_small(&collienne, &bad, &extra, dir.path());
        assert!(
            !o.status.success() && stderr(&o).contains(want),
            "{}",
            stderr(&o)
        );
        assert!(!bad.exists());
    }
}

#[test]
fn sequences_split_into_shards() {
    let dir = tempfile::tempdir().unwrap();
    let scene = small_scene(dir.path(), "[sequence]\nsun_elevation_end_deg = 5.0\n");
    let png = dir.path().join("seq.png");
    let o = render_small(
        &scene,
        &png,
        &["--frames", "4", "--shard", "1/2"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let exists = |i: usize| dir.path().join(format!("seq-{i:04}.png")).exists();
    assert!(!exists(0) && exists(1) && !exists(2) && exists(3));
    // The sun sets over the sequence: the last frame is darker.
    let mean = |i: usize| {
        let img = image::open(dir.path().join(format!("seq-{i:04}.png")))
            .unwrap()
            .to_rgb8();
        img.pixels().map(|p| p[0] as f64).sum::<f64>() / (64.0 * 36.0)
    };
    assert!(mean(3) < mean(1), "{} vs {}", mean(3), mean(1));
    for bad in ["2/2", "1", "a/b", "0/0"] {
        let o = aresky(
            &[
                "render",
                scene.to_str().unwrap(),
                "-o",
                png.to_str().unwrap(),
                "--shard",
                bad,
            ],
            dir.path(),
        );
        assert!(
            !o.status.success() && stderr(&o).contains("--shard"),
            "{bad}: {}",
            stderr(&o)
        );
    }
}

#[test]
fn bad_render_input_is_a_clear_error_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    let o_str = out.to_str().unwrap();
    let check = |args: &[&str], want: &str| {
        let o = aresky(args, dir.path());
        assert!(!o.status.success(), "{args:?} must fail");
        let e = stderr(&o);
        assert!(e.contains(want), "{args:?}: `{want}` not in: {e}");
        assert!(!e.contains("panicked"), "{e}");
        assert!(!out.exists(), "no output on error");
    };
    check(&["render", "venus-noon", "-o", o_str], "mars-sunset");
    check(
        &["render", "mars-noon", "-o", o_str, "--width", "0"],
        "--width",
    );
    check(
        &["render", "mars-noon", "-o", o_str, "--width", "100000"],
        "--width",
    );
    check(
        &["render", "mars-noon", "-o", o_str, "--frames", "3"],
        "[sequence]",
    );
    check(
        &["render", "/nonexistent/scene.toml", "-o", o_str],
        "scene file",
    );
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "atmosphere = \"mars\"\n[camera]\nwidth = \"wide\"\n").unwrap();
    check(&["render", bad.to_str().unwrap(), "-o", o_str], "bad.toml");
    let below = small_scene(dir.path(), "").to_str().unwrap().to_string();
    let text = std::fs::read_to_string(&below)
        .unwrap()
        .replace(
            "altitude_reference = \"terrain\"",
            "altitude_reference = \"datum\"",
        )
        .replace("altitude_m = 2.0", "altitude_m = -7000.0");
    std::fs::write(&below, text).unwrap();
    check(
        &[
            "render",
            &below,
            "-o",
            o_str,
            "--resolution",
            "small",
            "--device",
            "cpu",
        ],
        "below the terrain",
    );
}

#[test]
fn bad_composite_input_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let scene = small_scene(dir.path(), "");
    let inputs = dir.path().join("in");
    let png = dir.path().join("r.png");
    let o = render_small(
        &scene,
        &png,
        &["--export-inputs", inputs.to_str().unwrap()],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let p = |n: &str| inputs.join(n).to_str().unwrap().to_string();
    let out = dir.path().join("c.exr");
    // A truncated EXR and a small EXR of the wrong size.
    let bytes = std::fs::read(p("color.exr")).unwrap();
    std::fs::write(p("truncated.exr"), &bytes[..bytes.len() / 2]).unwrap();
    let run = |color: &str, depth: &str, camera: &str, want: &str| {
        let o = aresky(
            &[
                "composite",
                "--color",
                color,
                "--depth",
                depth,
                "--camera",
                camera,
                "--atmosphere",
                "mars",
                "--resolution",
                "small",
                "--orders",
                "2",
                "--sun",
                "0,0,1",
                "-o",
                out.to_str().unwrap(),
            ],
            dir.path(),
        );
        let e = stderr(&o);
        assert!(
            !o.status.success() && e.contains(want),
            "`{want}` not in: {e}"
        );
        assert!(!out.exists());
    };
    run(
        &p("missing.exr"),
        &p("depth.exr"),
        &p("camera.toml"),
        "no such file",
    );
    run(
        &p("truncated.exr"),
        &p("depth.exr"),
        &p("camera.toml"),
        "truncated.exr",
    );
    // The colour image as depth: several channels and no Z.
    run(
        &p("color.exr"),
        &p("color.exr"),
        &p("camera.toml"),
        "no `Z` channel",
    );
    std::fs::write(p("cam.toml"), "view = [1, 0]\nprojection = []\ndepth = \"standard\"\nplanet_center = [0,0,0]\nmetres_per_unit = 1\n").unwrap();
    run(&p("color.exr"), &p("depth.exr"), &p("cam.toml"), "view");
    // Sizes that differ.
    let other = dir.path().join("other");
    let scene2 = small_scene(dir.path(), "");
    let t = std::fs::read_to_string(&scene2)
        .unwrap()
        .replace("width = 64", "width = 32");
    std::fs::write(&scene2, t).unwrap();
    let o = render_small(
        &scene2,
        &png,
        &["--export-inputs", other.to_str().unwrap()],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    run(
        &p("color.exr"),
        other.join("depth.exr").to_str().unwrap(),
        &p("camera.toml"),
        "32×36",
    );
}
