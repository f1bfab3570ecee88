//! `aresky query`: the radiance probe. JSON Lines in, one JSON line out per
//! query; a bad line gets `{"id":…,"error":…}` and the rest go on (the
//! protocol is `aresky_atmosphere::evaluate::query`).

use crate::options::AtmosphereArgs;
use anyhow::Result;
use aresky_atmosphere::evaluate::query::{answer_line, answer_line_with};
use aresky_atmosphere::spectral::query::answer as spectral_answer;
use clap::Args;
use serde_json::Value;
use std::io::{BufRead, Write};
use std::process::ExitCode;

#[derive(Args, Debug)]
pub struct QueryArgs {
    #[command(flatten)]
    pub atmosphere: AtmosphereArgs,
}

pub fn run(args: QueryArgs) -> Result<ExitCode> {
    let built = args.atmosphere.build()?;
    // Spectral: one value per wavelength, with luminance, XYZ and lux.
    if let Some(model) = built.spectral {
        return serve_lines("query", |line, n| {
            answer_line_with(line, n, |q| spectral_answer(&model, q))
        });
    }
    serve_lines("query", |line, n| answer_line(&built.model, line, n))
}

/// Reads JSON Lines from stdin and writes `answer(line, number)` for each
/// (None: a blank line, no answer), flushed at once: a client that waits
/// for each answer must not deadlock. Exit code 1 if any line failed.
pub fn serve_lines(
    command: &str,
    answer: impl Fn(&[u8], usize) -> Option<(Value, bool)>,
) -> Result<ExitCode> {
    let stdin = std::io::stdin();
    let mut input = stdin.lock();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let mut failures = 0usize;
    let mut line = Vec::new();
    for n in 1.. {
        line.clear();
        if input.read_until(b'\n', &mut line)? == 0 {
            break;
        }
        let text = line.strip_suffix(b"\n").unwrap_or(&line);
        let text = text.strip_suffix(b"\r").unwrap_or(text);
        let Some((answer, failed)) = answer(text, n) else {
            continue;
        };
        failures += failed as usize;
        writeln!(out, "{answer}")?;
        out.flush()?;
    }
    if failures > 0 {
        eprintln!("aresky {command}: {failures} line(s) failed");
        return Ok(ExitCode::FAILURE);
    }
    Ok(ExitCode::SUCCESS)
}
