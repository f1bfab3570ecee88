//! The CPU planet renderer: primary rays marched to the terrain
//! ([`crate::intersect`]), exact depth from the hit distance, Lambert
//! shading with the unattenuated sun and shadows cast by the terrain itself
//! ([`crate::shadows`]). It knows nothing of the atmosphere.

use crate::camera::PlacedCamera;
use crate::heightfield::Heightfield;
use crate::intersect::intersect_from;
use crate::shadows::SunShadows;
use crate::terrain::ProceduralTerrain;
use aresky_frame::{pixel_ndc_x, pixel_ndc_y, LinearImage, Unprojector};
use glam::DVec3;
use rayon::prelude::*;
use std::f64::consts::PI;

/// What the renderer writes into its colour image.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shading {
    /// Radiance of the surface lit by the unattenuated sun (Lambert,
    /// terrain shadows), W m⁻² sr⁻¹ nm⁻¹.
    Lit,
    /// Albedo (normals in the normal image, the sun's visibility past the
    /// terrain in `RenderedFrame::sun_visibility`): the atmosphere pass
    /// lights it with sun and sky.
    Albedo,
}

/// The renderer's output for one frame (top row first).
#[derive(Debug, Clone)]
pub struct RenderedFrame {
    pub color: LinearImage,
    /// Reversed-Z depth, 0 where nothing was hit.
    pub depth: Vec<f32>,
    pub normals: Vec<[f32; 3]>,
    /// The fraction of the sun's disc each pixel sees past the terrain's
    /// shadows, [0, 1] (1 for the sky and surfaces facing away from it).
    pub sun_visibility: Vec<f32>,
    /// Distance to the surface, m (∞ for the sky).
    pub distance_m: Vec<f32>,
}

/// The light of a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lighting {
    /// Direction to the sun, planet frame.
    pub sun: DVec3,
    /// Unattenuated solar irradiance, W m⁻² nm⁻¹ per channel.
    pub sun_irradiance: DVec3,
    pub shading: Shading,
}

/// Distance to the first terrain hit of every pixel (∞: sky), row-major.
///
/// Columns are marched bottom to top: for a camera without roll whose image
/// "up" points away from the planet, a pixel's ray passes above the ray of
/// the pixel below it, so it cannot hit the terrain nearer than that one
/// did (it starts at 0.99× that distance), and above a sky pixel there is
/// only sky. Otherwise every ray is marched from the camera.
fn primary_hits(
    hf: &Heightfield,
    camera: &PlacedCamera,
    un: &Unprojector,
    on_line: &(dyn Fn() + Sync),
) -> Vec<f32> {
    let (width, height) = (camera.width, camera.height);
    let image_up = camera.frame.view.inverse().y_axis.truncate().normalize();
    let coherent = camera.roll_deg.abs() < 1e-9 && image_up.dot(camera.up) > 0.5;
    let columns: Vec<Vec<f32>> = (0..width)
        .into_par_iter()
        .map(|x| {
            let ndc_x = pixel_ndc_x(x, width);
            let mut col = vec![f32::INFINITY; height];
            let mut below: Option<f64> = Some(0.0);
            for y in (0..height).rev() {
                let ndc_y = pixel_ndc_y(y, height);
                let dir = un.ray_direction(ndc_x, ndc_y);
                let start = match (coherent, below) {
                    (true, None) => break, // sky above sky
                    (true, Some(t)) => 0.99 * t,
                    (false, _) => 0.0,
                };
                let hit = intersect_from(hf, camera.eye, dir, camera.pixel_angle, start);
                if let Some(t) = hit {
                    col[y] = t as f32;
                }
                below = hit;
            }
            on_line();
            col
        })
        .collect();
    let mut hits = vec![f32::INFINITY; width * height];
    for (x, col) in columns.iter().enumerate() {
        for (y, t) in col.iter().enumerate() {
            hits[y * width + x] = *t;
        }
    }
    hits
}

/// Renders the terrain seen by `camera`; `on_line` is called after each
/// column of the visibility pass and each row of the shading pass
/// (progress: width + height calls).
pub fn render(
    hf: &Heightfield,
    terrain: &ProceduralTerrain,
    camera: &PlacedCamera,
    lighting: &Lighting,
    on_line: &(dyn Fn() + Sync),
) -> RenderedFrame {
    let (width, height) = (camera.width, camera.height);
    let Lighting {
        sun,
        sun_irradiance,
        shading,
    } = *lighting;
    let un = Unprojector::new(&camera.frame).expect("a placed camera is invertible");
    let n = width * height;
    let hits = primary_hits(hf, camera, &un, on_line);
    let shadows = SunShadows::new(hf, sun);
    let mut color = LinearImage::new(width, height);
    let mut depth = vec![0f32; n];
    let mut normals = vec![[0f32; 3]; n];
    let mut visibility = vec![1f32; n];
    let mut distance = vec![f32::INFINITY; n];
    let sun = sun.normalize();
    color
        .data
        .par_chunks_mut(width)
        .zip(depth.par_chunks_mut(width))
        .zip(normals.par_chunks_mut(width))
        .zip(visibility.par_chunks_mut(width))
        .zip(distance.par_chunks_mut(width))
        .enumerate()
        .for_each(|(y, ((((c_row, d_row), n_row), v_row), t_row))| {
            let ndc_y = pixel_ndc_y(y, height);
            for x in 0..width {
                let t = hits[y * width + x] as f64;
                if !t.is_finite() {
                    continue;
                }
                let ndc_x = pixel_ndc_x(x, width);
                let dir = un.ray_direction(ndc_x, ndc_y);
                let p = camera.eye + dir * t;
                let up = p.normalize();
                let spacing = hf.spacing_at(up).max(t * camera.pixel_angle);
                let normal = hf.normal(up, spacing);
                let h = p.length() - hf.radius();
                let slope = {
                    let c = normal.dot(up).clamp(1e-3, 1.0);
                    (1.0 - c * c).sqrt() / c
                };
                let albedo = DVec3::from_array(terrain.albedo(up, h, slope, spacing));
                d_row[x] = camera.depth_of(dir, t);
                t_row[x] = t as f32;
                n_row[x] = normal.as_vec3().to_array();
                let cos = normal.dot(sun).max(0.0);
                let visible = if cos > 0.0 { shadows.lit(hf, up) } else { 1.0 };
                v_row[x] = visible as f32;
                c_row[x] = match shading {
                    Shading::Albedo => albedo.as_vec3().to_array(),
                    Shading::Lit => (albedo * sun_irradiance * (cos * visible / PI))
                        .as_vec3()
                        .to_array(),
                };
            }
            on_line();
        });
    RenderedFrame {
        color,
        depth,
        normals,
        sun_visibility: visibility,
        distance_m: distance,
    }
}
