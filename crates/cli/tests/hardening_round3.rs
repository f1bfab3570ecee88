//! Issue 29's cases end to end: outputs that would destroy their inputs,
//! GPU limits, reads that never end, accepted nonsense, unclear messages.

mod common;

use common::answer_one_at_a_time;
use common::run::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// `aresky precompute` of `atmosphere`'s small tables with 1 order.
fn precompute_small(atmosphere: &str, out: &str) -> Output {
    aresky(&[
        "precompute",
        "--atmosphere",
        atmosphere,
        "--resolution",
        "small",
        "--orders",
        "1",
        "--out",
        out,
    ])
}

/// `aresky composite` over `inputs` with the small mars tables.
fn composite(inputs: &Path, files: [&str; 3], extra: &[&str], out: &Path) -> Output {
    let [color, depth, camera] = files.map(|f| inputs.join(f).to_str().unwrap().to_string());
    let mut args: Vec<&str> = vec![
        "composite",
        "--color",
        &color,
        "--depth",
        &depth,
        "--camera",
        &camera,
        "--atmosphere",
        "mars",
        "--orders",
        "2",
        "--resolution",
        "small",
        "--sun",
        "0.3,0.2,0.9",
        "-o",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    aresky(&args)
}

const EXPORTED: [&str; 3] = ["color.exr", "depth.exr", "camera.toml"];

fn read_exr(path: &Path) -> aresky_cli::image_io::ExrChannels {
    aresky_cli::image_io::ExrChannels::read(path).unwrap()
}

/// Writes `channels` as an EXR of `w` × `h` at `path`.
fn write_exr(path: &Path, w: usize, h: usize, channels: Vec<(&str, Vec<f32>)>) {
    let bytes = aresky_cli::image_io::encode_exr_channels(w, h, "test", channels).unwrap();
    std::fs::write(path, bytes).unwrap();
}

/// A copy of the exported EXR `name` with `edit` applied to its channels.
fn edited_exr(inputs: &Path, name: &str, out: &str, edit: impl Fn(&str, &mut Vec<f32>)) {
    let img = read_exr(&inputs.join(name));
    let channels: Vec<(String, Vec<f32>)> = img
        .channels
        .into_iter()
        .map(|(n, mut v)| {
            edit(&n, &mut v);
            (n, v)
        })
        .collect();
    let refs = channels
        .iter()
        .map(|(n, v)| (n.as_str(), v.clone()))
        .collect();
    write_exr(&inputs.join(out), img.width, img.height, refs);
}

/// Case 1: an output that names an input is refused, whatever the path
/// (the same name, `..`, a symlink, a hard link), and the input survives.
#[test]
fn an_output_never_overwrites_an_input() {
    let dir = tempfile::tempdir().unwrap();
    let inputs = export(dir.path());
    let depth = inputs.join("depth.exr");
    let before = std::fs::read(&depth).unwrap();
    std::os::unix::fs::symlink(&depth, dir.path().join("link.exr")).unwrap();
    std::fs::hard_link(&depth, dir.path().join("hard.exr")).unwrap();
    let dotted = inputs.join("../inputs/depth.exr");
    for out in [
        depth.clone(),
        dotted,
        dir.path().join("link.exr"),
        dir.path().join("hard.exr"),
    ] {
        let o = composite(&inputs, EXPORTED, &[], &out);
        assert_refused(&o, &["--output", "the input --depth", "destroy"]);
    }
    // The camera file too, as a PNG named like it.
    let o = composite(&inputs, EXPORTED, &[], &inputs.join("camera.toml"));
    assert!(!o.status.success());
    assert_eq!(std::fs::read(&depth).unwrap(), before, "the depth survives");

    // A scene file saved as scene.png, rendered onto itself.
    let scene = scene_file(dir.path(), |t| t);
    let as_png = dir.path().join("scene.png");
    std::fs::rename(&scene, &as_png).unwrap();
    let text = std::fs::read(&as_png).unwrap();
    let o = render(&as_png, &["-o", as_png.to_str().unwrap()]);
    assert_refused(&o, &["--output", "the input SCENE"]);
    // …or onto its atmosphere file, as a frame of a sequence or an
    // exported input.
    std::fs::write(
        dir.path().join("atm-0001.png"),
        include_str!("../../../atmospheres/mars-collienne.toml"),
    )
    .unwrap();
    let seq = scene_file(dir.path(), |t| {
        t.replace("atmosphere = \"mars\"", "atmosphere = \"atm-0001.png\"")
            + "\n[sequence]\nsun_elevation_end_deg = 10.0\n"
    });
    let o = render(
        &seq,
        &[
            "-o",
            dir.path().join("atm.png").to_str().unwrap(),
            "--frames",
            "2",
        ],
    );
    assert_refused(&o, &["--output", "the scene's atmosphere"]);
    let o = render(
        &as_png,
        &[
            "-o",
            dir.path().join("x.png").to_str().unwrap(),
            "--export-inputs",
            inputs.to_str().unwrap(),
        ],
    );
    assert!(
        o.status.success(),
        "another scene's exports: {}",
        stderr(&o)
    );
    std::fs::copy(&as_png, inputs.join("camera.toml")).unwrap();
    let o = render(
        &inputs.join("camera.toml"),
        &[
            "-o",
            dir.path().join("y.png").to_str().unwrap(),
            "--export-inputs",
            inputs.to_str().unwrap(),
        ],
    );
    assert_refused(&o, &["--export-inputs", "the input SCENE"]);
    // A view script's screenshot onto the scene it views.
    let script = dir.path().join("shot.toml");
    std::fs::write(
        &script,
        "width = 64\nheight = 36\n[[step]]\nframes = 1\nscreenshot = \"scene.png\"\n",
    )
    .unwrap();
    let o = aresky(&[
        "view",
        as_png.to_str().unwrap(),
        "--script",
        script.to_str().unwrap(),
    ]);
    assert_refused(&o, &["screenshot", "the input the view's target"]);
    assert_eq!(std::fs::read(&as_png).unwrap(), text, "the scene survives");
    // Two outputs that are one file through a hard link.
    let (a, b) = (dir.path().join("one.png"), dir.path().join("one.exr"));
    std::fs::write(&a, b"old").unwrap();
    std::fs::hard_link(&a, &b).unwrap();
    let o = render(
        &seq,
        &["-o", a.to_str().unwrap(), "--exr", b.to_str().unwrap()],
    );
    assert_refused(&o, &["same file"]);
    assert_eq!(std::fs::read(&a).unwrap(), b"old");

    // precompute's table files against its atmosphere file.
    let tables = dir.path().join("t");
    std::fs::create_dir(&tables).unwrap();
    let atm = tables.join("manifest.json");
    std::fs::write(
        &atm,
        include_str!("../../../atmospheres/mars-collienne.toml"),
    )
    .unwrap();
    let o = precompute_small(atm.to_str().unwrap(), tables.to_str().unwrap());
    assert_refused(&o, &["--out", "the input --atmosphere"]);
    assert_eq!(files_in(&tables), ["manifest.json"]);
}

/// The largest 2D texture side of the test adapter, or None (no GPU).
fn gpu_max_side() -> Option<u32> {
    let ctx = aresky_gpu::test_context()?;
    Some(ctx.device.limits().max_texture_dimension_2d)
}

/// Case 2: frames and tables beyond the GPU's limits are errors naming
/// the flag and the limit (once wgpu validation panics), and `auto` falls
/// back to the CPU and says so. The limits are the adapter's own.
#[test]
fn gpu_limits_are_errors_or_a_fallback() {
    let Some(max) = gpu_max_side() else { return };
    assert!(
        max > 8192,
        "the adapter's own limits, not wgpu's defaults: {max}"
    );
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file(dir.path(), |t| t);
    let png = dir.path().join("a.png");
    let frame = |device: &str, width: &str, height: &str| {
        aresky(&[
            "render",
            scene.to_str().unwrap(),
            "--resolution",
            "small",
            "--device",
            device,
            "--width",
            width,
            "--height",
            height,
            "-o",
            png.to_str().unwrap(),
        ])
    };
    let wide = (max + 1).to_string();
    let o = frame("gpu", &wide, "1");
    assert_refused(&o, &["--device gpu", &format!("--width {wide}"), "at most"]);
    // A frame whose read-back buffer is too large (rows of 16 bytes a
    // pixel): as many rows as make it exceed the largest buffer.
    let limits = aresky_gpu::test_context().unwrap().device.limits();
    let rows = limits.max_buffer_size / (u64::from(max) * 16) + 1;
    let o = frame("gpu", &max.to_string(), &rows.to_string());
    assert_refused(&o, &["--device gpu", "read-back", "MiB"]);
    assert!(!png.exists());
    let o = frame("auto", &wide, "1");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("on the CPU") && stderr(&o).contains("beyond the GPU's limits"));
    assert!(png.exists());
    // The GPU's scattering density binding (128 MiB on lavapipe): 24 bytes
    // a texel of 32×128×32×64.
    if 24 * 32 * 128 * 32 * 64 <= limits.max_storage_buffer_binding_size {
        return;
    }
    let o = aresky(&[
        "query",
        "--atmosphere",
        "mars-collienne",
        "--precompute-device",
        "gpu",
        "--resolution",
        "32,128,32,64",
        "--orders",
        "2",
        "--no-cache",
    ]);
    assert_refused(&o, &["--resolution", "storage buffer", "at most"]);
}

const SMALL_QUERY: [&str; 7] = [
    "query",
    "--atmosphere",
    "mars-collienne",
    "--resolution",
    "small",
    "--orders",
    "1",
];

/// Runs a query of the small mars-collienne tables with 1 order in
/// `cache` and returns its stderr; it must finish within `limit`.
fn query_with_cache(cache: &Path, limit: Duration) -> String {
    let started = Instant::now();
    let o = aresky_in(&SMALL_QUERY, cache, Path::new("."));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(started.elapsed() < limit, "took {:?}", started.elapsed());
    stderr(&o)
}

/// The cache entry folder of [`query_with_cache`]'s tables in `cache`
/// (computing it first).
fn cache_entry(cache: &Path) -> PathBuf {
    query_with_cache(cache, Duration::from_secs(600));
    let entries: Vec<PathBuf> = std::fs::read_dir(cache)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("manifest.json").is_file())
        .collect();
    assert_eq!(entries.len(), 1, "{entries:?}");
    entries[0].clone()
}

/// Case 3 and 23: a cache file that is a device or a FIFO is rejected
/// (once read without end, or forever blocked), and a manifest's claimed
/// shape is printed; a user's input may be a stream, read to a bound.
#[test]
fn cache_files_must_be_regular_and_reads_are_bounded() {
    let cache = tempfile::tempdir().unwrap();
    let entry = cache_entry(cache.path());
    let table = entry.join("scattering.npy");
    std::fs::remove_file(&table).unwrap();
    std::os::unix::fs::symlink("/dev/zero", &table).unwrap();
    let e = query_with_cache(cache.path(), Duration::from_secs(60));
    assert!(e.contains("not a regular file"), "{e}");
    // The entry was recomputed and holds a regular file again.
    assert!(std::fs::symlink_metadata(&table).unwrap().is_file());
    std::fs::remove_file(&table).unwrap();
    assert!(Command::new("mkfifo")
        .arg(&table)
        .status()
        .unwrap()
        .success());
    let e = query_with_cache(cache.path(), Duration::from_secs(60));
    assert!(e.contains("not a regular file"), "{e}");
    // A manifest claiming a huge shape is named with the claim.
    let manifest = entry.join("manifest.json");
    let text = std::fs::read_to_string(&manifest).unwrap();
    let claimed = text.replacen(
        "\"shape\": [\n        16,",
        "\"shape\": [\n        99999,",
        1,
    );
    assert_ne!(claimed, text, "the manifest's layout changed");
    std::fs::write(&manifest, claimed).unwrap();
    let e = query_with_cache(cache.path(), Duration::from_secs(60));
    assert!(e.contains("claims shape [99999,"), "{e}");

    // An EXR input that is an endless device ends at once.
    let dir = tempfile::tempdir().unwrap();
    let inputs = export(dir.path());
    let started = Instant::now();
    let o = composite(
        &inputs,
        ["color.exr", "depth.exr", "camera.toml"],
        &["--normals", "/dev/zero"],
        &dir.path().join("o.exr"),
    );
    assert_refused(&o, &["/dev/zero", "OpenEXR"]);
    assert!(started.elapsed() < Duration::from_secs(30));
    // A stream (here a FIFO fed by a writer) is still read.
    let fifo = inputs.join("color-stream.exr");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let bytes = std::fs::read(inputs.join("color.exr")).unwrap();
    let writer = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::write(fifo, bytes).unwrap())
    };
    let out = dir.path().join("stream.exr");
    let o = composite(
        &inputs,
        ["color-stream.exr", "depth.exr", "camera.toml"],
        &[],
        &out,
    );
    writer.join().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.exists());
}

/// An atmosphere file: mars with `edit` applied.
fn mars_file(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(
        &path,
        edit(include_str!("../../../atmospheres/mars.toml").to_string()),
    )
    .unwrap();
    path
}

fn query_atmosphere(atmosphere: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "query",
        "--atmosphere",
        atmosphere.to_str().unwrap(),
        "--resolution",
        "small",
        "--orders",
        "1",
        "--wavelengths",
        "rgb",
    ];
    args.extend_from_slice(extra);
    aresky(&args)
}

/// Cases 4, 5, 6 and 17: inputs whose cost grows without bound (a huge k,
/// a thousand layers, one very long table axis) or whose result is not
/// finite (a vanishing sun) are refused at once with the bound.
#[test]
fn unbounded_costs_are_refused_with_their_bounds() {
    let dir = tempfile::tempdir().unwrap();
    let started = Instant::now();
    let k = mars_file(dir.path(), "k.toml", |t| {
        t.replace(
            "refractive_index = \"wolff-2009\"",
            "refractive_index = { wavelengths = [300.0, 900.0], n = [1.5, 1.5], k = [0.01, 1e6] }",
        )
    });
    assert_refused(
        &query_atmosphere(&k, &[]),
        &["dust.refractive_index.k[1]", "[0, 10]"],
    );
    let layer = "\n[[rayleigh.density]]\nwidth = 100.0\nexp_term = 1.0\nexp_scale = -0.00009\n";
    let many = mars_file(dir.path(), "many.toml", |t| {
        t.replace(
            "[[rayleigh.density]]\nexp_term = 1.0\nexp_scale = -0.00009009009009009009\n",
            &layer.repeat(1000),
        )
    });
    assert_refused(
        &query_atmosphere(&many, &[]),
        &["rayleigh.density", "1000 layers", "at most 16"],
    );
    for res in ["65536,4,2,2", "2,65536,2,2"] {
        let o = aresky(&[
            "query",
            "--atmosphere",
            "mars-collienne",
            "--resolution",
            res,
        ]);
        assert_refused(&o, &["resolution.scattering", "at most"]);
    }
    let tiny_sun = mars_file(dir.path(), "sun.toml", |t| {
        t.replace(
            "sun_angular_radius = 0.0030682315632098362",
            "sun_angular_radius = 1e-300",
        )
    });
    assert_refused(
        &query_atmosphere(&tiny_sun, &[]),
        &["sun_angular_radius", "1e-6"],
    );
    assert!(
        started.elapsed() < Duration::from_secs(30),
        "{:?}",
        started.elapsed()
    );
    // Five layers: the CPU takes them, the GPU's precomputation does not.
    let five = mars_file(dir.path(), "five.toml", |t| {
        t.replace(
            "[[rayleigh.density]]\nexp_term = 1.0\nexp_scale = -0.00009009009009009009\n",
            &layer.repeat(5),
        )
    });
    let o = query_atmosphere(&five, &["--precompute-device", "cpu"]);
    assert!(o.status.success(), "{}", stderr(&o));
    if aresky_gpu::test_context().is_some() {
        let o = query_atmosphere(&five, &["--precompute-device", "gpu", "--no-cache"]);
        assert_refused(&o, &["5 layers", "the GPU takes at most 4"]);
    }
}

/// Case 7: an output FIFO without a reader fails after a bounded wait
/// (once blocked forever in `open`).
#[test]
fn fifos_without_a_reader_fail_after_a_bounded_wait() {
    let dir = tempfile::tempdir().unwrap();
    let inputs = export(dir.path());
    let fifo = dir.path().join("fifo.exr");
    let tables = dir.path().join("t");
    std::fs::create_dir(&tables).unwrap();
    for f in [&fifo, &tables.join("scattering.npy")] {
        assert!(Command::new("mkfifo").arg(f).status().unwrap().success());
    }
    let started = Instant::now();
    let precompute = {
        let tables = tables.clone();
        std::thread::spawn(move || precompute_small("mars-collienne", tables.to_str().unwrap()))
    };
    let o = composite(&inputs, EXPORTED, &[], &fifo);
    assert_refused(&o, &["fifo.exr", "no process read within 10 s"]);
    let o = precompute.join().unwrap();
    assert_refused(&o, &["scattering.npy", "no process read within 10 s"]);
    assert!(started.elapsed() < Duration::from_secs(90));
    // Staged: nothing of the set is left beside the FIFO.
    assert_eq!(files_in(&tables), ["scattering.npy"]);
}

/// Case 8: a table set that cannot be written whole leaves nothing.
#[test]
fn a_table_set_is_written_whole_or_not_at_all() {
    let dir = tempfile::tempdir().unwrap();
    let tables = dir.path().join("t");
    std::fs::create_dir_all(tables.join("manifest.json")).unwrap();
    let o = precompute_small("mars-collienne", tables.to_str().unwrap());
    assert_refused(&o, &["manifest.json", "folder"]);
    assert_eq!(files_in(&tables), ["manifest.json"]);
}

/// Cases 9–12: composite buffers outside their meaning are errors, tiny
/// negatives (a filter's ringing) are read as 0 and counted, and sky
/// pixels' normals are ignored.
#[test]
fn composite_buffers_outside_their_meaning_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let inputs = export(dir.path());
    let out = dir.path().join("o.exr");
    let depth = read_exr(&inputs.join("depth.exr"));
    let (w, h) = (depth.width, depth.height);
    let z = depth.channels[0].1.clone();
    let surface = z.iter().position(|&d| d > 0.0).expect("a surface pixel");
    let sky = z.iter().position(|&d| d == 0.0).expect("a sky pixel");
    // 9: colour −1 is an error; −1e-6 is clamped and counted.
    edited_exr(&inputs, "color.exr", "negative.exr", |_, v| {
        v[surface] = -1.0
    });
    let o = composite(
        &inputs,
        ["negative.exr", "depth.exr", "camera.toml"],
        &[],
        &out,
    );
    assert_refused(&o, &["--color", "radiance must be ≥ 0"]);
    edited_exr(&inputs, "color.exr", "ringing.exr", |n, v| {
        if n == "R" {
            v[surface] = -1e-7;
            v[sky] = -1e-7;
        }
    });
    let o = composite(
        &inputs,
        ["ringing.exr", "depth.exr", "camera.toml"],
        &[],
        &out,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("2 slightly negative values"),
        "{}",
        stderr(&o)
    );
    // 11: depth outside [0, 1].
    for d in [-0.5, 2.0] {
        write_exr(
            &inputs.join("bad-depth.exr"),
            w,
            h,
            vec![(
                "Z",
                z.iter()
                    .enumerate()
                    .map(|(i, &v)| if i == surface { d } else { v })
                    .collect(),
            )],
        );
        let o = composite(
            &inputs,
            ["color.exr", "bad-depth.exr", "camera.toml"],
            &[],
            &out,
        );
        assert_refused(&o, &["depth", "outside a depth buffer's [0, 1]"]);
    }
    // 10: NaN or zero normals on a surface pixel in albedo mode; on a sky
    // pixel they are ignored.
    let albedo = |normals_file: &str| {
        let n = inputs.join(normals_file);
        let n = n.to_str().unwrap().to_string();
        composite(
            &inputs,
            EXPORTED,
            &["--surface", "albedo", "--normals", &n],
            &out,
        )
    };
    assert!(albedo("normals.exr").status.success());
    for (bad, value) in [("nan-normals.exr", f32::NAN), ("zero-normals.exr", 0.0)] {
        edited_exr(&inputs, "normals.exr", bad, |n, v| {
            if n != "A" {
                v[surface] = value;
            }
        });
        assert_refused(&albedo(bad), &["normals", "surface pixel", "non-zero"]);
    }
    edited_exr(&inputs, "normals.exr", "sky-nan.exr", |n, v| {
        if n != "A" {
            v[sky] = f32::NAN;
        }
    });
    let with_sky_nan = albedo("sky-nan.exr");
    assert!(with_sky_nan.status.success(), "{}", stderr(&with_sky_nan));
    // 12: an albedo of 5.
    edited_exr(&inputs, "color.exr", "albedo5.exr", |_, v| v[surface] = 5.0);
    let n = inputs.join("normals.exr");
    let o = composite(
        &inputs,
        ["albedo5.exr", "depth.exr", "camera.toml"],
        &["--surface", "albedo", "--normals", n.to_str().unwrap()],
        &out,
    );
    assert_refused(&o, &["--color", "an albedo must lie in [0, 1]"]);
}

/// Case 13: a shard with no frames says so (exit 0, nothing written).
#[test]
fn a_shard_without_frames_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let seq = scene_file(dir.path(), |t| {
        format!("{t}\n[sequence]\nsun_elevation_end_deg = 10.0\n")
    });
    let out = dir.path().join("s.png");
    let o = render(
        &seq,
        &[
            "-o",
            out.to_str().unwrap(),
            "--frames",
            "2",
            "--shard",
            "4/5",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("has no frames"), "{}", stderr(&o));
    assert_eq!(files_in(dir.path()), ["scene.toml"]);
}

fn query_lines(command: &str, lines: &[&str]) -> Vec<serde_json::Value> {
    let lines: Vec<Vec<u8>> = lines.iter().map(|l| l.as_bytes().to_vec()).collect();
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_aresky"));
    cmd.args([command, "--atmosphere", "mars-collienne"])
        .env("ARESKY_CACHE_DIR", cache());
    if command == "query" {
        cmd.args(["--resolution", "small", "--orders", "1"]);
    } else {
        cmd.args(["--max-seconds", "0.2"]);
    }
    answer_one_at_a_time(&mut cmd, &lines).0
}

/// Cases 14–16: underground points, unknown keys and a missing id, in
/// `query` and `truth` alike.
#[test]
fn queries_refuse_what_they_once_ignored() {
    let r = 3389500.0;
    let deep = r - 2.389e6;
    let shallow = r - 10_000.0;
    for command in ["query", "truth"] {
        let lines = [
            format!(r#"{{"id":1,"kind":"transmittance","from":[0,0,{deep}],"to":[0,0,{r}]}}"#),
            format!(
                r#"{{"id":2,"kind":"sky","camera":[0,0,{deep}],"view":[1,0,0],"sun":[0,0,1]}}"#
            ),
            format!(
                r#"{{"ID":3,"kind":"transmittance","from":[0,0,{r}],"to":[0,0,{}]}}"#,
                r + 1e4
            ),
            format!(r#"{{"id":4,"kind":"sky","camera":[0,0,{r}],"veiw":[1,0,0],"sun":[0,0,1]}}"#),
            format!(r#"{{"kind":"transmittance","from":[0,0,{shallow}],"to":[0,0,{r}]}}"#),
        ];
        let lines: Vec<&str> = lines.iter().map(String::as_str).collect();
        let a = query_lines(command, &lines);
        let error = |i: usize| a[i]["error"].as_str().unwrap_or_default().to_string();
        assert!(
            error(0).contains("below the datum") && error(0).contains("20000"),
            "{command}: {}",
            error(0)
        );
        assert!(
            error(1).contains("`camera`") && error(1).contains("below the datum"),
            "{}",
            error(1)
        );
        assert!(error(2).contains("unknown field `ID`"), "{}", error(2));
        assert!(error(3).contains("unknown field `veiw`"), "{}", error(3));
        // 10 km below the datum is a place (Earth's deepest trench is 11).
        assert!(a[4].get("error").is_none(), "{command}: {}", a[4]);
        assert!(a[4].get("id").is_none(), "no id, no `id`: {}", a[4]);
        for x in &a {
            assert!(!x.to_string().contains("null"), "{x}");
        }
    }
    let a = query_lines(
        "query",
        &[r#"{"kind":"transmittance_to_top","r":3000000,"mu":0.5}"#],
    );
    assert!(
        a[0]["error"].as_str().unwrap().contains("below the datum"),
        "{}",
        a[0]
    );
}

/// Case 18: negative numbers reach the real range check.
#[test]
fn negative_numbers_get_their_range() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file(dir.path(), |t| t);
    let s = scene.to_str().unwrap();
    for (args, needle) in [
        (
            vec!["query", "--atmosphere", "mars", "--orders", "-1"],
            "--orders `-1`",
        ),
        (
            vec!["render", s, "-o", "a.png", "--width", "-5"],
            "-5 is negative",
        ),
        (
            vec!["render", s, "-o", "a.png", "--frames", "-1"],
            "-1 is negative",
        ),
        (
            vec!["render", s, "-o", "a.png", "--shard", "-1/2"],
            "--shard `-1/2`",
        ),
        (
            vec!["query", "--atmosphere", "mars", "--wavelengths", "-3"],
            "expected 3 to",
        ),
        (
            vec!["query", "--atmosphere", "mars", "--resolution", "-8,8,8,8"],
            "-8 is negative",
        ),
        (
            vec!["truth", "--atmosphere", "mars", "--rel-error", "-1"],
            "--rel-error -1: must lie in (0, 1)",
        ),
        (
            vec!["truth", "--atmosphere", "mars", "--max-seconds", "-1"],
            "--max-seconds -1: must lie",
        ),
        (
            vec!["truth", "--atmosphere", "mars", "--seed", "-1"],
            "-1 is negative",
        ),
    ] {
        let o = aresky_in(&args, cache(), dir.path());
        let e = stderr(&o);
        assert!(!o.status.success(), "{args:?}");
        assert!(e.contains(needle), "{args:?}: {e}");
        assert!(
            !e.contains("unexpected argument") && !e.contains("tip:"),
            "{e}"
        );
    }
}

/// Cases 19–22: messages name the input the user gave.
#[test]
fn messages_name_the_input_given() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("a.png");
    let png = png.to_str().unwrap();
    let huge_unit = scene_file(dir.path(), |t| {
        t.replace(
            "[terrain]\n",
            "[terrain]\nelevation_map = \"map.png\"\nmetres_per_unit = 1e308\n",
        )
    });
    let o = render(&huge_unit, &["-o", png]);
    assert_refused(&o, &["terrain.metres_per_unit", "must be in (0,"]);
    assert!(!stderr(&o).contains("ground-elevation"), "{}", stderr(&o));
    let dusty = scene_file(dir.path(), |t| {
        t.replace("[terrain]\n", "dust_optical_depth = 1e9\n\n[terrain]\n")
    });
    let o = render(&dusty, &["-o", png]);
    assert_refused(&o, &["dust_optical_depth = 1000000000", "[0, 20]"]);
    assert!(!stderr(&o).contains("mie.scattering"), "{}", stderr(&o));

    let inputs = export(dir.path());
    let camera = std::fs::read_to_string(inputs.join("camera.toml")).unwrap()
        + "planet_orientation = [0.0, 0.0, 0.0, 0.0]\n";
    std::fs::write(inputs.join("zero-q.toml"), camera).unwrap();
    let out = dir.path().join("o.exr");
    let o = composite(
        &inputs,
        ["color.exr", "depth.exr", "zero-q.toml"],
        &[],
        &out,
    );
    assert_refused(&o, &["planet_orientation", "non-zero"]);
    let o = composite(
        &inputs,
        EXPORTED,
        &["--exposure", "1e308"],
        &dir.path().join("o.png"),
    );
    assert_refused(&o, &["--exposure 1e308"]);
    assert!(!stderr(&o).contains("--exposure inf"), "{}", stderr(&o));
}

/// Cases 24 and 26: a GPU precompute with fixed orders says how many it
/// computed, and a GPU probe prints no false XDG_RUNTIME_DIR error.
#[test]
fn gpu_runs_say_what_they_did_and_nothing_false() {
    if aresky_gpu::test_context().is_none() {
        return;
    }
    let o = Command::new(env!("CARGO_BIN_EXE_aresky"))
        .args([
            "query",
            "--atmosphere",
            "mars-collienne",
            "--resolution",
            "small",
        ])
        .args(["--orders", "2", "--precompute-device", "gpu", "--no-cache"])
        .env("ARESKY_CACHE_DIR", cache())
        .env_remove("XDG_RUNTIME_DIR")
        .output()
        .unwrap();
    let e = stderr(&o);
    assert!(o.status.success(), "{e}");
    assert!(e.contains("2 orders (their shares are not measured"), "{e}");
    assert!(!e.contains("0 orders"), "{e}");
    assert!(!e.contains("XDG_RUNTIME_DIR"), "{e}");
}

/// Case 25: a dangling `--export-inputs` is refused before rendering.
#[test]
fn a_dangling_export_folder_is_refused_before_rendering() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file(dir.path(), |t| t);
    let link = dir.path().join("inputs");
    std::os::unix::fs::symlink(dir.path().join("gone"), &link).unwrap();
    let png = dir.path().join("a.png");
    let o = render(
        &scene,
        &[
            "-o",
            png.to_str().unwrap(),
            "--export-inputs",
            link.to_str().unwrap(),
        ],
    );
    assert_refused(&o, &["--export-inputs", "symlink to a missing folder"]);
    assert!(!stderr(&o).contains("wrote"), "refused before the render");
    assert!(!png.exists());
}

/// Case 27: `precompute` of a spectral atmosphere writes its folded
/// luminance tables and, with `--groups`, each group's own set.
#[test]
fn precompute_exports_the_spectral_tables() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t");
    let o = aresky(&[
        "precompute",
        "--atmosphere",
        "mars",
        "--wavelengths",
        "6",
        "--resolution",
        "small",
        "--orders",
        "1",
        "--groups",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let manifest = |d: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(d.join("manifest.json")).unwrap()).unwrap()
    };
    let top = manifest(&out);
    assert!(
        top["channels"].as_str().unwrap().contains("linear sRGB"),
        "{top}"
    );
    assert!(top["channels"].as_str().unwrap().contains("6 wavelengths"));
    let mut wavelengths = Vec::new();
    for g in ["group-00", "group-01"] {
        let m = manifest(&out.join(g));
        assert!(m.get("channels").is_none());
        wavelengths.extend(
            m["wavelengths_nm"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap()),
        );
    }
    let expected = aresky_atmosphere::spectral::visible_wavelengths_nm(6);
    assert_eq!(wavelengths.len(), 6);
    for w in &expected {
        assert!(
            wavelengths.iter().any(|x| (x - w).abs() < 1e-9),
            "{w} nm not in a group: {wavelengths:?}"
        );
    }
    // The folded tables are not a group's own.
    let s = |d: &Path| std::fs::read(d.join("scattering.npy")).unwrap();
    assert_ne!(s(&out), s(&out.join("group-00")));
    assert!(!out.join("group-02").exists());
    // --groups needs a spectral atmosphere.
    let o = aresky(&[
        "precompute",
        "--atmosphere",
        "mars-collienne",
        "--groups",
        "--out",
        dir.path().join("u").to_str().unwrap(),
    ]);
    assert_refused(&o, &["--groups", "spectral"]);
}
