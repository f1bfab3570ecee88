//! The test suite's short fuzz run: every seed of every target, then a few
//! hundred seeded mutations of them, through the same targets AFL++ runs
//! (no panic, no non-finite output, no input taking more than 10 s).
//! `ARESKY_FUZZ_CASES` sets the mutations per target (default 300).

use aresky_fuzz::mutate::{mutate, Rng};
use aresky_fuzz::targets::{run, NAMES};
use std::path::PathBuf;
use std::time::{Duration, Instant};

fn seeds(target: &str) -> Vec<(String, Vec<u8>)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("seeds")
        .join(target);
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| {
            let p = e.unwrap().path();
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect();
    v.sort();
    assert!(!v.is_empty(), "no seeds for {target}");
    v
}

/// Runs one input, naming it if it panics or takes too long.
fn run_one(target: &str, what: &str, input: &[u8]) {
    let started = Instant::now();
    let result = std::panic::catch_unwind(|| run(target, input));
    if result.is_err() {
        let file = std::env::temp_dir().join(format!("aresky-fuzz-{target}-crash"));
        let _ = std::fs::write(&file, input);
        panic!(
            "{target}: {what} panicked (input saved to {})",
            file.display()
        );
    }
    assert!(
        started.elapsed() < Duration::from_secs(10),
        "{target}: {what} took {:?} (a hang)",
        started.elapsed()
    );
}

fn short_run(target: &str) {
    let cases: usize = std::env::var("ARESKY_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300);
    let seeds = seeds(target);
    for (name, bytes) in &seeds {
        run_one(target, &format!("seed {name}"), bytes);
    }
    let mut rng = Rng::new(0xA7E5 ^ target.len() as u64);
    for case in 0..cases {
        let (_, base) = &seeds[rng.below(seeds.len())];
        let (_, other) = &seeds[rng.below(seeds.len())];
        let mut input = mutate(&mut rng, base, other);
        // Stack a few mutations now and then.
        for _ in 0..rng.below(3) {
            input = mutate(&mut rng, &input, other);
        }
        run_one(target, &format!("mutation {case}"), &input);
    }
}

#[test]
fn every_target_has_seeds() {
    for t in NAMES {
        assert!(!seeds(t).is_empty());
    }
}

#[test]
fn atmosphere_toml() {
    short_run("atmosphere_toml");
}

#[test]
fn phase_table() {
    short_run("phase_table");
}

#[test]
fn scene_toml() {
    short_run("scene_toml");
}

#[test]
fn camera_toml() {
    short_run("camera_toml");
}

#[test]
fn exr_input() {
    short_run("exr_input");
}

#[test]
fn npy_table() {
    short_run("npy_table");
}

#[test]
fn manifest_json() {
    short_run("manifest_json");
}

#[test]
fn query_line() {
    short_run("query_line");
}

#[test]
fn composite_inputs() {
    short_run("composite_inputs");
}
