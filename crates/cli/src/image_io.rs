//! Writing and reading images: 8-bit sRGB PNG, linear OpenEXR (R, G, B in
//! W m⁻² sr⁻¹ nm⁻¹, Z = distance in metres or a depth buffer). Images are
//! encoded in memory and written by `aresky_atmosphere::io::output`'s rules
//! (temp + rename for files, write-through for devices and FIFOs).

use anyhow::{bail, Context, Result};
use aresky_atmosphere::io::output::{classify, same_file, same_path, OutputKind};
use aresky_composite::LinearImage;
use std::path::Path;

/// Checks an output path before any work: a regular file or new path must
/// end in one of `extensions` (case-insensitive); a device or FIFO (say
/// `/dev/null`) is written through whatever its name. Returns how it will
/// be written.
pub fn check_output(option: &str, path: &Path, extensions: &[&str]) -> Result<OutputKind> {
    let kind = classify(path).with_context(|| option.to_string())?;
    if kind.is_file() {
        let ext = path.extension().map(|e| e.to_string_lossy().to_lowercase());
        if !ext.as_deref().is_some_and(|e| extensions.contains(&e)) {
            bail!(
                "{option} `{}`: must end in {}",
                path.display(),
                extensions
                    .iter()
                    .map(|e| format!(".{e}"))
                    .collect::<Vec<_>>()
                    .join(" or ")
            );
        }
    }
    Ok(kind)
}

/// Refuses two options that name the same regular file (one would
/// overwrite the other). Devices such as `/dev/null` may be given twice.
pub fn check_distinct(outputs: &[(&str, &Path)]) -> Result<()> {
    for (i, (a, pa)) in outputs.iter().enumerate() {
        for (b, pb) in &outputs[..i] {
            let same = same_path(pa, pb) || same_file(pa, pb);
            if same && classify(pa).is_ok_and(|k| k.is_file()) {
                bail!(
                    "{a} `{}` and {b} `{}` are the same file; give two different paths",
                    pa.display(),
                    pb.display()
                );
            }
        }
    }
    Ok(())
}

/// An 8-bit sRGB PNG in memory.
pub fn encode_png(width: usize, height: usize, rgb8: &[u8]) -> Result<Vec<u8>> {
    use image::ImageEncoder;
    let mut bytes = Vec::new();
    image::codecs::png::PngEncoder::new(&mut bytes)
        .write_image(
            rgb8,
            width as u32,
            height as u32,
            image::ExtendedColorType::Rgb8,
        )
        .context("cannot encode the PNG")?;
    Ok(bytes)
}

/// An OpenEXR file in memory with the given f32 channels.
pub fn encode_exr_channels(
    width: usize,
    height: usize,
    layer_name: &str,
    channels: Vec<(&str, Vec<f32>)>,
) -> Result<Vec<u8>> {
    use exr::prelude::*;
    let channels: Vec<AnyChannel<FlatSamples>> = channels
        .into_iter()
        .map(|(name, v)| AnyChannel::new(name, FlatSamples::F32(v)))
        .collect();
    let layer = Layer::new(
        (width, height),
        LayerAttributes::named(layer_name),
        Encoding::FAST_LOSSLESS,
        AnyChannels::sort(channels.into()),
    );
    let mut cursor = std::io::Cursor::new(Vec::new());
    Image::from_layer(layer)
        .write()
        .to_buffered(&mut cursor)
        .context("cannot encode the EXR")?;
    Ok(cursor.into_inner())
}

/// Linear RGB and, if given, a Z channel, as EXR bytes.
pub fn encode_exr(image: &LinearImage, z: Option<&[f32]>) -> Result<Vec<u8>> {
    encode_exr_as(image, z, ExrColor::default())
}

/// How colour is written to EXR: linear sRGB (R G B) or CIE 1931 XYZ
/// (X Y Z), scaled by `scale` (1: the radiance scale; the luminance of
/// Y = 1 for cd m⁻²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExrColor {
    pub xyz: bool,
    pub scale: f32,
}

impl Default for ExrColor {
    fn default() -> Self {
        ExrColor {
            xyz: false,
            scale: 1.0,
        }
    }
}

/// [`encode_exr`] in the colour space and units `color` says.
pub fn encode_exr_as(image: &LinearImage, z: Option<&[f32]>, color: ExrColor) -> Result<Vec<u8>> {
    encode_exr_with(image, z, color, Vec::new())
}

/// [`encode_exr_as`] with `extra` channels after the colour and distance.
pub fn encode_exr_with(
    image: &LinearImage,
    z: Option<&[f32]>,
    color: ExrColor,
    extra: Vec<(String, Vec<f32>)>,
) -> Result<Vec<u8>> {
    use aresky_atmosphere::physics::color::{apply, LINEAR_SRGB_TO_XYZ};
    let pixel = |p: &[f32; 3]| -> [f32; 3] {
        let v = p.map(|c| f64::from(c) * f64::from(color.scale));
        let v = if color.xyz {
            apply(&LINEAR_SRGB_TO_XYZ, v)
        } else {
            v
        };
        v.map(|c| c as f32)
    };
    let pixels: Vec<[f32; 3]> = image.data.iter().map(pixel).collect();
    let channel = |c: usize| pixels.iter().map(|p| p[c]).collect::<Vec<f32>>();
    let names = if color.xyz {
        ["X", "Y", "Z"]
    } else {
        ["R", "G", "B"]
    };
    let mut channels = vec![
        (names[0], channel(0)),
        (names[1], channel(1)),
        (names[2], channel(2)),
    ];
    if let Some(z) = z {
        // Z is taken by the colour in XYZ.
        channels.push((if color.xyz { "distance" } else { "Z" }, z.to_vec()));
    }
    for (name, values) in &extra {
        channels.push((name.as_str(), values.clone()));
    }
    encode_exr_channels(image.width, image.height, "aresky", channels)
}

/// Largest EXR tile side accepted beyond the image's own size (tiles of real
/// files are 16–512 pixels).
const MAX_TILE_SIDE: usize = 4096;

/// Decoded size accepted whatever the file's size (a 4K RGBA f32 image is
/// 127 MiB).
const MAX_UNCHECKED_DECODE_BYTES: u64 = 256 << 20;

/// The channels of the first layer of an EXR file, by name.
pub struct ExrChannels {
    pub width: usize,
    pub height: usize,
    pub channels: Vec<(String, Vec<f32>)>,
}

/// The most an EXR header may take before its pixels (real headers are
/// a few kB; an attribute may declare up to 2 GiB).
const MAX_EXR_HEADER_BYTES: u64 = 64 << 20;

/// The bytes of decoded pixels that EXR headers declare (None: overflow).
fn declared_pixel_bytes(meta: &exr::meta::MetaData) -> Option<u64> {
    meta.headers.iter().try_fold(0u64, |acc, h| {
        let px = (h.layer_size.width() as u64).checked_mul(h.layer_size.height() as u64)?;
        acc.checked_add(px.checked_mul(4 * h.channels.list.len() as u64)?)
    })
}

/// A reader that keeps what it passes on, up to `limit` bytes.
struct Recorded<R> {
    inner: R,
    seen: Vec<u8>,
    limit: u64,
}

impl<R: std::io::Read> std::io::Read for Recorded<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if self.seen.len() as u64 >= self.limit {
            return Err(std::io::Error::other(format!(
                "no end of the header in its first {} bytes",
                self.limit
            )));
        }
        let n = self.inner.read(buf)?;
        self.seen.extend_from_slice(&buf[..n]);
        Ok(n)
    }
}

/// Reads an EXR file or stream (`/dev/stdin`): the header first, then at
/// most what its declared pixels can take stored (raw, with a line's or a
/// tile's offset and chunk header per 4 bytes at worst), so a device such
/// as `/dev/zero` or an endless stream ends with an error.
fn read_exr_bytes(reader: impl std::io::Read, path: &Path) -> Result<Vec<u8>> {
    let unreadable = || format!("`{}`: not a readable OpenEXR file", path.display());
    let mut recorded = Recorded {
        inner: reader,
        seen: Vec::new(),
        limit: MAX_EXR_HEADER_BYTES,
    };
    let meta =
        exr::meta::MetaData::read_from_buffered(&mut recorded, false).with_context(unreadable)?;
    let need = declared_pixel_bytes(&meta);
    aresky_atmosphere::memory::check(&format!("`{}`", path.display()), need)?;
    let bound = need
        .and_then(|b| b.checked_mul(7))
        .and_then(|b| b.checked_add(1 << 20));
    let rest = bound
        .unwrap_or(0)
        .saturating_sub(recorded.seen.len() as u64);
    let tail = aresky_atmosphere::io::input::read_at_most(recorded.inner, rest, path)?;
    let mut bytes = recorded.seen;
    bytes.extend_from_slice(&tail);
    Ok(bytes)
}

impl ExrChannels {
    /// Reads an EXR file, or a stream such as `/dev/stdin`.
    pub fn read(path: &Path) -> Result<Self> {
        if !path.exists() {
            bail!("`{}`: no such file", path.display());
        }
        let file = std::fs::File::open(path)
            .with_context(|| format!("`{}`: cannot read it", path.display()))?;
        let bytes = read_exr_bytes(std::io::BufReader::new(file), path)?;
        Self::parse(&bytes, path)
    }

    /// Decodes EXR bytes; `path` names them in errors. The header's size is
    /// checked against memory before any pixel is decoded.
    pub fn parse(bytes: &[u8], path: &Path) -> Result<Self> {
        use exr::prelude::*;
        let unreadable = || format!("`{}`: not a readable OpenEXR file", path.display());
        let meta = exr::meta::MetaData::read_from_buffered(std::io::Cursor::new(bytes), false)
            .with_context(unreadable)?;
        // Tiles far larger than the image (a malformed header can ask for
        // 16 M × 318-pixel tiles on an 8 × 6 image, found by fuzzing) make
        // the decoder allocate and clear gigabytes: refuse them.
        for h in &meta.headers {
            if let exr::meta::BlockDescription::Tiles(t) = &h.blocks {
                let (tw, th) = (t.tile_size.width(), t.tile_size.height());
                if tw > h.layer_size.width().max(MAX_TILE_SIDE)
                    || th > h.layer_size.height().max(MAX_TILE_SIDE)
                {
                    bail!(
                        "`{}`: tiles of {tw}×{th} pixels for a {}×{} image",
                        path.display(),
                        h.layer_size.width(),
                        h.layer_size.height()
                    );
                }
            }
        }
        let need = declared_pixel_bytes(&meta);
        aresky_atmosphere::memory::check(&format!("`{}`", path.display()), need)?;
        // A header can claim far more pixels than its file holds (218 M × 6
        // in 460 bytes, found by fuzzing: 9 s to decode). No codec packs
        // more than ~1000:1 (deflate), so beyond 256 MiB the decoded size
        // may be at most 4096× the file's.
        let need = need.unwrap_or(u64::MAX);
        if need > MAX_UNCHECKED_DECODE_BYTES && need / 4096 > bytes.len() as u64 {
            bail!(
                "`{}`: its header claims {} MiB of pixels, implausible for a file of {} bytes",
                path.display(),
                need >> 20,
                bytes.len()
            );
        }
        // The decoder (exr 1.74) has assertions that malformed files reach
        // (found by fuzzing): a panic there is this file's error, not ours.
        let decoded = std::panic::catch_unwind(|| {
            read()
                .no_deep_data()
                .largest_resolution_level()
                .all_channels()
                .first_valid_layer()
                .all_attributes()
                .from_buffered(std::io::Cursor::new(bytes))
        })
        .map_err(|_| anyhow::anyhow!("{}: the EXR decoder failed on it", unreadable()))?;
        let image = decoded.with_context(unreadable)?;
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

    /// The R, G, B channels as an image.
    pub fn rgb(&self, path: &Path) -> Result<LinearImage> {
        let (r, g, b) = (
            self.channel(path, "R")?,
            self.channel(path, "G")?,
            self.channel(path, "B")?,
        );
        Ok(LinearImage {
            width: self.width,
            height: self.height,
            data: r
                .iter()
                .zip(g)
                .zip(b)
                .map(|((r, g), b)| [*r, *g, *b])
                .collect(),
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
