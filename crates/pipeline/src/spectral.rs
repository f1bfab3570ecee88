//! A frame's atmosphere at every wavelength of a spectral model, over the
//! renderer's buffers (`aresky render --spectral`'s EXR channels).

use crate::{Frame, Result};
use aresky_atmosphere::spectral::SpectralModel;
use aresky_composite::spectral::composite_spectral;
use aresky_scene::{RenderedFrame, Scene};
use glam::DVec3;

/// (wavelength nm, image W m⁻² sr⁻¹ nm⁻¹) for each wavelength of `model`:
/// the CPU composite over `buffers` with `frame`'s camera and sun and the
/// scene's light (`luminance_sun`: the precomputed-luminance sun the
/// terrain was lit with).
pub fn spectral_images(
    model: &SpectralModel,
    luminance_sun: DVec3,
    scene: &Scene,
    frame: &Frame,
    buffers: &RenderedFrame,
) -> Result<Vec<(f64, Vec<f32>)>> {
    let (lighting, settings) =
        crate::scene_light(scene, frame.sun, frame.solar_scale, luminance_sun);
    let images = composite_spectral(
        model,
        lighting.sun_irradiance.to_array(),
        &frame.camera.frame,
        &crate::PLANET,
        &settings,
        &aresky_composite::Inputs {
            color: &buffers.color,
            depth: &buffers.depth,
            normals: Some(&buffers.normals),
            sun_visibility: Some(&buffers.sun_visibility),
        },
    )?;
    Ok(model
        .atmosphere
        .wavelengths_nm
        .iter()
        .copied()
        .zip(images)
        .collect())
}
