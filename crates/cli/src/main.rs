//! `aresky`: command line of the aresky atmosphere renderer.

use aresky_cli::{composite_cmd, precompute_cmd, query, render, sun, truth, view};
use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "aresky",
    version,
    about = "Physically based planetary atmospheres (Mars, Earth)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Precompute the tables of an atmosphere and write them to a folder.
    Precompute(precompute_cmd::PrecomputeArgs),
    /// Answer radiance queries (JSON Lines on stdin, one JSON line each on stdout).
    Query(query::QueryArgs),
    /// The sun's position on Mars or Earth for a UTC time and a site (JSON).
    Sun(sun::SunArgs),
    /// Render a scene (built-in or TOML file) to PNG (and EXR).
    Render(render::RenderArgs),
    /// Add the atmosphere to another renderer's EXR colour + depth.
    Composite(composite_cmd::CompositeArgs),
    /// Fly over a scene in a window, with the sun, the dust and the exposure live.
    View(view::ViewArgs),
    /// Monte Carlo ground truth for `query`'s JSON Lines (all orders, with standard errors).
    Truth(truth::TruthArgs),
}

/// Points an unset `XDG_RUNTIME_DIR` at a private folder of this user's
/// (made 0700 under the temporary folder), so that Mesa's Vulkan drivers do
/// not print a false "XDG_RUNTIME_DIR is invalid" on every GPU probe. The
/// CLI's own environment only: the library never touches a host's.
fn give_mesa_a_runtime_dir() {
    use std::os::unix::fs::{DirBuilderExt, MetadataExt, PermissionsExt};
    if std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|v| !v.is_empty()) {
        return;
    }
    let Ok(uid) = std::fs::metadata("/proc/self").map(|m| m.uid()) else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("aresky-runtime-{uid}"));
    let _ = std::fs::DirBuilder::new().mode(0o700).create(&dir);
    // Only a folder that is this user's alone (not a planted one).
    let private = std::fs::symlink_metadata(&dir)
        .is_ok_and(|m| m.is_dir() && m.uid() == uid && m.permissions().mode() & 0o077 == 0);
    if private {
        // Single-threaded still: nothing else reads the environment yet.
        std::env::set_var("XDG_RUNTIME_DIR", &dir);
    }
}

fn main() -> ExitCode {
    give_mesa_a_runtime_dir();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Precompute(a) => precompute_cmd::run(a),
        Command::Query(a) => query::run(a),
        Command::Sun(a) => sun::run(a),
        Command::Render(a) => render::run(a),
        Command::Composite(a) => composite_cmd::run(a),
        Command::Truth(a) => truth::run(a),
        Command::View(a) => view::run(a),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
