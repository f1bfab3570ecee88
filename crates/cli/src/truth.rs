//! `aresky truth`: the Monte Carlo ground truth (`aresky-reference`) on
//! `aresky query`'s JSON Lines: `sky`, `sky_to_point`, `irradiance`,
//! `transmittance`, answered with the radiance of all orders, its standard
//! error, the first ten orders and the number of paths.

use crate::query::serve_lines;
use anyhow::{bail, Result};
use aresky_reference::query::answer_line;
use aresky_reference::{Reference, StopRule};
use clap::Args;
use std::process::ExitCode;

#[derive(Args, Debug)]
pub struct TruthArgs {
    /// A preset or an atmosphere TOML file.
    #[arg(long)]
    pub atmosphere: String,
    /// Stop a query once every channel's relative standard error is below this.
    #[arg(long, default_value = "0.003", allow_hyphen_values = true)]
    pub rel_error: f64,
    /// … or after this many seconds per query.
    #[arg(long, default_value = "120", allow_hyphen_values = true)]
    pub max_seconds: f64,
    /// Seed of the paths (query line n, path i use (seed, n, i)).
    #[arg(long, default_value = "1", allow_hyphen_values = true, value_parser = crate::options::whole_number::<u64>)]
    pub seed: u64,
}

pub fn run(args: TruthArgs) -> Result<ExitCode> {
    if !(args.rel_error > 0.0 && args.rel_error < 1.0) {
        bail!("--rel-error {}: must lie in (0, 1)", args.rel_error);
    }
    if !(args.max_seconds > 0.0 && args.max_seconds <= 1e6) {
        bail!("--max-seconds {}: must lie in (0, 1e6]", args.max_seconds);
    }
    // The recipe's parameters, as the tables of `query` get them.
    let params = aresky_model::AtmosphereRecipe::named(&args.atmosphere).parameters()?;
    let reference = Reference::new(params);
    let rule = StopRule {
        rel_error: args.rel_error,
        max_seconds: args.max_seconds,
        seed: args.seed,
        ..StopRule::default()
    };
    serve_lines("truth", |line, n| answer_line(&reference, line, n, &rule))
}
