//! The composite at every wavelength of a spectral atmosphere, for
//! science outputs (`--spectral`): each three-wavelength group composites
//! over the renderer's image with the surface's colour at the group's
//! wavelengths, and the per-wavelength images are returned side by side.
//!
//! The renderer's colour is three samples of a spectrum at the
//! representative wavelengths (680, 550, 440 nm: a palette gives albedo "R,
//! G, B as the atmosphere's wavelengths"). Its spectrum is rebuilt by
//! linear interpolation in wavelength between them (constant beyond): the
//! albedo itself in albedo mode, and in lit mode the colour divided by the
//! sun it was lit with, times the sun at each wavelength.

use crate::pixel::{composite, Inputs};
use crate::{CameraFrame, LinearImage, PlanetFrame, Result};
use aresky_atmosphere::spectral::SpectralModel;
use aresky_frame::pass::{CompositeSettings, SurfaceMode};

/// Linear interpolation of the samples `v` at `at` (ascending wavelengths,
/// nm) at `nm`, constant beyond the ends.
fn interpolate(at: [f64; 3], v: [f64; 3], nm: f64) -> f64 {
    if nm <= at[0] {
        return v[0];
    }
    if nm >= at[2] {
        return v[2];
    }
    let j = if nm <= at[1] { 1 } else { 2 };
    let t = (nm - at[j - 1]) / (at[j] - at[j - 1]);
    v[j - 1] + (v[j] - v[j - 1]) * t
}

/// Per wavelength (ascending, as `model` lists them), the composited image
/// as one channel, in W m⁻² sr⁻¹ nm⁻¹. `sun_rgb`: the solar irradiance the
/// renderer lit `inputs.color` with, per channel (lit mode).
pub fn composite_spectral(
    model: &SpectralModel,
    sun_rgb: [f64; 3],
    camera: &CameraFrame,
    planet: &PlanetFrame,
    settings: &CompositeSettings,
    inputs: &Inputs,
) -> Result<Vec<Vec<f32>>> {
    let rep = model.atmosphere.representative.wavelengths_nm;
    // Ascending: the channels are longest first.
    let at = [rep.z, rep.y, rep.x];
    let set = &model.atmosphere.wavelengths_nm;
    let mut out = vec![Vec::new(); set.len()];
    for (g, c) in set.groups().iter().enumerate() {
        let params = &model.groups[g].params;
        let colour: Vec<[f32; 3]> = inputs
            .color
            .data
            .iter()
            .map(|p| {
                let mut samples = [p[2] as f64, p[1] as f64, p[0] as f64];
                if settings.surface == SurfaceMode::LitColor {
                    for (s, e) in samples.iter_mut().zip([sun_rgb[2], sun_rgb[1], sun_rgb[0]]) {
                        *s /= e.max(1e-30);
                    }
                }
                std::array::from_fn(|k| {
                    let v = interpolate(at, samples, params.wavelengths_nm[k]);
                    let sun = if settings.surface == SurfaceMode::LitColor {
                        params.solar_irradiance[k] * settings.solar_scale
                    } else {
                        1.0
                    };
                    (v * sun) as f32
                })
            })
            .collect();
        let image = LinearImage {
            width: inputs.color.width,
            height: inputs.color.height,
            data: colour,
        };
        let group = composite(
            &model.groups[g],
            camera,
            planet,
            settings,
            &Inputs {
                color: &image,
                ..*inputs
            },
        )?;
        for (k, &i) in c.iter().enumerate() {
            if out[i].is_empty() {
                out[i] = group.data.iter().map(|p| p[k]).collect();
            }
        }
    }
    Ok(out)
}
