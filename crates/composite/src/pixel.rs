//! Per-pixel compositing on the CPU (rayon over rows).

use crate::{Error, Result};
use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_frame::pass::{validate_frame, CompositeSettings, SurfaceMode};
use aresky_frame::{pixel_ndc_x, pixel_ndc_y, CameraFrame, LinearImage, PlanetFrame, Unprojector};
use glam::DVec3;
use rayon::prelude::*;
use std::f64::consts::PI;

/// The renderer's buffers (all `width × height`, row-major, top row first).
#[derive(Debug, Clone, Copy)]
pub struct Inputs<'a> {
    pub color: &'a LinearImage,
    /// Depth in [0, 1] in the camera's convention.
    pub depth: &'a [f32],
    /// World-space normals, for [`SurfaceMode::Albedo`].
    pub normals: Option<&'a [[f32; 3]]>,
    /// For [`SurfaceMode::Albedo`]: the fraction of the sun's disc each
    /// pixel sees past the terrain (its shadows), in [0, 1]; it scales the
    /// direct sun only, never the skylight. None: 1 everywhere.
    pub sun_visibility: Option<&'a [f32]>,
}

/// How far below zero a colour value may lie and still be read as 0: the
/// ringing of a sharpening or Lanczos filter, as a fraction of the image's
/// largest value. Further below is an error (radiance and albedo are ≥ 0).
pub const NEGATIVE_COLOUR_TOLERANCE: f32 = 0.01;

/// Checks the colour's sign: returns how many values are slightly negative
/// (within [`NEGATIVE_COLOUR_TOLERANCE`] of the image's largest value;
/// the composite reads them as 0), or an error naming the first pixel
/// beyond. With `albedo`, values above 1 are errors too.
pub fn check_colour_range(color: &LinearImage, albedo: bool) -> Result<usize> {
    let w = color.width.max(1);
    let peak = color
        .data
        .iter()
        .flatten()
        .fold(0.0f32, |m, v| m.max(v.abs()));
    let floor = -NEGATIVE_COLOUR_TOLERANCE * peak;
    let mut clamped = 0;
    for (i, c) in color.data.iter().enumerate() {
        for &v in c {
            if v < floor || (albedo && v > 1.0) {
                let what = match albedo {
                    true => "an albedo must lie in [0, 1]",
                    false => {
                        "radiance must be ≥ 0 (beyond a filter's ringing, 1 % of the image's peak)"
                    }
                };
                return Err(Error::input(
                    "color",
                    format!("pixel ({}, {}) is {c:?}: {what}", i % w, i / w),
                ));
            }
            clamped += (v < 0.0) as usize;
        }
    }
    Ok(clamped)
}

/// Checks the renderer's buffers, the planet frame and the settings before
/// any work ([`composite`] calls it too): sizes, finite values, depth in
/// [0, 1], colour sign and (albedo) range, surface normals. Returns how
/// many colour values are slightly negative and read as 0
/// ([`check_colour_range`]).
pub fn validate_inputs(
    camera: &CameraFrame,
    planet: &PlanetFrame,
    settings: &CompositeSettings,
    inputs: &Inputs,
) -> Result<usize> {
    let (w, h) = (inputs.color.width, inputs.color.height);
    validate_frame(
        planet,
        settings,
        settings.surface == SurfaceMode::Albedo && inputs.normals.is_none(),
    )?;
    if w == 0 || h == 0 {
        return Err(Error::input("color", "image is empty"));
    }
    if inputs.color.data.len() != w * h {
        return Err(Error::input(
            "color",
            format!(
                "has {} pixels, {w}×{h} needs {}",
                inputs.color.data.len(),
                w * h
            ),
        ));
    }
    if inputs.depth.len() != w * h {
        return Err(Error::input(
            "depth",
            format!(
                "has {} values, the colour image is {w}×{h} ({} pixels)",
                inputs.depth.len(),
                w * h
            ),
        ));
    }
    if inputs.depth.iter().any(|d| !d.is_finite()) {
        return Err(Error::input("depth", "contains non-finite values"));
    }
    if let Some(i) = inputs.depth.iter().position(|d| !(0.0..=1.0).contains(d)) {
        return Err(Error::input(
            "depth",
            format!(
                "pixel ({}, {}): {} is outside a depth buffer's [0, 1]",
                i % w,
                i / w,
                inputs.depth[i]
            ),
        ));
    }
    if let Some(i) = inputs
        .color
        .data
        .iter()
        .position(|c| !c.iter().all(|v| v.is_finite()))
    {
        return Err(Error::input(
            "color",
            format!(
                "pixel ({}, {}) is not finite: {:?}",
                i % w,
                i / w,
                inputs.color.data[i]
            ),
        ));
    }
    let albedo = settings.surface == SurfaceMode::Albedo;
    let clamped = check_colour_range(inputs.color, albedo)?;
    match (settings.surface, inputs.normals) {
        (SurfaceMode::Albedo, Some(n)) if n.len() != w * h => {
            return Err(Error::input(
                "normals",
                format!("has {} values, the colour image is {w}×{h}", n.len()),
            ))
        }
        (SurfaceMode::Albedo, Some(n)) => {
            // Surface pixels are lit by their normal; sky pixels ignore it.
            let bad = (0..w * h).find(|&i| {
                let v = DVec3::from_array(n[i].map(f64::from));
                let usable = v.is_finite() && v.length() > 0.0;
                !camera.depth.is_far(inputs.depth[i]) && !usable
            });
            if let Some(i) = bad {
                return Err(Error::input(
                    "normals",
                    format!(
                        "surface pixel ({}, {}) has normal {:?}: it must be finite and non-zero",
                        i % w,
                        i / w,
                        n[i]
                    ),
                ));
            }
        }
        _ => {}
    }
    if let Some(v) = inputs.sun_visibility {
        if v.len() != w * h {
            return Err(Error::input(
                "sun_visibility",
                format!("has {} values, the colour image is {w}×{h}", v.len()),
            ));
        }
        if let Some(i) = v.iter().position(|v| !(0.0..=1.0).contains(v)) {
            return Err(Error::input(
                "sun_visibility",
                format!(
                    "pixel ({}, {}): {} is not a fraction in [0, 1]",
                    i % w,
                    i / w,
                    v[i]
                ),
            ));
        }
    }
    Ok(clamped)
}

/// Composites the atmosphere over the renderer's image.
pub fn composite(
    model: &AtmosphereModel,
    camera: &CameraFrame,
    planet: &PlanetFrame,
    settings: &CompositeSettings,
    inputs: &Inputs,
) -> Result<LinearImage> {
    validate_inputs(camera, planet, settings, inputs)?;
    let un = Unprojector::new(camera)?;
    let (w, h) = (inputs.color.width, inputs.color.height);
    let cam = planet.point_to_planet_m(un.camera_world);
    let sun = settings.sun_in_planet(planet);
    let p = &model.params;
    let shell = p.shell();
    let (cam_r, cam_up) = (cam.length(), cam.normalize());
    let (cos_sun_radius, disc_scale) = settings.sun_disc(p.sun_angular_radius_rad);
    let disc_radiance = model.solar_radiance() * disc_scale;
    let scale = settings.solar_scale;
    let mut out = LinearImage::new(w, h);
    // The first pixel whose depth gives no finite point (a wrong depth
    // convention does that: reversed-Z read as standard puts the sky at
    // infinity).
    let unprojectable = std::sync::Mutex::new(None::<(usize, usize, f32)>);
    out.data.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
        let ndc_y = pixel_ndc_y(y, h);
        for (x, px) in row.iter_mut().enumerate() {
            let i = y * w + x;
            let ndc_x = pixel_ndc_x(x, w);
            let view = planet
                .direction_to_planet(un.ray_direction(ndc_x, ndc_y))
                .normalize();
            let depth = inputs.depth[i];
            let radiance = if camera.depth.is_far(depth) {
                let mu = view.dot(cam_up);
                let ground = shell.ray_intersects_ground(cam_r, mu);
                let t = shell.distance_to_bottom_boundary(cam_r, mu);
                if ground && t > 0.0 {
                    // Nothing drawn where the planet is: an analytic
                    // ground sphere with the atmosphere's albedo.
                    let g = cam + view * t;
                    let seg = model.sky_radiance_to_point(cam, g, sun);
                    let (e_sun, e_sky) = model.sun_and_sky_irradiance(g, g, sun);
                    (seg.radiance + seg.transmittance * p.ground_albedo / PI * (e_sun + e_sky))
                        * scale
                } else {
                    let sky = model.sky_radiance(cam, view, sun);
                    let disc = disc_scale > 0.0 && view.dot(sun) > cos_sun_radius;
                    sky.radiance * scale
                        + if disc {
                            sky.transmittance * disc_radiance
                        } else {
                            DVec3::ZERO
                        }
                }
            } else {
                let offset = un.offset(ndc_x, ndc_y, depth as f64);
                let point = cam + planet.direction_to_planet(offset) * planet.metres_per_unit;
                if !point.is_finite() {
                    let mut first = unprojectable.lock().expect("no panics hold it");
                    first.get_or_insert((x, y, depth));
                    continue;
                }
                let seg = model.sky_radiance_to_point(cam, point, sun);
                // A filter's slight negatives (validated) read as 0.
                let c = inputs.color.data[i].map(|v| f64::from(v.max(0.0)));
                let colour = DVec3::from_array(c);
                let surface = match settings.surface {
                    SurfaceMode::LitColor => {
                        let r = point.length();
                        colour * model.transmittance_to_sun(r, point.dot(sun) / r)
                    }
                    SurfaceMode::Albedo => {
                        let n = inputs.normals.expect("validated")[i];
                        let normal = planet.direction_to_planet(DVec3::new(
                            n[0] as f64,
                            n[1] as f64,
                            n[2] as f64,
                        ));
                        let normal = normal.try_normalize().unwrap_or(point.normalize());
                        let (e_sun, e_sky) = model.sun_and_sky_irradiance(point, normal, sun);
                        let visible = inputs.sun_visibility.map_or(1.0, |v| v[i] as f64);
                        colour / PI * (e_sun * visible + e_sky) * scale
                    }
                };
                seg.radiance * scale + seg.transmittance * surface
            };
            *px = (radiance * settings.exposure).as_vec3().to_array();
        }
    });
    if let Some((x, y, d)) = unprojectable.into_inner().expect("no panics hold it") {
        return Err(Error::input(
            "depth",
            format!(
                "pixel ({x}, {y}): depth {d} does not unproject to a finite point with this projection (is the depth convention, {:?}, the renderer's?)",
                camera.depth
            ),
        ));
    }
    Ok(out)
}
