//! The `aresky` binary: query protocol, precompute folder, bad input.

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_atmosphere::tables::TableResolution;
use serde_json::Value;
use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

fn aresky(args: &[&str], stdin: &str, cache: &Path) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_aresky"))
        .args(args)
        .env("ARESKY_CACHE_DIR", cache)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    child.wait_with_output().unwrap()
}

const SMALL: &[&str] = &["--resolution", "small", "--orders", "2"];

fn query(atmosphere: &str, lines: &str, cache: &Path) -> (Vec<Value>, Output) {
    let mut args = vec!["query", "--atmosphere", atmosphere];
    args.extend_from_slice(SMALL);
    let out = aresky(&args, lines, cache);
    let values = String::from_utf8(out.stdout.clone())
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    (values, out)
}

fn assert_close(a: [f64; 3], b: [f64; 3]) {
    for (x, y) in a.iter().zip(&b) {
        assert!(
            (x - y).abs() <= 1e-12 * y.abs().max(1e-30),
            "{a:?} vs {b:?}"
        );
    }
}

fn vec3(v: &Value) -> [f64; 3] {
    let a = v.as_array().unwrap();
    [
        a[0].as_f64().unwrap(),
        a[1].as_f64().unwrap(),
        a[2].as_f64().unwrap(),
    ]
}

#[test]
fn query_answers_every_kind_and_matches_the_library() {
    let cache = tempfile::tempdir().unwrap();
    let r = 3_389_500.0 + 2.0;
    let input = format!(
        concat!(
            "{{\"id\":1,\"kind\":\"sky\",\"camera\":[0,0,{r}],\"view\":[1,0,0.2],\"sun\":[0,2,1]}}\n",
            "{{\"id\":\"b\",\"kind\":\"sky_to_point\",\"camera\":[0,0,{r}],\"point\":[20000,0,{r}],\"sun\":[0,1,1]}}\n",
            "\n",
            "{{\"id\":3,\"kind\":\"irradiance\",\"point\":[0,0,{r}],\"normal\":[0,0,1],\"sun\":[0,0,1]}}\n",
            "{{\"id\":4,\"kind\":\"transmittance_to_top\",\"r\":{r},\"mu\":0.5}}\n",
            "{{\"id\":5,\"kind\":\"atmosphere\"}}\n",
        ),
        r = r
    );
    let (out, status) = query("mars-collienne", &input, cache.path());
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    assert_eq!(out.len(), 5, "one line per query, blank lines skipped");
    assert_eq!(out[0]["id"], 1);
    assert_eq!(out[1]["id"], "b");
    assert_eq!(out[4]["name"], "mars-collienne");
    assert_eq!(vec3(&out[4]["wavelengths"]), [680.0, 510.0, 440.0]);

    // The same answers from the library (directions normalised by the CLI).
    let p = preset("mars-collienne").unwrap();
    let s = PrecomputeSettings {
        resolution: TableResolution::small(),
        ..PrecomputeSettings::with_orders(2)
    };
    // The recipe's tables: with the multiple-scattering pair, so that
    // single scattering is integrated per ray.
    let tables = aresky_atmosphere::precompute::multiple::with_multiple_scattering(
        &p,
        precompute(&p, &s, &|_| {}).unwrap(),
        &s,
    )
    .unwrap();
    let m = AtmosphereModel::new(p.clone(), tables);
    let cam = glam::DVec3::new(0.0, 0.0, r);
    let sky = m.sky_radiance(
        cam,
        glam::DVec3::new(1.0, 0.0, 0.2),
        glam::DVec3::new(0.0, 2.0, 1.0),
    );
    assert_close(vec3(&out[0]["radiance"]), sky.radiance.to_array());
    assert_close(vec3(&out[0]["transmittance"]), sky.transmittance.to_array());
    let (e_sun, e_sky) = m.sun_and_sky_irradiance(cam, glam::DVec3::Z, glam::DVec3::Z);
    assert_close(vec3(&out[2]["sun"]), e_sun.to_array());
    assert_close(vec3(&out[2]["sky"]), e_sky.to_array());
    assert_close(
        vec3(&out[3]["transmittance"]),
        m.transmittance_to_top(r, 0.5).to_array(),
    );
}

#[test]
fn bad_query_lines_get_errors_and_the_rest_go_on() {
    let cache = tempfile::tempdir().unwrap();
    let input = concat!(
        "not json\n",
        "{\"id\":7,\"kind\":\"sky\",\"camera\":[0,0,6360100],\"view\":[0,0,0],\"sun\":[0,0,1]}\n",
        "{\"id\":8,\"kind\":\"sky\",\"camera\":[0,0,6360100],\"sun\":[0,0,1]}\n",
        "{\"id\":9,\"kind\":\"teleport\"}\n",
        "{\"id\":10,\"kind\":\"transmittance_to_top\",\"r\":6360100,\"mu\":2}\n",
        "[1,2]\n",
        "{\"id\":11,\"kind\":\"sky\",\"camera\":[0,0,6360100],\"view\":[0,0,1],\"sun\":[0,0,1]}\n",
    );
    let (out, status) = query("earth", input, cache.path());
    assert!(!status.status.success(), "a failed line must fail the run");
    assert_eq!(out.len(), 7);
    let err = |i: usize| out[i]["error"].as_str().unwrap_or("").to_string();
    assert!(
        err(0).contains("line 1") && err(0).contains("JSON"),
        "{}",
        err(0)
    );
    assert!(
        err(1).contains("view") && err(1).contains("non-zero"),
        "{}",
        err(1)
    );
    assert_eq!(out[1]["id"], 7);
    assert!(err(2).contains("missing field `view`"), "{}", err(2));
    assert!(err(3).contains("unknown kind `teleport`"), "{}", err(3));
    assert!(err(4).contains("mu"), "{}", err(4));
    assert!(err(5).contains("JSON object"), "{}", err(5));
    assert!(out[6].get("error").is_none() && out[6]["radiance"].is_array());
}

#[test]
fn precompute_writes_a_folder_and_uses_the_cache() {
    let cache = tempfile::tempdir().unwrap();
    let out_dir = tempfile::tempdir().unwrap();
    let target = out_dir.path().join("tables");
    let t = target.to_str().unwrap();
    let mut args = vec!["precompute", "--atmosphere", "earth", "--out", t];
    args.extend_from_slice(SMALL);
    let first = aresky(&args, "", cache.path());
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    assert!(String::from_utf8_lossy(&first.stderr).contains("computed tables"));
    for f in [
        "manifest.json",
        "optical_depth.npy",
        "irradiance.npy",
        "scattering.npy",
        "single_mie_scattering.npy",
    ] {
        assert!(target.join(f).is_file(), "missing {f}");
    }
    let manifest: Value =
        serde_json::from_str(&std::fs::read_to_string(target.join("manifest.json")).unwrap())
            .unwrap();
    assert_eq!(manifest["settings"]["scattering_orders"], 2);
    let second = aresky(&args, "", cache.path());
    assert!(second.status.success());
    assert!(
        !String::from_utf8_lossy(&second.stderr).contains("computed tables"),
        "second run must load the cache"
    );
    args.push("--no-cache");
    let third = aresky(&args, "", cache.path());
    assert!(String::from_utf8_lossy(&third.stderr).contains("cache disabled"));
}

#[test]
fn bad_input_fails_cleanly() {
    let cache = tempfile::tempdir().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        let o = aresky(args, "", cache.path());
        assert!(!o.status.success(), "{args:?} should fail");
        let e = String::from_utf8_lossy(&o.stderr).to_string();
        assert!(!e.contains("panicked"), "{e}");
        e
    };
    let out = dir.path().join("out");
    let out_s = out.to_str().unwrap();
    let e = run(&["precompute", "--atmosphere", "venus", "--out", out_s]);
    assert!(e.contains("earth") && e.contains("mars-collienne"), "{e}");
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "name = \"x\"\nbottom_radius = 1.0\nsparkle = true\n").unwrap();
    let e = run(&[
        "precompute",
        "--atmosphere",
        bad.to_str().unwrap(),
        "--out",
        out_s,
    ]);
    assert!(e.contains("bad.toml") && e.contains("sparkle"), "{e}");
    assert!(!out.exists(), "no output folder after a failed run");
    let e = run(&[
        "precompute",
        "--atmosphere",
        "earth",
        "--resolution",
        "0,64,16,8",
        "--out",
        out_s,
    ]);
    assert!(e.contains("scattering_r"), "{e}");
    let e = run(&["query", "--atmosphere", "earth", "--orders", "0"]);
    assert!(e.contains("orders"), "{e}");
    // An output path below a regular file cannot be created.
    let file = dir.path().join("plain-file");
    std::fs::write(&file, "x").unwrap();
    let under = file.join("tables");
    let e = run(&[
        "precompute",
        "--atmosphere",
        "earth",
        "--resolution",
        "small",
        "--out",
        under.to_str().unwrap(),
    ]);
    assert!(e.contains("--out"), "{e}");
}

#[test]
fn sun_prints_json_and_refuses_bad_input() {
    let cache = tempfile::tempdir().unwrap();
    let out = aresky(
        &[
            "sun",
            "--body",
            "mars",
            "--site",
            "gale",
            "--utc",
            "2000-01-06T00:00:00Z",
        ],
        "",
        cache.path(),
    );
    assert!(out.status.success());
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "ls",
        "subsolar_latitude",
        "subsolar_longitude_west",
        "lmst",
        "ltst",
        "solar_zenith",
        "solar_azimuth",
        "distance_au",
    ] {
        assert!(v[key].is_f64(), "missing {key}: {v}");
    }
    // The reference facts' worked example (Λ = 0 there; Ls does not depend on the site).
    assert!((v["ls"].as_f64().unwrap() - 277.187589).abs() < 1e-4);
    let earth = aresky(
        &[
            "sun",
            "--body",
            "earth",
            "--site",
            "-33.9,18.4",
            "--utc",
            "2024-03-20T10:50:00Z",
        ],
        "",
        cache.path(),
    );
    let e: Value = serde_json::from_slice(&earth.stdout).unwrap();
    assert!(e["solar_zenith"].as_f64().unwrap() < 40.0, "{e}");
    for (args, needle) in [
        (
            vec!["sun", "--site", "olympus", "--utc", "2015-04-15T23:10:00Z"],
            "gale",
        ),
        (
            vec!["sun", "--site", "95,0", "--utc", "2015-04-15T23:10:00Z"],
            "latitude",
        ),
        (
            vec!["sun", "--site", "gale", "--utc", "2015-04-15T23:10:61Z"],
            "utc",
        ),
        (
            vec![
                "sun",
                "--body",
                "earth",
                "--site",
                "gale",
                "--utc",
                "2015-04-15T23:10:00Z",
            ],
            "Mars",
        ),
    ] {
        let o = aresky(&args, "", cache.path());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && err.contains(needle) && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn spectral_query_answers_per_wavelength_with_photometric_units() {
    let dir = tempfile::tempdir().unwrap();
    let lines = concat!(
        r#"{"id":1,"kind":"sky","camera":[0,0,3389502],"view":[0,0.3,1],"sun":[0.5,0,0.866]}"#,
        "\n",
        r#"{"id":2,"kind":"irradiance","point":[0,0,3389502],"normal":[0,0,1],"sun":[0.5,0,0.866]}"#,
        "\n",
        r#"{"id":3,"kind":"solar_radiance"}"#,
        "\n",
        r#"{"id":4,"kind":"atmosphere"}"#,
        "\n"
    );
    let mut args = vec!["query", "--atmosphere", "mars", "--wavelengths", "15"];
    args.extend_from_slice(SMALL);
    let out = aresky(&args, lines, dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Vec<Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let numbers = |v: &Value| -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let wavelengths = numbers(&v[3]["wavelengths"]);
    assert_eq!(wavelengths.len(), 15);
    assert!(wavelengths.windows(2).all(|w| w[1] > w[0]) && wavelengths[0] == 360.0);
    // Luminance = 683 lm/W × Σ L(λ) ∫_bin ȳ, from the CIE tables directly.
    let weights = aresky_atmosphere::physics::spectra::xyz_weights(&wavelengths);
    let photometric =
        |l: &[f64]| 683.0 * l.iter().zip(&weights).map(|(l, w)| l * w[1]).sum::<f64>();
    let sky = numbers(&v[0]["radiance"]);
    assert_eq!(sky.len(), 15);
    let lum = v[0]["luminance"].as_f64().unwrap();
    assert!((lum / photometric(&sky) - 1.0).abs() < 1e-9, "{lum}");
    assert!((numbers(&v[0]["xyz"])[1] - lum).abs() < 1e-9 * lum);
    let sky_lux = v[1]["sky_illuminance"].as_f64().unwrap();
    assert!((sky_lux / photometric(&numbers(&v[1]["sky"])) - 1.0).abs() < 1e-9);
    // The sun: luminance × its solid angle is the extraterrestrial
    // illuminance, 133.8 klx at 1 AU (Darula et al. 2005) over 1.5237².
    let alpha = 0.00935 / 2.0 / 1.523_679;
    let e_top = v[2]["luminance"].as_f64().unwrap() * std::f64::consts::PI * alpha * alpha;
    let expected = 133_800.0 / (1.523_679f64 * 1.523_679);
    println!("sun at Mars: {e_top:.0} lx (expected {expected:.0}); sky {sky_lux:.0} lx; zenith {lum:.0} cd/m²");
    assert!((e_top / expected - 1.0).abs() < 0.02, "{e_top} lx");
}

/// `--precompute-device gpu` computes the tables the cache lacks on the GPU
/// (lavapipe in CI), caches them, and answers as the CPU's tables do; with
/// `auto` a CPU driver is passed over for the CPU's own kernels.
#[test]
fn tables_missing_from_the_cache_are_computed_on_the_gpu_when_asked() {
    let Some(ctx) = aresky_gpu::test_context() else {
        return;
    };
    let cpu_driver = ctx.is_cpu_driver();
    drop(ctx);
    let line = concat!(
        r#"{"id":1,"kind":"sky","camera":[0,0,3389502],"view":[0,0.3,1],"sun":[0.5,0,0.866]}"#,
        "\n",
        r#"{"id":2,"kind":"sky","camera":[0,0,3389502],"view":[0.9,0,0.1],"sun":[0.5,0,0.866]}"#,
        "\n"
    );
    let answers = |device: &str, cache: &Path| {
        let mut args = vec!["query", "--atmosphere", "mars", "--wavelengths", "6"];
        args.extend_from_slice(SMALL);
        args.extend_from_slice(&["--precompute-device", device]);
        let out = aresky(&args, line, cache);
        let stderr = String::from_utf8_lossy(&out.stderr).to_string();
        assert!(out.status.success(), "{stderr}");
        let radiance: Vec<Vec<f64>> = String::from_utf8(out.stdout)
            .unwrap()
            .lines()
            .map(|l| {
                let v: Value = serde_json::from_str(l).unwrap();
                v["radiance"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect()
            })
            .collect();
        (radiance, stderr)
    };
    let (gpu_dir, cpu_dir) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let (gpu, said) = answers("gpu", gpu_dir.path());
    assert!(said.contains(") on the GPU: "), "{said}");
    let (cpu, said) = answers("cpu", cpu_dir.path());
    assert!(said.contains(") on the CPU; "), "{said}");
    for (g, c) in gpu.iter().flatten().zip(cpu.iter().flatten()) {
        assert!((g / c - 1.0).abs() < 5e-3, "GPU {gpu:?} vs CPU {cpu:?}");
    }
    // The GPU's tables were cached: a second run reads them.
    let (again, said) = answers("gpu", gpu_dir.path());
    assert!(!said.contains("computed tables"), "{said}");
    assert_eq!(again, gpu);
    // `auto` takes the GPU only where it is not a CPU driver.
    let auto_dir = tempfile::tempdir().unwrap();
    let (_, said) = answers("auto", auto_dir.path());
    assert_eq!(said.contains(") on the GPU: "), !cpu_driver, "{said}");
}
