//! Running the `aresky` binary in the hardening tests: a shared table
//! cache, refusals (exit 1, never a panic's 101), a small scene.
#![allow(dead_code)] // each test binary uses some of them

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

pub fn aresky_in(args: &[&str], cache: &Path, cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_aresky"))
        .args(args)
        .env("ARESKY_CACHE_DIR", cache)
        .current_dir(cwd)
        .output()
        .unwrap()
}

/// One table cache for the whole binary (its first use computes the small
/// mars tables once).
pub fn cache() -> &'static Path {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIR.get_or_init(|| tempfile::tempdir().unwrap()).path()
}

pub fn aresky(args: &[&str]) -> Output {
    aresky_in(args, cache(), Path::new("."))
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit 1 with a message containing every needle (never a panic's 101).
pub fn assert_refused(o: &Output, needles: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(1), "exit code; stderr: {e}");
    for n in needles {
        assert!(e.contains(n), "stderr lacks `{n}`: {e}");
    }
}

/// The mars-noon scene at 32×18 with 2 orders, edited, in `dir`.
pub fn scene_file(dir: &Path, edit: impl Fn(String) -> String) -> PathBuf {
    let text = include_str!("../../../../scenes/mars-noon.toml")
        .replace("orders = \"auto\"", "orders = 2")
        .replace("width = 1280", "width = 32")
        .replace("height = 720", "height = 18");
    let path = dir.join("scene.toml");
    std::fs::write(&path, edit(text)).unwrap();
    path
}

pub fn render(scene: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "render",
        scene.to_str().unwrap(),
        "--resolution",
        "small",
        "--device",
        "cpu",
    ];
    args.extend_from_slice(extra);
    aresky(&args)
}

pub fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    v.sort();
    v
}

/// The scene's exported inputs (colour, depth, normals, camera) in `dir`.
pub fn export(dir: &Path) -> PathBuf {
    let scene = scene_file(dir, |t| t);
    let inputs = dir.join("inputs");
    let o = render(
        &scene,
        &[
            "-o",
            dir.join("r.png").to_str().unwrap(),
            "--export-inputs",
            inputs.to_str().unwrap(),
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    inputs
}
