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

fn main() -> ExitCode {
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
