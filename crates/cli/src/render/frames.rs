//! Which frames a render makes and what they are called: a sequence's
//! frame count, a shard's share of it, each frame's file name, and the
//! frame size the buffers can hold.

use anyhow::{bail, Context, Result};
use aresky_atmosphere::io::output::OutputKind;
use aresky_scene::Scene;
use std::path::{Path, PathBuf};

/// The frame count of `--frames` for `scene` (1 without it): more than
/// one needs the scene's `[sequence]`.
pub(super) fn count(asked: Option<usize>, scene: &Scene) -> Result<usize> {
    Ok(match (asked, &scene.sequence) {
        (Some(0), _) => bail!("--frames 0: must be at least 1"),
        (Some(n), _) if n > 100_000 => bail!("--frames {n}: at most 100000"),
        (Some(n), Some(_)) => n,
        (Some(n), None) if n > 1 => bail!(
            "--frames {n}: scene `{}` has no [sequence] table saying what moves",
            scene.name
        ),
        (Some(n), None) => n,
        (None, _) => 1,
    })
}

/// Frames i of `frames` with i mod N = K, for shard (K, N).
pub(super) fn of_shard(frames: usize, (k, n): (usize, usize)) -> Vec<usize> {
    (0..frames).filter(|i| i % n == k).collect()
}

/// `--shard K/N`.
pub(super) fn parse_shard(s: &str) -> Result<(usize, usize)> {
    let err = || format!("--shard `{s}`: expected K/N with 0 ≤ K < N");
    let (k, n) = s.split_once('/').with_context(err)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().with_context(err)?,
        n.trim().parse().with_context(err)?,
    );
    if n == 0 || k >= n {
        bail!(err());
    }
    Ok((k, n))
}

/// Bytes of the per-pixel buffers of one frame (colour, depth, normals,
/// distance, composite, PNG and EXR copies).
const BYTES_PER_PIXEL: u64 = 12 + 4 + 12 + 4 + 12 + 3 + 16;

pub(super) fn check_size(w: usize, h: usize) -> Result<()> {
    let max = aresky_scene::scene::MAX_SIDE;
    for (name, v) in [("width", w), ("height", h)] {
        if v == 0 || v > max {
            bail!("--{name} {v}: must be in [1, {max}]");
        }
    }
    let need = (w as u64 * h as u64).checked_mul(BYTES_PER_PIXEL);
    Ok(aresky_atmosphere::memory::check(
        &format!("{w}×{h}: the frame's buffers"),
        need,
    )?)
}

/// Frame `i`'s file name, `OUT-0000.png`, …; a device or FIFO gets every
/// frame.
pub(super) fn numbered(path: &Path, i: usize, kind: &OutputKind) -> PathBuf {
    if !kind.is_file() {
        return path.to_path_buf();
    }
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = path.extension().map(|e| e.to_string_lossy().into_owned());
    let name = match ext {
        Some(e) => format!("{stem}-{i:04}.{e}"),
        None => format!("{stem}-{i:04}"),
    };
    path.with_file_name(name)
}
