//! The files a render reads, which its outputs must spare.

use super::{export::EXPORTED_FILES, frames::numbered, RenderArgs};
use anyhow::Result;
use aresky_atmosphere::io::output::{check_outputs_spare_inputs, OutputKind};
use aresky_scene::Scene;
use std::path::{Path, PathBuf};

/// Refuses a render whose outputs (every frame's, the exported inputs)
/// would overwrite a file it reads: the scene file, its atmosphere file or
/// its maps.
pub(super) fn check_spares_inputs(
    args: &RenderArgs,
    scene: &Scene,
    frame_indices: &[usize],
    frames: usize,
    png_kind: &OutputKind,
    exr_kind: Option<&OutputKind>,
) -> Result<()> {
    let inputs = scene_inputs(scene, &args.scene, "SCENE");
    let mut outputs: Vec<(&'static str, PathBuf)> = Vec::new();
    for &i in frame_indices {
        let name = |p: &Path, k: &OutputKind| match frames {
            1 => p.to_path_buf(),
            _ => numbered(p, i, k),
        };
        outputs.push(("--output", name(&args.output, png_kind)));
        if let (Some(p), Some(k)) = (&args.exr, exr_kind) {
            outputs.push(("--exr", name(p, k)));
        }
    }
    if let Some(dir) = &args.export_inputs {
        outputs.extend(EXPORTED_FILES.map(|f| ("--export-inputs", dir.join(f))));
    }
    Ok(check_outputs_spare_inputs(
        &as_refs(&outputs),
        &as_refs(&inputs),
    )?)
}

/// The files a scene given as `target` reads: the scene file itself (as
/// `option`, when `target` is a file) and its atmosphere file and maps.
pub(crate) fn scene_inputs(
    scene: &Scene,
    target: &str,
    option: &'static str,
) -> Vec<(&'static str, PathBuf)> {
    let mut inputs = scene.input_files(aresky_atmosphere::params::presets::PRESET_NAMES);
    if Path::new(target).exists() {
        inputs.push((option, PathBuf::from(target)));
    }
    inputs
}

pub(crate) fn as_refs<'a>(v: &'a [(&'static str, PathBuf)]) -> Vec<(&'static str, &'a Path)> {
    v.iter().map(|(n, p)| (*n, p.as_path())).collect()
}
