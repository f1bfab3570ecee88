//! Terrain shadows for one sun direction, computed on grids over the
//! clipmap's levels (129² per level, 512 × 256 globally) instead of once per
//! pixel: the sun's rays are parallel, so a point's visibility of the sun
//! is a smooth function of position except at shadow edges, which the grid
//! resolves to a quarter of the level's extent / 128 (2 m next to a ground
//! camera, kilometres far away). Read with bilinear interpolation: a lit
//! fraction in [0, 1] with slightly soft edges.

use crate::heightfield::Heightfield;
use crate::intersect::intersect;
use glam::DVec3;
use rayon::prelude::*;

const N: usize = 129;
const GLOBAL_W: usize = 512;
const GLOBAL_H: usize = 256;
/// Step floor of shadow rays per metre travelled (3 % position error at
/// the occluder is invisible in a shadow's outline).
const SHADOW_FOOTPRINT: f64 = 0.03;

pub struct SunShadows {
    levels: Vec<Vec<f32>>,
    global: Vec<f32>,
}

/// 1 if the sun is visible from the surface at `dir`, else 0.
fn lit_at(hf: &Heightfield, dir: DVec3, sun: DVec3, spacing_m: f64) -> f32 {
    if dir.dot(sun) < -0.3 {
        return 0.0; // the planet itself is in the way
    }
    let normal = hf.normal(dir, spacing_m);
    let origin = hf.surface_point(dir) + normal * (0.05 + 0.01 * spacing_m) + dir * 0.05;
    if intersect(hf, origin, sun, SHADOW_FOOTPRINT).is_some() {
        0.0
    } else {
        1.0
    }
}

impl SunShadows {
    pub fn new(hf: &Heightfield, sun: DVec3) -> Self {
        let sun = sun.normalize();
        let levels = (0..hf.level_count())
            .map(|k| {
                let half = hf.level_half_extent_m(k);
                let spacing = 2.0 * half / (N - 1) as f64;
                let mut lit = vec![0f32; N * N];
                lit.par_chunks_mut(N).enumerate().for_each(|(j, row)| {
                    let y = -half + j as f64 * spacing;
                    for (i, v) in row.iter_mut().enumerate() {
                        let x = -half + i as f64 * spacing;
                        *v = lit_at(hf, hf.level_direction(x, y), sun, spacing);
                    }
                });
                lit
            })
            .collect();
        let spacing = 2.0 * std::f64::consts::PI * hf.radius() / GLOBAL_W as f64;
        let mut global = vec![0f32; GLOBAL_W * GLOBAL_H];
        global
            .par_chunks_mut(GLOBAL_W)
            .enumerate()
            .for_each(|(j, row)| {
                let lat = 90.0 - 180.0 * j as f64 / (GLOBAL_H - 1) as f64;
                for (i, v) in row.iter_mut().enumerate() {
                    let lon = 360.0 * i as f64 / GLOBAL_W as f64;
                    *v = lit_at(hf, crate::terrain::direction(lat, lon), sun, spacing);
                }
            });
        SunShadows { levels, global }
    }

    /// Lit fraction in [0, 1] at unit direction `dir` on `hf`.
    pub fn lit(&self, hf: &Heightfield, dir: DVec3) -> f64 {
        hf.blend_levels(
            dir,
            |k, x, y| {
                let half = hf.level_half_extent_m(k);
                let f = (N - 1) as f64 / (2.0 * half);
                bilinear(&self.levels[k], N, N, (x + half) * f, (y + half) * f, false)
            },
            |d| {
                let lat = d.z.clamp(-1.0, 1.0).asin().to_degrees();
                let lon = d.y.atan2(d.x).to_degrees().rem_euclid(360.0);
                bilinear(
                    &self.global,
                    GLOBAL_W,
                    GLOBAL_H,
                    lon / 360.0 * GLOBAL_W as f64,
                    (90.0 - lat) / 180.0 * (GLOBAL_H - 1) as f64,
                    true,
                )
            },
        )
    }
}

/// Bilinear interpolation of a `w × h` grid at fractional indices; `wrap`
/// makes x periodic.
fn bilinear(g: &[f32], w: usize, h: usize, fx: f64, fy: f64, wrap: bool) -> f64 {
    let (fx, fy) = if wrap {
        (fx.rem_euclid(w as f64), fy.clamp(0.0, (h - 1) as f64))
    } else {
        (fx.clamp(0.0, (w - 1) as f64), fy.clamp(0.0, (h - 1) as f64))
    };
    let i = (fx.floor() as usize).min(if wrap { w - 1 } else { w - 2 });
    let j = (fy.floor() as usize).min(h - 2);
    let (u, v) = (fx - i as f64, fy - j as f64);
    let i1 = if wrap { (i + 1) % w } else { i + 1 };
    let at = |a: usize, b: usize| g[b * w + a] as f64;
    let h0 = at(i, j) + (at(i1, j) - at(i, j)) * u;
    let h1 = at(i, j + 1) + (at(i1, j + 1) - at(i, j + 1)) * u;
    h0 + (h1 - h0) * v
}
