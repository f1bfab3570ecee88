//! Issue 12's cases end to end: outputs that must not be replaced or left
//! half-written, bad input that once panicked, hung or gave NaN with exit 0.

mod common;

use common::answer_one_at_a_time;
use common::run::*;
use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn is_char_device(p: &str) -> bool {
    std::fs::symlink_metadata(p)
        .unwrap()
        .file_type()
        .is_char_device()
}

#[test]
fn devices_are_sinks_never_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file(dir.path(), |t| t);
    let o = render(&scene, &["-o", "/dev/null", "--exr", "/dev/null"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(is_char_device("/dev/null"));
    let png = dir.path().join("x.png");
    let png = png.to_str().unwrap();
    for args in [
        vec!["-o", "/dev/full"],
        vec!["-o", png, "--exr", "/dev/full"],
    ] {
        let o = render(&scene, &args);
        assert_refused(&o, &["/dev/full", "No space left"]);
        assert!(is_char_device("/dev/full"));
        assert!(
            !Path::new(png).exists(),
            "{args:?}: the PNG of a failed frame is left"
        );
    }
    // A sequence into /dev/null writes every frame there.
    let seq = scene_file(dir.path(), |t| {
        format!("{t}\n[sequence]\nsun_elevation_end_deg = 10.0\n")
    });
    let o = render(&seq, &["-o", "/dev/null", "--frames", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(is_char_device("/dev/null"));
    assert_eq!(files_in(dir.path()), ["scene.toml"]);
}

#[test]
fn symlinks_and_fifos_are_written_through() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file(dir.path(), |t| t);
    let target = dir.path().join("real.png");
    std::fs::write(&target, b"old").unwrap();
    let link = dir.path().join("link.png");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let o = render(&scene, &["-o", link.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(std::fs::read(&target).unwrap().starts_with(b"\x89PNG"));

    let fifo = dir.path().join("pipe.png");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    let o = render(&scene, &["-o", fifo.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(reader.join().unwrap().starts_with(b"\x89PNG"));
    assert!(std::fs::symlink_metadata(&fifo)
        .unwrap()
        .file_type()
        .is_fifo());
}

#[test]
fn output_names_are_checked_before_rendering() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file(dir.path(), |t| t);
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    for (args, needles) in [
        (vec!["-o".to_string(), p("b.jpg")], vec!["--output", ".png"]),
        (vec!["-o".to_string(), p("b")], vec!["--output", ".png"]),
        (vec!["-o".to_string(), p("c.exr")], vec!["--output", ".png"]),
        (
            vec!["-o".to_string(), p("a.png"), "--exr".into(), p("h.tif")],
            vec!["--exr", ".exr"],
        ),
        (
            vec!["-o".to_string(), p("d.png"), "--exr".into(), p("d.png")],
            vec!["--exr", ".exr"],
        ),
        (
            vec!["-o".to_string(), p("a.png"), "--exr".into(), p("no/x.exr")],
            vec!["--exr", "does not exist"],
        ),
    ] {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        assert_refused(&render(&scene, &args), &needles);
    }
    // The same file under two names.
    std::fs::write(dir.path().join("same.png"), b"").unwrap();
    std::os::unix::fs::symlink(dir.path().join("same.png"), dir.path().join("same.exr")).unwrap();
    assert_refused(
        &render(&scene, &["-o", &p("same.png"), "--exr", &p("same.exr")]),
        &["same file"],
    );
    assert_eq!(
        files_in(dir.path()),
        ["same.exr", "same.png", "scene.toml"],
        "nothing written"
    );
}

#[test]
fn a_failing_output_leaves_no_other_output() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file(dir.path(), |t| t);
    let png = dir.path().join("a.png");
    // --export-inputs into a folder that cannot be created (its parent is
    // a file).
    std::fs::write(dir.path().join("file"), b"").unwrap();
    let o = render(
        &scene,
        &[
            "-o",
            png.to_str().unwrap(),
            "--exr",
            dir.path().join("a.exr").to_str().unwrap(),
            "--export-inputs",
            dir.path().join("file/sub").to_str().unwrap(),
        ],
    );
    assert_refused(&o, &["--export-inputs"]);
    assert_eq!(files_in(dir.path()), ["file", "scene.toml"]);
}

#[test]
fn an_empty_cache_variable_is_unset() {
    let cwd = tempfile::tempdir().unwrap();
    let home = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_aresky"))
        .args([
            "precompute",
            "--atmosphere",
            "mars-collienne",
            "--resolution",
            "small",
        ])
        .args(["--orders", "1", "--out", "tables"])
        .env("ARESKY_CACHE_DIR", "")
        .env("XDG_CACHE_HOME", "")
        .env("HOME", home.path())
        .current_dir(cwd.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        files_in(cwd.path()),
        ["tables"],
        "no cache entry in the current folder"
    );
    assert!(
        home.path().join(".cache/aresky").is_dir(),
        "the default cache is used"
    );
}

#[test]
fn absurd_table_sizes_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t");
    let o = aresky(&[
        "precompute",
        "--atmosphere",
        "earth",
        "--resolution",
        "65536,65536,65536,65536",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_refused(&o, &["resolution.scattering_r", "at most 256"]);
}

/// Tables the CPU could compute but the GPU cannot hold (a 3D texture
/// wider than the device's limit, 2048 on lavapipe) are refused with the
/// limit, not a wgpu validation panic.
#[test]
fn tables_too_wide_for_the_gpu_are_errors() {
    if aresky_gpu::test_context().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t");
    let o = aresky(&[
        "precompute",
        "--atmosphere",
        "mars-collienne",
        "--orders",
        "1",
        "--resolution",
        "8,8,512,128",
        "--precompute-device",
        "gpu",
        "--no-cache",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_refused(&o, &["table resolution", "65536 × 8 × 8", "at most"]);
    // (`precompute` makes the folder first, to know it can write there.)
    let written = std::fs::read_dir(&out).map_or(0, |d| d.count());
    assert_eq!(written, 0, "no tables written for refused tables");
}

/// An atmosphere file (mars-collienne with `top_radius` edited) in `dir`.
fn atmosphere_file(dir: &Path, top_radius: &str) -> PathBuf {
    let text = include_str!("../../../atmospheres/mars-collienne.toml").replace(
        "top_radius = 3469500.0",
        &format!("top_radius = {top_radius}"),
    );
    let path = dir.join(format!("top-{top_radius}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn radii_out_of_range_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    for (top, key) in [("1e300", "top_radius"), ("3389500.001", "top_radius")] {
        let f = atmosphere_file(dir.path(), top);
        let o = aresky(&[
            "query",
            "--atmosphere",
            f.to_str().unwrap(),
            "--resolution",
            "small",
        ]);
        assert_refused(&o, &[key]);
    }
}

#[test]
fn far_datum_cameras_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file(dir.path(), |t| {
        t.replace("altitude_m = 2.0", "altitude_m = 1e17")
            .replace("\"terrain\"", "\"datum\"")
    });
    let o = render(&scene, &["-o", dir.path().join("a.png").to_str().unwrap()]);
    assert_refused(&o, &["camera.altitude_m", "1e9"]);
}

fn composite(inputs: &Path, camera: &str, extra: &[&str], out: &Path) -> Output {
    let mut args = vec![
        "composite".to_string(),
        "--color".into(),
        inputs.join("color.exr").to_str().unwrap().into(),
        "--depth".into(),
        inputs.join("depth.exr").to_str().unwrap().into(),
        "--camera".into(),
        inputs.join(camera).to_str().unwrap().into(),
        "--atmosphere".into(),
        "mars".into(),
        "--orders".into(),
        "2".into(),
        "--resolution".into(),
        "small".into(),
        "-o".into(),
        out.to_str().unwrap().into(),
    ];
    args.extend(extra.iter().map(|s| s.to_string()));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    aresky(&args)
}

fn exr_values(path: &Path) -> Vec<f32> {
    let img = aresky_cli::image_io::ExrChannels::read(path).unwrap();
    img.channels.into_iter().flat_map(|(_, v)| v).collect()
}

#[test]
fn composite_refuses_what_would_panic_or_give_nan() {
    let dir = tempfile::tempdir().unwrap();
    let inputs = export(dir.path());
    // A reversed-Z buffer read as standard: the sky unprojects to infinity.
    let camera = std::fs::read_to_string(inputs.join("camera.toml"))
        .unwrap()
        .replace("reversed-z", "standard");
    std::fs::write(inputs.join("standard.toml"), camera).unwrap();
    let out = dir.path().join("o.exr");
    let o = composite(&inputs, "standard.toml", &["--sun", "0.3,0.2,0.9"], &out);
    assert_refused(&o, &["depth", "depth convention"]);
    assert!(!out.exists());
    // Exposure is validated as in scene files.
    for e in ["nan", "-5", "inf", "0"] {
        let o = composite(
            &inputs,
            "camera.toml",
            &["--sun", "0.3,0.2,0.9", &format!("--exposure={e}")],
            &dir.path().join("o.png"),
        );
        assert_refused(&o, &["--exposure"]);
    }
    // A huge sun vector is a direction: the same image as the unit one.
    let (a, b) = (dir.path().join("a.exr"), dir.path().join("b.exr"));
    let o = composite(&inputs, "camera.toml", &["--sun", "1e200,0,1e200"], &a);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = composite(&inputs, "camera.toml", &["--sun", "1,0,1"], &b);
    assert!(o.status.success(), "{}", stderr(&o));
    let (va, vb) = (exr_values(&a), exr_values(&b));
    assert!(va.iter().all(|v| v.is_finite()));
    assert_eq!(va, vb);
    // A zero sun is refused.
    let o = composite(&inputs, "camera.toml", &["--sun", "0,0,0"], &a);
    assert_refused(&o, &["sun"]);
}

#[test]
fn query_answers_each_line_as_it_comes() {
    let r = 3389502.0;
    let lines: Vec<Vec<u8>> = vec![
        // Once an index out of bounds that ended the stream.
        format!(r#"{{"id":1,"kind":"sky_to_point","camera":[0,0,{r}],"point":[0,1e155,3389500],"sun":[0,0,1]}}"#).into_bytes(),
        // Invalid UTF-8 once aborted the stream.
        b"\xff\xfe not text".to_vec(),
        br#"{"id":3,"kind":"sky","camera":[0,0,1e25],"view":[0,0,-1],"sun":[1,0,0]}"#.to_vec(),
        format!(r#"{{"id":4,"kind":"sky","camera":[0,0,{r}],"view":[1,0,0],"sun":[0,0,1]}}"#).into_bytes(),
    ];
    // One line written, one answer read, before the next: a client that
    // waits for each answer must not deadlock.
    let (answers, code) = answer_one_at_a_time(
        Command::new(env!("CARGO_BIN_EXE_aresky"))
            .args([
                "query",
                "--atmosphere",
                "mars-collienne",
                "--resolution",
                "small",
            ])
            .args(["--orders", "2"])
            .env("ARESKY_CACHE_DIR", cache()),
        &lines,
    );
    assert_eq!(code, Some(1), "three lines failed");
    assert!(answers[0]["error"].as_str().unwrap().contains("too large"));
    assert!(answers[1]["error"].as_str().unwrap().contains("UTF-8"));
    assert!(answers[2]["error"].as_str().unwrap().contains("too large"));
    assert_eq!(answers[3]["id"], 4);
    assert!(answers[3]["radiance"][0].as_f64().unwrap() > 0.0);
    for a in &answers {
        assert!(!a.to_string().contains("null") || a["id"].is_null());
    }
}

#[test]
fn sequences_are_validated_like_the_scene() {
    let dir = tempfile::tempdir().unwrap();
    for (seq, key) in [
        (
            "sun_elevation_end_deg = nan",
            "sequence.sun_elevation_end_deg",
        ),
        (
            "sun_elevation_end_deg = 500.0",
            "sequence.sun_elevation_end_deg",
        ),
        (
            "camera_latitude_end_deg = 200.0",
            "sequence.camera_latitude_end_deg",
        ),
        (
            "camera_pitch_end_deg = -91.0",
            "sequence.camera_pitch_end_deg",
        ),
        (
            "camera_altitude_end_m = -3.0",
            "sequence.camera_altitude_end_m",
        ),
        (
            "camera_heading_end_deg = inf",
            "sequence.camera_heading_end_deg",
        ),
        ("utc_end = \"2015-06-30T23:59:60Z\"", "sequence.utc_end"),
    ] {
        let scene = scene_file(dir.path(), |t| format!("{t}\n[sequence]\n{seq}\n"));
        let started = std::time::Instant::now();
        let o = render(&scene, &["-o", dir.path().join("a.png").to_str().unwrap()]);
        assert_refused(&o, &[key]);
        // Refused while parsing, not after minutes in the shadow marcher.
        assert!(started.elapsed().as_secs() < 30, "{seq}");
    }
}

#[test]
fn a_leap_second_starts_a_sequence() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file(dir.path(), |t| {
        t.replace(
            "azimuth_deg = 20.0\nelevation_deg = 65.0",
            "utc = \"2015-06-30T23:59:60Z\"\nsite = \"gale\"",
        ) + "\n[sequence]\nutc_end = \"2015-07-01T00:10:00Z\"\n"
    });
    let out = dir.path().join("leap.png");
    let o = render(&scene, &["-o", out.to_str().unwrap(), "--frames", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.path().join("leap-0000.png").exists() && dir.path().join("leap-0001.png").exists());
}

#[test]
fn a_camera_that_sinks_into_the_terrain_names_the_frame() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file(dir.path(), |t| {
        t.replace("altitude_m = 2.0", "altitude_m = 3000.0")
            .replace("\"terrain\"", "\"datum\"")
            // Gale's floor lies 4.5 km below the datum.
            + "\n[sequence]\ncamera_altitude_end_m = -7000.0\n"
    });
    let o = render(
        &scene,
        &[
            "-o",
            dir.path().join("s.png").to_str().unwrap(),
            "--frames",
            "3",
        ],
    );
    assert_refused(&o, &["frame 2 of 3", "below the terrain"]);
}

#[test]
fn scene_paths_are_relative_to_the_scene_file() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("atm")).unwrap();
    std::fs::write(
        dir.path().join("atm/x.toml"),
        include_str!("../../../atmospheres/mars-collienne.toml"),
    )
    .unwrap();
    std::fs::create_dir(dir.path().join("scenes")).unwrap();
    let scene = scene_file(&dir.path().join("scenes"), |t| {
        t.replace("atmosphere = \"mars\"", "atmosphere = \"../atm/x.toml\"")
    });
    let elsewhere = tempfile::tempdir().unwrap();
    let o = aresky_in(
        &[
            "render",
            scene.to_str().unwrap(),
            "-o",
            "a.png",
            "--resolution",
            "small",
            "--device",
            "cpu",
        ],
        cache(),
        elsewhere.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(elsewhere.path().join("a.png").exists());
}

/// EXR inputs that fuzzing found: a decoder assertion (caught as this
/// file's error) and tiles of 16 M × 318 pixels on an 8 × 6 image (once 4 s
/// and gigabytes of memory), and a header claiming 218 M × 6 pixels in 460
/// bytes (9 s): both refused from the header now.
#[test]
fn malformed_exr_inputs_are_errors() {
    let seeds = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/seeds/exr_input");
    for (file, needle) in [
        ("crash-exr-line-assertion.exr", "OpenEXR"),
        ("slow-huge-tiles.exr", "tiles of"),
        ("slow-huge-claimed-size.exr", "implausible"),
    ] {
        let path = seeds.join(file);
        let bytes = std::fs::read(&path).unwrap();
        match aresky_cli::image_io::ExrChannels::parse(&bytes, &path) {
            Ok(img) => {
                // In a release build the decoder's assertion is off; what
                // it returns must still be consistent.
                assert!(needle == "OpenEXR", "{file} accepted");
                for (_, c) in &img.channels {
                    assert_eq!(c.len(), img.width * img.height);
                }
            }
            Err(e) => assert!(format!("{e:#}").contains(needle), "{file}: {e:#}"),
        }
    }
}

/// `--ev100` is a photographic exposure: the PNG equals `--exposure` set to
/// the pixel luminance's share of ISO 12232's saturating luminance
/// 78 / (100 × 0.65) × 2^EV, darkens as EV rises, and needs CIE colour.
#[test]
fn composite_ev100_is_a_photographic_exposure() {
    let dir = tempfile::tempdir().unwrap();
    let inputs = export(dir.path());
    let png = |extra: &[&str], name: &str| {
        let out = dir.path().join(name);
        let mut args = vec!["--sun", "0.3,0.2,0.9"];
        args.extend_from_slice(extra);
        let o = composite(&inputs, "camera.toml", &args, &out);
        assert!(o.status.success(), "{}", stderr(&o));
        std::fs::read(out).unwrap()
    };
    let cd_per_unit = aresky_atmosphere::spectral::candela_per_unit(
        &aresky_atmosphere::spectral::visible_wavelengths_nm(15),
    );
    let exposure = (cd_per_unit / (78.0 / (100.0 * 0.65) * 2f64.powf(11.0))) as f32;
    let by_ev = png(&["--ev100", "11"], "ev.png");
    let by_exposure = png(&["--exposure", &exposure.to_string()], "exposure.png");
    assert!(by_ev == by_exposure, "--ev100 11 ≠ --exposure {exposure}");
    let mean = |bytes: &[u8]| {
        let img = image::load_from_memory(bytes).unwrap().to_rgb8();
        img.pixels()
            .map(|p| p.0.iter().map(|&v| v as f64).sum::<f64>())
            .sum::<f64>()
    };
    assert!(mean(&png(&["--ev100", "9"], "bright.png")) > mean(&by_ev));
    for (extra, want) in [
        (
            vec!["--wavelengths", "rgb", "--ev100", "11"],
            "--ev100: needs CIE colour",
        ),
        (vec!["--ev100", "NaN"], "--ev100"),
        (vec!["--ev100", "99"], "--ev100 99"),
    ] {
        let out = dir.path().join("bad.png");
        let mut args = vec!["--sun", "0.3,0.2,0.9"];
        args.extend_from_slice(&extra);
        let o = composite(&inputs, "camera.toml", &args, &out);
        assert!(
            !o.status.success() && stderr(&o).contains(want),
            "{}",
            stderr(&o)
        );
        assert!(!out.exists());
    }
}
