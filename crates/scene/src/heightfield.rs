//! The terrain sampled once per frame into nested square grids centred
//! under the camera (a clipmap: each level 4× coarser and 4× wider), plus a
//! global latitude–longitude grid, so the renderer reads heights by
//! bilinear interpolation instead of evaluating the fractal per ray step.
//! Level spacings start at the detail the camera can resolve: 0.5 m for a
//! camera on the ground, coarser from orbit.

use crate::terrain::ProceduralTerrain;
use glam::DVec3;
use rayon::prelude::*;

/// Samples per side of a level.
const N: usize = 385;
/// Global grid size (longitude × latitude) for cameras that see the whole
/// planet, and for cameras near the ground, whose horizon lies well inside
/// the levels (the global grid then only feeds shadows and far fallbacks).
const GLOBAL_W: usize = 2048;
const GLOBAL_W_NEAR_GROUND: usize = 512;
/// Finest spacing below which the camera counts as near the ground, m
/// (cameras up to ~200 m above the terrain).
const NEAR_GROUND_SPACING_M: f64 = 50.0;
/// Levels are blended over the outer part of their extent, as a fraction.
const BLEND_START: f64 = 0.7;
const BLEND_END: f64 = 0.9;

struct Level {
    spacing_m: f64,
    half_extent_m: f64,
    /// 1 / spacing_m and the blend's bounds, BLEND_START × and BLEND_END ×
    /// half_extent_m: the per-lookup work is multiplies and compares.
    per_spacing: f64,
    blend_start_m: f64,
    blend_end_m: f64,
    data: Vec<f32>,
}

/// Heights of a terrain around a centre direction.
pub struct Heightfield {
    radius_m: f64,
    up: DVec3,
    east: DVec3,
    north: DVec3,
    levels: Vec<Level>,
    global: Vec<f32>,
    global_w: usize,
    /// Bounds of the heights this field returns, m.
    pub min_height_m: f64,
    pub max_height_m: f64,
}

/// An orthonormal (east, north) basis at a unit direction.
pub fn tangent_basis(up: DVec3) -> (DVec3, DVec3) {
    let east = DVec3::Z.cross(up).try_normalize().unwrap_or(DVec3::X);
    (east, up.cross(east))
}

impl Heightfield {
    /// Samples `terrain` around `center` (unit direction) with the finest
    /// spacing `finest_spacing_m`, levels out to about `reach_m`.
    pub fn new(
        terrain: &ProceduralTerrain,
        center: DVec3,
        finest_spacing_m: f64,
        reach_m: f64,
    ) -> Self {
        let up = center.normalize();
        let (east, north) = tangent_basis(up);
        let radius_m = terrain.radius_m;
        let mut levels = Vec::new();
        let mut spacing = finest_spacing_m.max(terrain.finest_m);
        // The gnomonic projection stays usable to ~60° from the centre.
        let max_half = radius_m * 1.5;
        loop {
            let half = spacing * (N - 1) as f64 / 2.0;
            if half > max_half {
                break;
            }
            let mut data = vec![0f32; N * N];
            data.par_chunks_mut(N).enumerate().for_each(|(j, row)| {
                let y = (j as f64 - (N - 1) as f64 / 2.0) * spacing;
                for (i, v) in row.iter_mut().enumerate() {
                    let x = (i as f64 - (N - 1) as f64 / 2.0) * spacing;
                    let d = (up + east * (x / radius_m) + north * (y / radius_m)).normalize();
                    *v = terrain.height(d, spacing) as f32;
                }
            });
            levels.push(Level {
                spacing_m: spacing,
                half_extent_m: half,
                per_spacing: 1.0 / spacing,
                blend_start_m: BLEND_START * half,
                blend_end_m: BLEND_END * half,
                data,
            });
            if half > reach_m {
                break;
            }
            spacing *= 4.0;
        }
        let global_w = if finest_spacing_m < NEAR_GROUND_SPACING_M {
            GLOBAL_W_NEAR_GROUND
        } else {
            GLOBAL_W
        };
        let global_h = global_w / 2;
        let global_lod = 2.0 * std::f64::consts::PI * radius_m / global_w as f64;
        let mut global = vec![0f32; global_w * global_h];
        global
            .par_chunks_mut(global_w)
            .enumerate()
            .for_each(|(j, row)| {
                let lat = 90.0 - 180.0 * j as f64 / (global_h - 1) as f64;
                for (i, v) in row.iter_mut().enumerate() {
                    let lon = 360.0 * i as f64 / global_w as f64;
                    *v = terrain.height(crate::terrain::direction(lat, lon), global_lod) as f32;
                }
            });
        // Bilinear interpolation and blending never leave the range of the
        // samples, so their extremes bound every height this field returns.
        let (mut min_height_m, mut max_height_m) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in levels
            .iter()
            .flat_map(|l| l.data.iter())
            .chain(global.iter())
        {
            min_height_m = min_height_m.min(*v as f64);
            max_height_m = max_height_m.max(*v as f64);
        }
        Heightfield {
            radius_m,
            up,
            east,
            north,
            levels,
            global,
            global_w,
            min_height_m,
            max_height_m,
        }
    }

    fn sample_level(&self, level: &Level, x: f64, y: f64) -> f64 {
        let fx = x * level.per_spacing + (N - 1) as f64 / 2.0;
        let fy = y * level.per_spacing + (N - 1) as f64 / 2.0;
        let (i, j) = (
            (fx.floor() as isize).clamp(0, N as isize - 2) as usize,
            (fy.floor() as isize).clamp(0, N as isize - 2) as usize,
        );
        let (u, v) = (
            (fx - i as f64).clamp(0.0, 1.0),
            (fy - j as f64).clamp(0.0, 1.0),
        );
        let d = &level.data;
        let at = |a: usize, b: usize| d[b * N + a] as f64;
        let h0 = at(i, j) + (at(i + 1, j) - at(i, j)) * u;
        let h1 = at(i, j + 1) + (at(i + 1, j + 1) - at(i, j + 1)) * u;
        h0 + (h1 - h0) * v
    }

    fn sample_global(&self, dir: DVec3) -> f64 {
        let lat = dir.z.clamp(-1.0, 1.0).asin().to_degrees();
        let lon = dir.y.atan2(dir.x).to_degrees().rem_euclid(360.0);
        let (w, h) = (self.global_w, self.global_w / 2);
        let fx = lon / 360.0 * w as f64;
        let fy = (90.0 - lat) / 180.0 * (h - 1) as f64;
        let i = fx.floor() as usize % w;
        let j = (fy.floor() as usize).min(h - 2);
        let (u, v) = (fx - fx.floor(), fy - j as f64);
        let g = &self.global;
        let at = |a: usize, b: usize| g[b * w + a % w] as f64;
        let h0 = at(i, j) + (at(i + 1, j) - at(i, j)) * u;
        let h1 = at(i, j + 1) + (at(i + 1, j + 1) - at(i, j + 1)) * u;
        h0 + (h1 - h0) * v
    }

    /// Height above the datum (m) at unit direction `dir`, from the finest
    /// level that holds it (blended into the next one near its edge).
    pub fn height(&self, dir: DVec3) -> f64 {
        self.blend_levels(
            dir,
            |k, x, y| self.sample_level(&self.levels[k], x, y),
            |d| self.sample_global(d),
        )
    }

    /// Number of clipmap levels and the half extent (m) of level `k`.
    pub fn level_count(&self) -> usize {
        self.levels.len()
    }

    pub fn level_half_extent_m(&self, k: usize) -> f64 {
        self.levels[k].half_extent_m
    }

    /// Unit direction of the tangent-plane point (x, y) (m) of the levels.
    pub fn level_direction(&self, x: f64, y: f64) -> DVec3 {
        (self.up + self.east * (x / self.radius_m) + self.north * (y / self.radius_m)).normalize()
    }

    /// A quantity stored per level (same extents as the heights) read at
    /// `dir`: from the finest level holding it, blended into the next near
    /// its edge; `level(k, x, y)` reads level k at tangent-plane (x, y),
    /// `global(dir)` the global grid.
    pub fn blend_levels(
        &self,
        dir: DVec3,
        level: impl Fn(usize, f64, f64) -> f64,
        global: impl Fn(DVec3) -> f64,
    ) -> f64 {
        let c = dir.dot(self.up);
        if c > 0.3 {
            let to_plane = self.radius_m / c;
            let x = dir.dot(self.east) * to_plane;
            let y = dir.dot(self.north) * to_plane;
            let m = x.abs().max(y.abs());
            for (k, l) in self.levels.iter().enumerate() {
                if m >= l.blend_end_m {
                    continue;
                }
                let h = level(k, x, y);
                if m <= l.blend_start_m {
                    return h;
                }
                let w = (m - l.blend_start_m) / (l.blend_end_m - l.blend_start_m);
                let next = if k + 1 < self.levels.len() {
                    level(k + 1, x, y)
                } else {
                    global(dir)
                };
                return h + (next - h) * w;
            }
        }
        global(dir)
    }

    /// Spacing (m) of the grid that holds `dir` (the detail available there).
    pub fn spacing_at(&self, dir: DVec3) -> f64 {
        let c = dir.dot(self.up);
        if c > 0.3 {
            let to_plane = self.radius_m / c;
            let x = dir.dot(self.east) * to_plane;
            let y = dir.dot(self.north) * to_plane;
            let m = x.abs().max(y.abs());
            if let Some(l) = self.levels.iter().find(|l| m < l.blend_end_m) {
                return l.spacing_m;
            }
        }
        2.0 * std::f64::consts::PI * self.radius_m / self.global_w as f64
    }

    /// The datum radius, m.
    pub fn radius(&self) -> f64 {
        self.radius_m
    }

    /// Surface point (planet frame, m) at unit direction `dir`.
    pub fn surface_point(&self, dir: DVec3) -> DVec3 {
        dir * (self.radius_m + self.height(dir))
    }

    /// Unit normal at `dir` from the surface points `spacing` metres apart.
    pub fn normal(&self, dir: DVec3, spacing_m: f64) -> DVec3 {
        let (e, n) = tangent_basis(dir);
        let s = spacing_m / self.radius_m;
        let p = |a: f64, b: f64| self.surface_point((dir + e * a + n * b).normalize());
        let dx = p(s, 0.0) - p(-s, 0.0);
        let dy = p(0.0, s) - p(0.0, -s);
        dx.cross(dy).try_normalize().unwrap_or(dir)
    }
}
