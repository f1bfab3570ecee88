//! The CPU planet renderer: rays marched through the heightfield (steps of
//! a fraction of the clearance above the terrain, never less than a
//! fraction of the pixel footprint, then bisection), exact depth from the
//! hit distance, Lambert shading with the unattenuated sun and shadows cast
//! by the terrain itself. It knows nothing of the atmosphere.

use crate::camera::PlacedCamera;
use crate::heightfield::Heightfield;
use crate::terrain::ProceduralTerrain;
use aresky_composite::{LinearImage, Unprojector};
use glam::DVec3;
use rayon::prelude::*;
use std::f64::consts::PI;

/// What the renderer writes into its colour image.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shading {
    /// Radiance of the surface lit by the unattenuated sun (Lambert,
    /// terrain shadows), W m⁻² sr⁻¹ nm⁻¹.
    Lit,
    /// Albedo (normals in the normal image).
    Albedo,
}

/// The renderer's output for one frame (top row first).
#[derive(Debug, Clone)]
pub struct RenderedFrame {
    pub color: LinearImage,
    /// Reversed-Z depth, 0 where nothing was hit.
    pub depth: Vec<f32>,
    pub normals: Vec<[f32; 3]>,
    /// Distance to the surface, m (∞ for the sky).
    pub distance_m: Vec<f32>,
}

/// Fraction of the clearance a step may take (safe for slopes up to ~60°).
const STEP_FRACTION: f64 = 0.6;
/// Steps before a ray is given up as sky.
const MAX_STEPS: usize = 4000;

/// Marches the ray `origin + t·dir` (unit `dir`, planet frame, m) to the
/// first terrain hit; `footprint` is the allowed step floor per metre of
/// distance (radians).
pub fn intersect(hf: &Heightfield, origin: DVec3, dir: DVec3, footprint: f64) -> Option<f64> {
    let radius = hf.radius();
    let r_top = radius + hf.max_height_m + 1.0;
    let mut t = 0.0;
    let r0 = origin.length();
    if r0 > r_top {
        let b = origin.dot(dir);
        let disc = b * b - (r0 * r0 - r_top * r_top);
        if disc < 0.0 || -b - disc.sqrt() < 0.0 {
            return None;
        }
        t = -b - disc.sqrt();
    }
    let clearance = |t: f64| {
        let p = origin + dir * t;
        let r = p.length();
        (r - radius - hf.height(p / r), p, r)
    };
    let (mut c, _, _) = clearance(t);
    if c < 0.0 {
        return Some(t);
    }
    for _ in 0..MAX_STEPS {
        let step = (c * STEP_FRACTION).max(t * footprint).max(0.02);
        let t_prev = t;
        t += step;
        let (c_new, p, r) = clearance(t);
        if c_new < 0.0 {
            // Bisection between the last point above and this one below.
            let (mut lo, mut hi) = (t_prev, t);
            for _ in 0..12 {
                let mid = 0.5 * (lo + hi);
                if clearance(mid).0 < 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return Some(0.5 * (lo + hi));
        }
        if r > r_top && p.dot(dir) > 0.0 {
            return None;
        }
        c = c_new;
    }
    None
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

/// Renders the terrain seen by `camera`; `on_row` is called after each row
/// (progress).
pub fn render(
    hf: &Heightfield,
    terrain: &ProceduralTerrain,
    camera: &PlacedCamera,
    lighting: &Lighting,
    on_row: &(dyn Fn() + Sync),
) -> RenderedFrame {
    let (width, height) = (camera.width, camera.height);
    let Lighting {
        sun,
        sun_irradiance,
        shading,
    } = *lighting;
    let un = Unprojector::new(&camera.frame).expect("a placed camera is invertible");
    let n = width * height;
    let mut color = LinearImage::new(width, height);
    let mut depth = vec![0f32; n];
    let mut normals = vec![[0f32; 3]; n];
    let mut distance = vec![f32::INFINITY; n];
    let sun = sun.normalize();
    color
        .data
        .par_chunks_mut(width)
        .zip(depth.par_chunks_mut(width))
        .zip(normals.par_chunks_mut(width))
        .zip(distance.par_chunks_mut(width))
        .enumerate()
        .for_each(|(y, (((c_row, d_row), n_row), t_row))| {
            let ndc_y = 1.0 - 2.0 * (y as f64 + 0.5) / height as f64;
            for x in 0..width {
                let ndc_x = 2.0 * (x as f64 + 0.5) / width as f64 - 1.0;
                let dir = un.ray_direction(ndc_x, ndc_y);
                let Some(t) = intersect(hf, camera.eye, dir, camera.pixel_angle) else {
                    continue;
                };
                let p = camera.eye + dir * t;
                let up = p.normalize();
                let spacing = hf.spacing_at(up).max(t * camera.pixel_angle);
                let normal = hf.normal(up, spacing);
                let h = p.length() - hf.radius();
                let slope = {
                    let c = normal.dot(up).clamp(1e-3, 1.0);
                    (1.0 - c * c).sqrt() / c
                };
                let albedo = DVec3::from_array(terrain.albedo(up, h, slope));
                d_row[x] = camera.depth_of(dir, t);
                t_row[x] = t as f32;
                n_row[x] = normal.as_vec3().to_array();
                c_row[x] = match shading {
                    Shading::Albedo => albedo.as_vec3().to_array(),
                    Shading::Lit => {
                        let cos = normal.dot(sun);
                        let lit = if cos <= 0.0 || up.dot(sun) < -0.2 {
                            0.0
                        } else {
                            // Shadow ray from just above the surface.
                            let o = p + normal * (0.05 + 1e-3 * spacing);
                            let shadowed = intersect(hf, o, sun, 0.01).is_some();
                            if shadowed {
                                0.0
                            } else {
                                cos
                            }
                        };
                        (albedo * sun_irradiance * (lit / PI)).as_vec3().to_array()
                    }
                };
            }
            on_row();
        });
    RenderedFrame {
        color,
        depth,
        normals,
        distance_m: distance,
    }
}
