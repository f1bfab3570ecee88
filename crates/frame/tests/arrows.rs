//! The crate arrows point down: each crate's `[dependencies]` names only
//! aresky crates below it in the pipeline (docs/layout.md). Dev
//! dependencies are free (tests put the atmosphere over the renderer).

use std::path::Path;

/// Each crate and the aresky crates it may depend on.
const ALLOWED: &[(&str, &[&str])] = &[
    ("frame", &[]),
    ("atmosphere", &[]),
    ("ephemeris", &[]),
    ("reference", &["aresky-atmosphere"]),
    ("composite", &["aresky-frame", "aresky-atmosphere"]),
    // The GPU pass and the CPU composite are siblings: both take the
    // frame's pass settings.
    ("gpu", &["aresky-frame", "aresky-atmosphere"]),
    ("scene", &["aresky-frame", "aresky-ephemeris"]),
    ("model", &["aresky-atmosphere", "aresky-gpu"]),
    (
        "pipeline",
        &[
            "aresky-frame",
            "aresky-atmosphere",
            "aresky-composite",
            "aresky-gpu",
            "aresky-model",
            "aresky-scene",
            "aresky-ephemeris",
        ],
    ),
];

/// The aresky crates in a manifest's `[dependencies]` table.
fn aresky_dependencies(manifest: &str) -> Vec<String> {
    let mut in_deps = false;
    let mut out = Vec::new();
    for line in manifest.lines().map(str::trim) {
        if line.starts_with('[') {
            in_deps = line == "[dependencies]";
            continue;
        }
        if in_deps && line.starts_with("aresky-") {
            let name = line.split(['.', ' ', '=']).next().unwrap_or_default();
            out.push(name.to_string());
        }
    }
    out
}

#[test]
fn crate_dependencies_point_down_the_pipeline() {
    let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for (name, allowed) in ALLOWED {
        let path = crates.join(name).join("Cargo.toml");
        let manifest =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        for dep in aresky_dependencies(&manifest) {
            assert!(
                allowed.contains(&dep.as_str()),
                "crates/{name} depends on {dep}, which is not below it in the pipeline"
            );
        }
    }
}

#[test]
fn the_parser_sees_dependencies() {
    let deps = aresky_dependencies("[dependencies]\naresky-gpu.workspace = true\nglam = \"1\"\n[dev-dependencies]\naresky-scene.workspace = true\n");
    assert_eq!(deps, ["aresky-gpu"]);
}
