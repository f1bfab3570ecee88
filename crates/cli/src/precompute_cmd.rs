//! `aresky precompute`: tables of an atmosphere into a folder.

use crate::options::AtmosphereArgs;
use anyhow::{Context, Result};
use aresky_atmosphere::io::output::{check_outputs_spare_inputs, OutputSet};
use aresky_atmosphere::io::table_files::{stage_tables, Manifest, TABLE_FOLDER_FILES};
use aresky_atmosphere::spectral::luminance::luminance_model;
use clap::Args;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Args, Debug)]
pub struct PrecomputeArgs {
    #[command(flatten)]
    pub atmosphere: AtmosphereArgs,
    /// Output folder (created if missing): manifest.json and one .npy per
    /// table. A spectral atmosphere (`--wavelengths N`; earth and the Mars
    /// presets by default) writes its folded precomputed-luminance tables
    /// (linear sRGB, as `render` uses them); `--wavelengths rgb` the
    /// atmosphere's own three wavelengths.
    #[arg(long)]
    pub out: PathBuf,
    /// With a spectral atmosphere, also write each wavelength group's own
    /// tables (three wavelengths each, W m⁻² nm⁻¹) to OUT/group-00, …,
    /// each folder with its manifest.
    #[arg(long)]
    pub groups: bool,
}

/// The folder of wavelength group `g` under `out`.
fn group_dir(out: &Path, g: usize) -> PathBuf {
    out.join(format!("group-{g:02}"))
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

/// Refuses table files that would overwrite the atmosphere file read.
fn check_spares_input(args: &PrecomputeArgs, groups: usize) -> Result<()> {
    let mut dirs = vec![args.out.clone()];
    dirs.extend((0..groups).map(|g| group_dir(&args.out, g)));
    let files: Vec<PathBuf> = dirs
        .iter()
        .flat_map(|d| TABLE_FOLDER_FILES.map(|f| d.join(f)))
        .collect();
    let outputs: Vec<(&str, &Path)> = files.iter().map(|p| ("--out", p.as_path())).collect();
    let inputs: Vec<_> = args.atmosphere.input_file().into_iter().collect();
    Ok(check_outputs_spare_inputs(&outputs, &inputs)?)
}

pub fn run(args: PrecomputeArgs) -> Result<ExitCode> {
    let base = args.atmosphere.params()?;
    let recipe = args.atmosphere.recipe()?;
    let settings = recipe.settings;
    let spectral = args.atmosphere.wavelengths_for(&base);
    if args.groups && spectral.is_none() {
        anyhow::bail!("--groups: needs a spectral atmosphere (--wavelengths N)");
    }
    let group_count = match (args.groups, spectral) {
        (true, Some(n)) => aresky_atmosphere::spectral::WavelengthSet::visible(n)?.group_count(),
        _ => 0,
    };
    check_spares_input(&args, group_count)?;
    check_writable(&args.out)?;
    // Every folder's files are staged and put in place together.
    let mut outputs = OutputSet::default();
    let built = args.atmosphere.build_from(base)?;
    let (manifest, name): (Manifest, String) = match built.spectral {
        None => {
            let (params, tables) = (&built.model.params, &built.model.tables);
            let m = stage_tables(&mut outputs, &args.out, params, &settings, tables, None)?;
            (m, params.name.clone())
        }
        Some(model) => {
            let n = model.atmosphere.wavelengths_nm.len();
            let luminance = luminance_model(&model);
            let channels = format!(
                "linear sRGB: the precomputed luminance of {n} wavelengths ({:.0}–{:.0} nm), folded through the CIE 1931 observer (Bruneton 2017)",
                model.atmosphere.wavelengths_nm[0],
                model.atmosphere.wavelengths_nm[n - 1]
            );
            let m = stage_tables(
                &mut outputs,
                &args.out,
                &luminance.params,
                &settings,
                &luminance.tables,
                Some(channels),
            )?;
            if args.groups {
                for (g, group) in model.groups.iter().enumerate() {
                    stage_tables(
                        &mut outputs,
                        &group_dir(&args.out, g),
                        &group.params,
                        &settings,
                        &group.tables,
                        None,
                    )
                    .with_context(|| format!("--groups: group {g}"))?;
                }
            }
            (m, luminance.params.name)
        }
    };
    outputs.commit()?;
    println!(
        "wrote {} tables for `{}` to {}{} (key {})",
        manifest.tables.len(),
        name,
        args.out.display(),
        match group_count {
            0 => String::new(),
            n => format!(" and {n} wavelength groups to its group-NN folders"),
        },
        manifest.key
    );
    Ok(ExitCode::SUCCESS)
}
