//! Every WGSL function of the workspace has a Rust twin or says why not
//! (issue 26's naming rule): its name is a Rust function's, or the comment
//! above it names the Rust item it mirrors (a path with `::`), or says "No
//! Rust twin" and why. Entry points (`@vertex`, `@fragment`, `@compute`)
//! are kernels, tested whole against the CPU by their pass's tests.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn files(dir: &Path, ext: &str, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            if p.file_name().is_some_and(|n| n != "target") {
                files(&p, ext, out);
            }
        } else if p.extension().is_some_and(|x| x == ext) {
            out.push(p);
        }
    }
}

/// The names after `fn ` in `text`.
fn fn_names(text: &str) -> impl Iterator<Item = &str> {
    text.split("fn ").skip(1).filter_map(|rest| {
        let end = rest.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))?;
        (end > 0).then(|| &rest[..end])
    })
}

#[test]
fn every_wgsl_function_has_a_rust_twin_or_says_why_not() {
    let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let (mut rust, mut wgsl) = (Vec::new(), Vec::new());
    files(&crates, "rs", &mut rust);
    files(&crates, "wgsl", &mut wgsl);
    let rust_fns: BTreeSet<String> = rust
        .iter()
        .filter(|p| p.components().any(|c| c.as_os_str() == "src"))
        .flat_map(|p| {
            let text = std::fs::read_to_string(p).unwrap();
            fn_names(&text).map(str::to_string).collect::<Vec<_>>()
        })
        .collect();
    assert!(
        rust_fns.contains("sky_radiance"),
        "the Rust sources were read"
    );
    assert!(wgsl.len() >= 20, "the shaders were found: {wgsl:?}");
    let mut missing = Vec::new();
    let mut checked = 0;
    for file in &wgsl {
        let text = std::fs::read_to_string(file).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        for (i, line) in lines.iter().enumerate() {
            let Some(rest) = line.strip_prefix("fn ") else {
                continue;
            };
            let name: String = rest
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            // The attributes, then the comment, above the function.
            let mut j = i;
            let mut entry_point = false;
            while j > 0 && lines[j - 1].starts_with('@') {
                entry_point |= ["@vertex", "@fragment", "@compute"]
                    .iter()
                    .any(|a| lines[j - 1].starts_with(a));
                j -= 1;
            }
            let mut comment = String::new();
            while j > 0 && lines[j - 1].starts_with("//") {
                comment.insert_str(0, lines[j - 1]);
                j -= 1;
            }
            checked += 1;
            let explained = rust_fns.contains(&name)
                || comment.contains("::")
                || comment.contains("No Rust twin");
            if !entry_point && !explained {
                missing.push(format!("{}: fn {name}", file.display()));
            }
        }
    }
    assert!(checked >= 100, "{checked} WGSL functions found");
    assert!(
        missing.is_empty(),
        "WGSL functions with no Rust twin and no reason:\n{}",
        missing.join("\n")
    );
}
