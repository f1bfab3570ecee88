//! `aresky precompute`: tables of an atmosphere into a folder.

use crate::options::AtmosphereArgs;
use anyhow::{Context, Result};
use aresky_atmosphere::io::output::check_outputs_spare_inputs;
use aresky_atmosphere::io::table_files::{write_tables, TABLE_FOLDER_FILES};
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args, Debug)]
pub struct PrecomputeArgs {
    #[command(flatten)]
    pub atmosphere: AtmosphereArgs,
    /// Output folder (created if missing): manifest.json and one .npy per table.
    #[arg(long)]
    pub out: PathBuf,
}

/// Fails early, before minutes of work, if `dir` cannot be written.
fn check_writable(dir: &std::path::Path) -> Result<()> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("--out {}: cannot create the folder", dir.display()))?;
    let probe = dir.join(format!(".aresky-write-test{}", std::process::id()));
    std::fs::write(&probe, b"")
        .with_context(|| format!("--out {}: folder is not writable", dir.display()))?;
    let _ = std::fs::remove_file(probe);
    Ok(())
}

pub fn run(args: PrecomputeArgs) -> Result<ExitCode> {
    if let Some(crate::options::Wavelengths::Spectral(n)) = args.atmosphere.wavelengths {
        anyhow::bail!(
            "--wavelengths {n}: `precompute` writes one three-wavelength table set; a spectral atmosphere's groups are cached by the commands that use them"
        );
    }
    let params = args.atmosphere.at_ground(&args.atmosphere.params()?)?;
    let settings = args.atmosphere.settings()?;
    let outputs: Vec<std::path::PathBuf> = TABLE_FOLDER_FILES
        .iter()
        .map(|f| args.out.join(f))
        .collect();
    let outputs: Vec<(&str, &std::path::Path)> =
        outputs.iter().map(|p| ("--out", p.as_path())).collect();
    let inputs: Vec<_> = args.atmosphere.input_file().into_iter().collect();
    check_outputs_spare_inputs(&outputs, &inputs)?;
    check_writable(&args.out)?;
    let tables = args.atmosphere.tables(&params, &settings)?;
    let manifest = write_tables(&args.out, &params, &settings, &tables)?;
    println!(
        "wrote {} tables for `{}` to {} (key {})",
        manifest.tables.len(),
        params.name,
        args.out.display(),
        manifest.key
    );
    Ok(ExitCode::SUCCESS)
}
