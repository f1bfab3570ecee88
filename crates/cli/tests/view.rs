//! `aresky view --script`: the whole real path (window, swapchain, egui,
//! the GPU terrain and pass, the GPU tone map) without a person, under an
//! X server. Without DISPLAY the tests start their own Xvfb; without one
//! they skip, except under `ARESKY_REQUIRE_GPU=1` (CI), where they fail.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};

/// An X server for the test: the session's, or an Xvfb of our own (killed
/// on drop).
struct Display {
    name: String,
    server: Option<Child>,
}

impl Drop for Display {
    fn drop(&mut self) {
        if let Some(s) = &mut self.server {
            let _ = s.kill();
            let _ = s.wait();
        }
    }
}

fn display() -> Option<Display> {
    if let Ok(d) = std::env::var("DISPLAY") {
        if !d.is_empty() {
            return Some(Display {
                name: d,
                server: None,
            });
        }
    }
    let required = std::env::var("ARESKY_REQUIRE_GPU").as_deref() == Ok("1");
    // Xvfb picks a free display itself and writes its number once it
    // listens (-displayfd), so tests running side by side never share one.
    let spawned = Command::new("Xvfb")
        .args([
            "-displayfd",
            "1",
            "-screen",
            "0",
            "1280x1024x24",
            "-nolisten",
            "tcp",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn();
    let mut child = match spawned {
        Ok(c) => c,
        Err(e) => {
            assert!(
                !required,
                "ARESKY_REQUIRE_GPU=1 but no X server: DISPLAY is unset and Xvfb cannot start ({e})"
            );
            eprintln!("skipping view test: DISPLAY is unset and Xvfb cannot start ({e})");
            return None;
        }
    };
    let mut line = String::new();
    let read = child
        .stdout
        .take()
        .map(|out| std::io::BufRead::read_line(&mut std::io::BufReader::new(out), &mut line));
    match (read, line.trim().parse::<u32>()) {
        (Some(Ok(_)), Ok(n)) => Some(Display {
            name: format!(":{n}"),
            server: Some(child),
        }),
        _ => {
            let _ = child.kill();
            let _ = child.wait();
            assert!(
                !required,
                "ARESKY_REQUIRE_GPU=1 but Xvfb did not report a display"
            );
            eprintln!("skipping view test: Xvfb did not report a display");
            None
        }
    }
}

fn aresky(args: &[&str], dir: &Path, display: Option<&str>) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_aresky"));
    c.args(args)
        .current_dir(dir)
        .env("ARESKY_CACHE_DIR", dir.join("cache"))
        .env_remove("WAYLAND_DISPLAY");
    match display {
        Some(d) => c.env("DISPLAY", d),
        None => c.env_remove("DISPLAY"),
    };
    c.output().unwrap()
}

/// `aresky view SCENE --script script.toml --resolution small` in `dir`.
/// The atmosphere's own three wavelengths: the GPU order chain's path
/// (spectral views have tests of their own).
fn view_script(scene: &Path, dir: &Path, x: &Display) -> Output {
    view_script_with(scene, dir, x, &["--wavelengths", "rgb"])
}

/// [`view_script`] with `extra` arguments.
fn view_script_with(scene: &Path, dir: &Path, x: &Display, extra: &[&str]) -> Output {
    let mut args = vec![
        "view",
        scene.to_str().unwrap(),
        "--script",
        "script.toml",
        "--resolution",
        "small",
    ];
    args.extend_from_slice(extra);
    aresky(&args, dir, Some(&x.name))
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// mars-noon with 2 orders (and `extra` top-level keys), as a file. Its
/// tables start at the site's ground in the view as in `render` (Gale's
/// floor, 4.5 km below the datum), also after a change of τ.
fn scene(dir: &Path, name: &str, extra: &str) -> PathBuf {
    let text = include_str!("../../../scenes/mars-noon.toml")
        .replace("orders = \"auto\"", &format!("orders = 2\n{extra}"));
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn png(path: &Path) -> (u32, u32, Vec<u8>) {
    let img = image::open(path).unwrap().to_rgb8();
    (img.width(), img.height(), img.into_raw())
}

fn psnr(a: &Path, b: &Path) -> f64 {
    let ((wa, ha, a), (wb, hb, b)) = (png(a), png(b));
    assert_eq!((wa, ha), (wb, hb), "sizes differ");
    let mse = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (*x as f64 - *y as f64).powi(2))
        .sum::<f64>()
        / a.len() as f64;
    10.0 * (255.0f64.powi(2) / mse.max(1e-12)).log10()
}

/// At the atmosphere's own three wavelengths, as [`view_script`].
fn render_gpu(scene: &Path, out: &str, dir: &Path) {
    render_gpu_with(scene, out, dir, &["--wavelengths", "rgb"]);
}

/// [`render_gpu`] with `extra` arguments.
fn render_gpu_with(scene: &Path, out: &str, dir: &Path, extra: &[&str]) {
    let mut args = vec![
        "render",
        scene.to_str().unwrap(),
        "-o",
        out,
        "--device",
        "gpu",
        "--resolution",
        "small",
        "--width",
        "160",
        "--height",
        "90",
    ];
    args.extend_from_slice(extra);
    let o = aresky(&args, dir, None);
    assert!(o.status.success(), "render: {}", stderr(&o));
}

#[test]
fn a_spectral_view_matches_spectral_render_before_and_after_a_dust_change() {
    let Some(x) = display() else { return };
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let scene_file = scene(d, "scene.toml", "");
    std::fs::write(
        d.join("script.toml"),
        "width = 160\nheight = 90\nhide_ui = true\n\
         [[step]]\nframes = 1\nscreenshot = \"spectral.png\"\n\
         [[step]]\nframes = 1\ndust_optical_depth = 2.0\nscreenshot = \"spectral-tau2.png\"\n",
    )
    .unwrap();
    let spectral = ["--wavelengths", "15"];
    let o = view_script_with(&scene_file, d, &x, &spectral);
    assert!(o.status.success(), "view: {}", stderr(&o));
    render_gpu_with(&scene_file, "render-spectral.png", d, &spectral);
    let same = psnr(&d.join("spectral.png"), &d.join("render-spectral.png"));
    let tau2 = scene(d, "scene-tau2.toml", "dust_optical_depth = 2.0");
    render_gpu_with(&tau2, "render-spectral-tau2.png", d, &spectral);
    let after = psnr(
        &d.join("spectral-tau2.png"),
        &d.join("render-spectral-tau2.png"),
    );
    let changed = psnr(&d.join("spectral-tau2.png"), &d.join("spectral.png"));
    println!("spectral view vs render: {same:.1} dB; after τ → 2: {after:.1} dB (τ 0.5 vs 2: {changed:.1} dB)");
    assert!(same >= 40.0 && after >= 40.0, "{same:.1} / {after:.1} dB");
    assert!(changed < 30.0, "τ 2 looks like τ 0.5 ({changed:.1} dB)");
}

#[test]
fn scripted_view_matches_render_and_follows_a_dust_change() {
    let Some(x) = display() else { return };
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let scene_file = scene(d, "scene.toml", "");
    std::fs::write(
        d.join("script.toml"),
        "width = 160\nheight = 90\nhide_ui = true\n\
         [[step]]\nframes = 2\nscreenshot = \"view.png\"\nexr = true\n\
         [[step]]\nframes = 2\ndust_optical_depth = 2.0\nscreenshot = \"view-tau2.png\"\n\
         [[step]]\nframes = 2\nexposure = 0.01\nauto_exposure = true\nscreenshot = \"auto.png\"\n",
    )
    .unwrap();
    let o = view_script(&scene_file, d, &x);
    assert!(o.status.success(), "view: {}", stderr(&o));
    assert!(
        d.join("view.exr").is_file(),
        "the EXR beside the screenshot"
    );

    render_gpu(&scene_file, "render.png", d);
    let same = psnr(&d.join("view.png"), &d.join("render.png"));
    println!("view vs render --device gpu: {same:.1} dB");
    assert!(same >= 40.0, "view vs render: {same:.1} dB");

    // τ 2: the sky changed, and matches a fresh run at τ 2 (on a real GPU
    // the view's new tables come from the GPU order chain, on lavapipe from
    // the CPU's; render's from the CPU's).
    let changed = psnr(&d.join("view-tau2.png"), &d.join("view.png"));
    println!("τ 0.5 vs τ 2: {changed:.1} dB");
    assert!(changed < 30.0, "τ 2 looks like τ 0.5 ({changed:.1} dB)");
    let tau2 = scene(d, "scene-tau2.toml", "dust_optical_depth = 2.0");
    render_gpu(&tau2, "render-tau2.png", d);
    let fresh = psnr(&d.join("view-tau2.png"), &d.join("render-tau2.png"));
    println!("view after τ → 2 vs render at τ 2: {fresh:.1} dB");
    assert!(fresh >= 40.0, "after the τ change: {fresh:.1} dB");

    // Auto exposure from a picture exposed 900× too dark: the log-average
    // goes to middle grey (0.18 → sRGB ~113 through the exponential curve).
    let (_, _, auto) = png(&d.join("auto.png"));
    let mean = auto.iter().map(|&v| v as f64).sum::<f64>() / auto.len() as f64;
    println!("auto exposure: mean {mean:.0}/255");
    assert!(
        (60.0..=170.0).contains(&mean),
        "auto exposure: mean {mean:.0}/255"
    );
}

/// The Z (distance, m) channel of an EXR and the image's width.
fn exr_z(path: &Path) -> (usize, Vec<f32>) {
    let exr = aresky_cli::image_io::ExrChannels::read(path).unwrap();
    (exr.width, exr.channel(path, "Z").unwrap().to_vec())
}

#[test]
fn the_panel_draws_and_the_camera_flies() {
    let Some(x) = display() else { return };
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let scene_file = scene(d, "scene.toml", "");
    // Looking 45° down from 2 m, then 4 s of full climb (altitude × e⁴).
    std::fs::write(
        d.join("script.toml"),
        "width = 480\nheight = 270\n\
         [[step]]\nframes = 1\nscreenshot = \"low.png\"\nexr = true\n\
         camera = { latitude_deg = -4.5895, longitude_deg = 137.4417, altitude_m = 2.0, heading_deg = 140.0, pitch_deg = -45.0 }\n\
         [[step]]\nframes = 2\nfly = { up = 1.0, seconds_per_frame = 2.0 }\nscreenshot = \"high.png\"\nexr = true\n",
    )
    .unwrap();
    let o = view_script(&scene_file, d, &x);
    assert!(o.status.success(), "view: {}", stderr(&o));
    // The panel is drawn on the left: egui's dark grey there.
    let (w, h, low) = png(&d.join("low.png"));
    assert_eq!((w, h), (480, 270));
    let panel = &low[3 * (200 * w as usize + 100)..][..3];
    assert!(panel.iter().all(|&c| c < 60), "no panel: {panel:?}");
    // The ground at the centre of the picture: 2 m / sin 45° away, then e⁴
    // times as far (on flat ground).
    let centre = |name: &str| {
        let (width, z) = exr_z(&d.join(name));
        let height = z.len() / width;
        z[height / 2 * width + width / 2] as f64
    };
    let (near, far) = (centre("low.exr"), centre("high.exr"));
    let ratio = far / near;
    println!(
        "distance to the ground: {near:.2} m, then {far:.1} m (× {ratio:.1}, climb × {:.1})",
        4f64.exp()
    );
    // The terrain's relief at the metre scale (small craters, boulders)
    // tilts the ground under the camera by up to ~15°: 40 % either way,
    // still far from a camera at the wrong height (×10) or a climb that
    // did not happen.
    assert!(
        (near / (2.0 * 2f64.sqrt()) - 1.0).abs() < 0.4,
        "from 2 m: {near} m"
    );
    assert!((ratio / 4f64.exp() - 1.0).abs() < 0.4, "× {ratio}");
}

#[test]
fn dynamic_resolution_lowers_the_internal_size_on_a_cpu_driver() {
    let Some(x) = display() else { return };
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let scene_file = scene(d, "scene.toml", "");
    std::fs::write(
        d.join("script.toml"),
        "width = 640\nheight = 360\nhide_ui = true\ndynamic_resolution = true\n\
         wait_for_reads = false\n\
         [[step]]\nframes = 6\nauto_exposure = true\nscreenshot = \"dyn.png\"\nexr = true\n",
    )
    .unwrap();
    let o = view_script(&scene_file, d, &x);
    let e = stderr(&o);
    assert!(o.status.success(), "view: {e}");
    let (w, h, _) = png(&d.join("dyn.png"));
    assert_eq!((w, h), (640, 360), "the screenshot keeps the window's size");
    let (internal, _) = exr_z(&d.join("dyn.exr"));
    println!("internal width after 6 frames: {internal} of 640");
    // A 640×360 frame takes ~0.6 s on lavapipe, over the 0.2 s aimed at.
    if e.contains(", Cpu,") {
        assert!(internal < 400, "internal width {internal}: not lowered");
        // Lavapipe has timestamps: read back without waiting, they arrive.
        assert!(e.contains("GPU terrain"), "no GPU times came back: {e}");
    }
}

#[test]
fn bad_scripts_and_no_display_get_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cases = [
        ("width = 0\nheight = 9\n[[step]]\nframes = 1\n", "width = 0"),
        (
            "width = 9\nheight = 9\n[[step]]\nframes = 1\nzoom = 2\n",
            "unknown field `zoom`",
        ),
        (
            "width = 9\nheight = 9\n[[step]]\nframes = 1\ndust_optical_depth = nan\n",
            "dust_optical_depth",
        ),
        (
            "width = 9\nheight = 9\n[[step]]\nframes = 1\nscreenshot = \"a.bmp\"\n",
            "must end in .png",
        ),
        ("width = 9 height = 9", "script"),
    ];
    for (text, want) in cases {
        std::fs::write(d.join("bad.toml"), text).unwrap();
        let o = aresky(&["view", "mars-noon", "--script", "bad.toml"], d, None);
        let e = stderr(&o);
        assert!(
            !o.status.success() && e.contains(want) && e.contains("bad.toml"),
            "{text:?}: {e}"
        );
        assert!(!e.contains("panicked"), "{e}");
    }
    let o = aresky(&["view", "mars-noon", "--script", "missing.toml"], d, None);
    assert!(
        !o.status.success() && stderr(&o).contains("missing.toml"),
        "{}",
        stderr(&o)
    );
    let o = aresky(&["view", "no-such-scene"], d, None);
    assert!(
        !o.status.success() && stderr(&o).contains("no-such-scene"),
        "{}",
        stderr(&o)
    );
    // No display: the message names the variables and the headless command.
    let o = aresky(&["view", "mars-noon"], d, None);
    let e = stderr(&o);
    assert!(
        !o.status.success()
            && e.contains("DISPLAY")
            && e.contains("WAYLAND_DISPLAY")
            && e.contains("aresky render"),
        "{e}"
    );
}
