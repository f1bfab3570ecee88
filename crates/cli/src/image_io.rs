//! Writing and reading images: 8-bit sRGB PNG, linear OpenEXR (R, G, B in
//! W m⁻² sr⁻¹ nm⁻¹, Z = distance in metres or a depth buffer). Files are
//! written to a temporary name and renamed, so a failure leaves no partial
//! output.

use anyhow::{bail, Context, Result};
use aresky_composite::LinearImage;
use std::path::{Path, PathBuf};

fn temporary_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

/// Runs `write` on a temporary file next to `path`, then renames it.
fn atomic(path: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let tmp = temporary_path(path);
    match write(&tmp) {
        Ok(()) => std::fs::rename(&tmp, path)
            .with_context(|| format!("cannot write `{}`", path.display())),
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(e)
        }
    }
}

pub fn write_png(path: &Path, width: usize, height: usize, rgb8: &[u8]) -> Result<()> {
    atomic(path, |tmp| {
        image::save_buffer_with_format(
            tmp,
            rgb8,
            width as u32,
            height as u32,
            image::ColorType::Rgb8,
            image::ImageFormat::Png,
        )
        .with_context(|| format!("cannot write `{}`", path.display()))
    })
}

/// Writes linear RGB and, if given, a Z channel.
pub fn write_exr(path: &Path, image: &LinearImage, z: Option<&[f32]>) -> Result<()> {
    use exr::prelude::*;
    let channel = |name: &str, c: usize| {
        AnyChannel::new(
            name,
            FlatSamples::F32(image.data.iter().map(|p| p[c]).collect()),
        )
    };
    let mut channels = vec![channel("R", 0), channel("G", 1), channel("B", 2)];
    if let Some(z) = z {
        channels.push(AnyChannel::new("Z", FlatSamples::F32(z.to_vec())));
    }
    let layer = Layer::new(
        (image.width, image.height),
        LayerAttributes::named("aresky"),
        Encoding::FAST_LOSSLESS,
        AnyChannels::sort(channels.into()),
    );
    atomic(path, |tmp| {
        Image::from_layer(layer)
            .write()
            .to_file(tmp)
            .with_context(|| format!("cannot write `{}`", path.display()))
    })
}

/// The channels of the first layer of an EXR file, by name.
pub struct ExrChannels {
    pub width: usize,
    pub height: usize,
    pub channels: Vec<(String, Vec<f32>)>,
}

impl ExrChannels {
    pub fn read(path: &Path) -> Result<Self> {
        use exr::prelude::*;
        if !path.exists() {
            bail!("`{}`: no such file", path.display());
        }
        let image = read()
            .no_deep_data()
            .largest_resolution_level()
            .all_channels()
            .first_valid_layer()
            .all_attributes()
            .from_file(path)
            .with_context(|| format!("`{}`: not a readable OpenEXR file", path.display()))?;
        let layer = image.layer_data;
        let size = layer.size;
        let channels = layer
            .channel_data
            .list
            .iter()
            .map(|c| {
                (
                    c.name.to_string(),
                    c.sample_data.values_as_f32().collect::<Vec<f32>>(),
                )
            })
            .collect();
        Ok(ExrChannels {
            width: size.width(),
            height: size.height(),
            channels,
        })
    }

    /// A channel by name (case-insensitive), with a clear error if absent.
    pub fn channel(&self, path: &Path, name: &str) -> Result<&[f32]> {
        self.channels
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(name))
            .map(|(_, v)| v.as_slice())
            .with_context(|| {
                format!(
                    "`{}` has no `{name}` channel (it has: {})",
                    path.display(),
                    self.channels
                        .iter()
                        .map(|(n, _)| n.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })
    }
}
