//! The terrain as the GPU draws it: nested square levels of samples
//! (height, albedo, normal, lit fraction) on a gnomonic plane tangent to the
//! planet, each level 4× coarser and 4× wider than the one inside it, plus
//! a latitude–longitude grid for the rest of the planet.
//!
//! Each level is a 257 × 257 window of its lattice centred under the camera,
//! stored toroidally (lattice point g lives in slot g mod 257), so when the
//! camera moves only the rows and columns that enter the window are
//! computed and uploaded: that is the clipmap of Losasso & Hoppe (2004).
//! Levels finer than the camera can resolve (spacing above a quarter of its
//! clearance) are not kept.
//!
//! This module is the CPU side: where the levels should be ([`Clipmap::plan`]),
//! the samples that a move brings in ([`compute`], on a worker thread in
//! `aresky view`), and the copy of the GPU's textures they are written
//! into ([`Clipmap::apply`]); `gpu` draws them.

pub mod blocks;
pub mod gpu;

use crate::heightfield::{tangent_basis, Heightfield};
use crate::shadows::SunShadows;
use crate::terrain::ProceduralTerrain;
use glam::DVec3;
use rayon::prelude::*;
use std::f64::consts::PI;

/// Samples per side of a level (2 × [`HALF`] + 1).
pub const SIZE: usize = 257;
/// Cells from a level's centre to its edge.
pub const HALF: i64 = 128;
/// Spacing of the finest level, m.
pub const FINEST_SPACING_M: f64 = 0.25;
/// Spacing ratio between consecutive levels.
pub const RATIO: i64 = 4;
/// At most this many levels (the coarsest stays inside the gnomonic
/// plane's usable part, ~56° from its centre).
pub const MAX_LEVELS: usize = 10;
/// Global grid, longitude × latitude samples.
pub const GLOBAL_W: usize = 512;
pub const GLOBAL_H: usize = 256;
/// The plane is re-centred when the camera's nadir is this far from its
/// centre (fraction of the radius): the cells stretch by 1/cos² there.
const RECENTRE_FRACTION: f64 = 0.25;

/// A sample: `[height (m), albedo r, g, b]` and `[normal x, y, z (planet
/// frame, unit), lit fraction]`.
pub type Texel = ([f32; 4], [f32; 4]);

/// The gnomonic plane the levels lie on: tangent to the sphere of radius
/// `radius_m` at `up`, with axes `east`, `north` (planet frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneFrame {
    pub radius_m: f64,
    pub up: DVec3,
    pub east: DVec3,
    pub north: DVec3,
}

impl PlaneFrame {
    pub fn new(radius_m: f64, up: DVec3) -> Self {
        let up = up.normalize();
        let (east, north) = tangent_basis(up);
        PlaneFrame {
            radius_m,
            up,
            east,
            north,
        }
    }

    /// Unit direction through the plane point (x, y), m (the gnomonic
    /// projection: the ray from the centre of the planet).
    pub fn direction(&self, x: f64, y: f64) -> DVec3 {
        (self.up * self.radius_m + self.east * x + self.north * y).normalize()
    }

    /// Plane point (m) of unit direction `dir`, where it is within 72° of
    /// the centre.
    pub fn plane_point(&self, dir: DVec3) -> Option<(f64, f64)> {
        let c = dir.dot(self.up);
        (c > 0.3).then(|| {
            (
                dir.dot(self.east) / c * self.radius_m,
                dir.dot(self.north) / c * self.radius_m,
            )
        })
    }
}

/// Spacing of level `k`, m.
pub fn spacing_m(k: usize) -> f64 {
    FINEST_SPACING_M * (RATIO as f64).powi(k as i32)
}

/// How many levels a planet of `radius_m` has.
pub fn level_count(radius_m: f64) -> usize {
    (0..MAX_LEVELS)
        .take_while(|&k| HALF as f64 * spacing_m(k) <= 0.65 * radius_m)
        .count()
        .max(1)
}

/// The finest level worth keeping for a camera `clearance_m` above the
/// ground: spacing at most a quarter of the clearance (finer is invisible),
/// as `render`'s heightfield.
pub fn finest_level(clearance_m: f64, levels: usize) -> usize {
    let wanted = (clearance_m.abs() * 0.25).max(FINEST_SPACING_M);
    (0..levels)
        .rev()
        .find(|&k| spacing_m(k) <= wanted)
        .unwrap_or(0)
}

/// Slot of lattice coordinate `g` in a toroidal level.
pub fn slot(g: i64) -> usize {
    g.rem_euclid(SIZE as i64) as usize
}

/// Where the levels should be: the plane, and per level its centre
/// (lattice coordinates) or `None` when the level is not kept.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    pub frame: PlaneFrame,
    pub centres: Vec<Option<[i64; 2]>>,
}

impl Layout {
    /// The layout for a camera whose nadir is `nadir` (unit direction),
    /// `clearance_m` above the ground, on `frame`.
    pub fn around(frame: PlaneFrame, nadir: DVec3, clearance_m: f64) -> Option<Self> {
        let (x, y) = frame.plane_point(nadir)?;
        let levels = level_count(frame.radius_m);
        let finest = finest_level(clearance_m, levels);
        let centres = (0..levels)
            .map(|k| {
                (k >= finest).then(|| {
                    // Snapped to the next level's lattice, so a level's edges
                    // lie on the coarser level's grid lines.
                    let s = spacing_m(k) * RATIO as f64;
                    [x, y].map(|v| (v / s).round() as i64 * RATIO)
                })
            })
            .collect();
        Some(Layout { frame, centres })
    }
}

/// A rectangle of lattice points of one level, inclusive bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rect {
    pub x: [i64; 2],
    pub y: [i64; 2],
}

impl Rect {
    fn window(c: [i64; 2]) -> Self {
        Rect {
            x: [c[0] - HALF, c[0] + HALF],
            y: [c[1] - HALF, c[1] + HALF],
        }
    }

    pub fn width(&self) -> usize {
        (self.x[1] - self.x[0] + 1) as usize
    }

    pub fn height(&self) -> usize {
        (self.y[1] - self.y[0] + 1) as usize
    }
}

/// The parts of the window around `new` not in the one around `old`
/// (everything without an old window): at most a band of columns and a band
/// of rows.
pub fn entering(old: Option<[i64; 2]>, new: [i64; 2]) -> Vec<Rect> {
    let w = Rect::window(new);
    let Some(old) = old else { return vec![w] };
    let o = Rect::window(old);
    let overlap = |a: [i64; 2], b: [i64; 2]| [a[0].max(b[0]), a[1].min(b[1])];
    let (ox, oy) = (overlap(w.x, o.x), overlap(w.y, o.y));
    if ox[0] > ox[1] || oy[0] > oy[1] {
        return vec![w];
    }
    let mut out = Vec::new();
    // Columns of the new window outside the old one, full height.
    for cols in [[w.x[0], ox[0] - 1], [ox[1] + 1, w.x[1]]] {
        if cols[0] <= cols[1] {
            out.push(Rect { x: cols, y: w.y });
        }
    }
    // Rows outside the old one, over the shared columns.
    for rows in [[w.y[0], oy[0] - 1], [oy[1] + 1, w.y[1]]] {
        if rows[0] <= rows[1] {
            out.push(Rect { x: ox, y: rows });
        }
    }
    out
}

/// What the samples are taken from: the terrain itself (heights, albedo)
/// and `render`'s terrain shadows on its heightfield.
#[derive(Clone, Copy)]
pub struct Sources<'a> {
    pub terrain: &'a ProceduralTerrain,
    /// None: no shadows, lit fraction 1.
    pub shadows: Option<(&'a Heightfield, &'a SunShadows)>,
}

impl Sources<'_> {
    fn lit(&self, dir: DVec3) -> f32 {
        self.shadows.map_or(1.0, |(hf, s)| s.lit(hf, dir) as f32)
    }

    /// The sample at unit direction `dir` of a surface `height_m` high
    /// with unit `normal`, on a lattice `spacing_m` apart: the palette's
    /// albedo at that slope and detail, as `render` shades, and the lit
    /// fraction.
    fn texel(&self, dir: DVec3, height_m: f64, normal: DVec3, spacing_m: f64) -> Texel {
        let c = normal.dot(dir).clamp(1e-3, 1.0);
        let albedo = self
            .terrain
            .albedo(dir, height_m, (1.0 - c * c).sqrt() / c, spacing_m)
            .map(|a| a as f32);
        (
            [height_m as f32, albedo[0], albedo[1], albedo[2]],
            [
                normal.x as f32,
                normal.y as f32,
                normal.z as f32,
                self.lit(dir),
            ],
        )
    }
}

/// The samples of `rect` of level `k` on `frame`, row-major. Heights are
/// the terrain's with detail down to the level's spacing; normals come from
/// the surface points one lattice step away (as
/// [`Heightfield::normal`]); albedo from the terrain's palette at that
/// slope, as `render` shades.
pub fn compute(frame: &PlaneFrame, k: usize, rect: Rect, src: Sources) -> Vec<Texel> {
    let s = spacing_m(k);
    let (w, h) = (rect.width(), rect.height());
    // Heights with a one-sample border for the normals.
    let (bw, bh) = (w + 2, h + 2);
    let point = |i: usize, j: usize| {
        let (gx, gy) = (rect.x[0] + i as i64 - 1, rect.y[0] + j as i64 - 1);
        frame.direction(gx as f64 * s, gy as f64 * s)
    };
    let heights: Vec<f64> = (0..bw * bh)
        .into_par_iter()
        .map(|n| src.terrain.height(point(n % bw, n / bw), s))
        .collect();
    let r = frame.radius_m;
    let surface = |i: usize, j: usize| point(i, j) * (r + heights[j * bw + i]);
    (0..w * h)
        .into_par_iter()
        .map(|n| {
            let (i, j) = (n % w + 1, n / w + 1);
            let dir = point(i, j);
            let height = heights[j * bw + i];
            let dx = surface(i + 1, j) - surface(i - 1, j);
            let dy = surface(i, j + 1) - surface(i, j - 1);
            let normal = dx.cross(dy).try_normalize().unwrap_or(dir);
            src.texel(dir, height, normal, s)
        })
        .collect()
}

/// Unit direction of global sample (i, j): longitude 360° i / W, latitude
/// from +90° (j = 0) to −90°.
pub fn global_direction(i: usize, j: usize) -> DVec3 {
    global_direction_at(i as f64, j as f64)
}

/// Unit direction at fractional global indices (i, j).
pub fn global_direction_at(i: f64, j: f64) -> DVec3 {
    let lat = 90.0 - 180.0 * j / (GLOBAL_H - 1) as f64;
    crate::terrain::direction(lat, 360.0 * i / GLOBAL_W as f64)
}

/// The global grid's samples, row-major (as [`compute`], at its spacing).
pub fn compute_global(src: Sources) -> Vec<Texel> {
    let r = src.terrain.radius_m;
    let lod = 2.0 * PI * r / GLOBAL_W as f64;
    let heights: Vec<f64> = (0..GLOBAL_W * GLOBAL_H)
        .into_par_iter()
        .map(|n| {
            src.terrain
                .height(global_direction(n % GLOBAL_W, n / GLOBAL_W), lod)
        })
        .collect();
    (0..GLOBAL_W * GLOBAL_H)
        .into_par_iter()
        .map(|n| {
            let (i, j) = (n % GLOBAL_W, n / GLOBAL_W);
            let dir = global_direction(i, j);
            let height = heights[n];
            let (e, nn) = tangent_basis(dir);
            // Slope from the neighbouring samples (east–west wraps).
            let at = |a: usize, b: usize| heights[b.min(GLOBAL_H - 1) * GLOBAL_W + a % GLOBAL_W];
            let dh_e = at(i + 1, j) - at(i + GLOBAL_W - 1, j);
            let dh_n = at(i, j.saturating_sub(1)) - at(i, j + 1);
            let cos_lat = (1.0 - dir.z * dir.z).max(0.0).sqrt().max(1e-3);
            let step_e = 2.0 * lod * cos_lat;
            let step_n = 2.0 * PI * r / (GLOBAL_H - 1) as f64;
            let normal = (dir - e * (dh_e / step_e) - nn * (dh_n / step_n))
                .try_normalize()
                .unwrap_or(dir);
            src.texel(dir, height, normal, lod)
        })
        .collect()
}

/// Samples for a change of layout: per level, the rectangles that enter
/// and their samples (`None` for a level dropped).
pub struct Patch {
    pub layout: Layout,
    /// True when the plane moved: every kept level was computed whole.
    pub new_frame: bool,
    pub levels: Vec<Vec<(Rect, Vec<Texel>)>>,
    pub seconds: f64,
}

/// New lit fractions for every sample on the GPU (a new sun or new
/// shadows), for the layout they were computed for.
pub struct Relight {
    pub layout: Layout,
    /// Per level, toroidal slots (SIZE²) or empty for a level not kept.
    pub levels: Vec<Vec<f32>>,
    pub global: Vec<f32>,
    pub seconds: f64,
}

/// A grid of samples as the GPU's two textures hold them: `a` = height and
/// albedo, `b` = normal and lit fraction, row-major.
#[derive(Clone, Default)]
pub struct Samples {
    pub a: Vec<[f32; 4]>,
    pub b: Vec<[f32; 4]>,
}

impl Samples {
    fn from_texels(t: Vec<Texel>) -> Self {
        let (a, b) = t.into_iter().unzip();
        Samples { a, b }
    }
}

/// The CPU copy of what the GPU holds: the layout on screen and each kept
/// level's samples in toroidal order (SIZE² each; empty for a level not
/// kept), plus the global grid.
pub struct Clipmap {
    pub layout: Layout,
    pub levels: Vec<Samples>,
    pub global: Samples,
    /// Per kept level, its blocks' bounding spheres (frustum culling).
    pub spheres: Vec<Vec<blocks::Sphere>>,
    pub global_spheres: Vec<blocks::Sphere>,
}

impl Clipmap {
    /// Everything for `layout`, computed now.
    pub fn new(layout: Layout, src: Sources) -> Self {
        let mut map = Clipmap {
            layout: Layout {
                frame: layout.frame,
                centres: vec![None; layout.centres.len()],
            },
            levels: vec![Samples::default(); layout.centres.len()],
            global: Samples::from_texels(compute_global(src)),
            spheres: vec![Vec::new(); layout.centres.len()],
            global_spheres: Vec::new(),
        };
        map.global_spheres = blocks::global_spheres(src.terrain.radius_m, &map.global);
        let patch = patch(&map.layout, layout, src);
        map.apply(patch);
        map
    }

    /// The layout for a camera at nadir `nadir`, `clearance_m` above the
    /// ground: the current plane, or a new one under the camera when it has
    /// gone too far from the plane's centre. None when nothing changes.
    pub fn plan(&self, nadir: DVec3, clearance_m: f64) -> Option<Layout> {
        let frame = self.layout.frame;
        let far = nadir.dot(frame.up) < (1.0 - 0.5 * RECENTRE_FRACTION * RECENTRE_FRACTION);
        let frame = if far {
            PlaneFrame::new(frame.radius_m, nadir)
        } else {
            frame
        };
        let layout = Layout::around(frame, nadir, clearance_m)?;
        (layout != self.layout).then_some(layout)
    }

    /// Writes `patch` into the copy; returns, per level, the rectangles to
    /// upload (the GPU side uploads them from [`Clipmap::levels`]).
    pub fn apply(&mut self, patch: Patch) -> Vec<Vec<Rect>> {
        let mut changed = vec![Vec::new(); patch.levels.len()];
        for (k, rects) in patch.levels.into_iter().enumerate() {
            if patch.layout.centres[k].is_none() {
                self.levels[k] = Samples::default();
                continue;
            }
            let level = &mut self.levels[k];
            if level.a.is_empty() {
                *level = Samples {
                    a: vec![[0.0; 4]; SIZE * SIZE],
                    b: vec![[0.0; 4]; SIZE * SIZE],
                };
            }
            for (rect, texels) in rects {
                let w = rect.width();
                for (n, t) in texels.into_iter().enumerate() {
                    let (gx, gy) = (rect.x[0] + (n % w) as i64, rect.y[0] + (n / w) as i64);
                    let at = slot(gy) * SIZE + slot(gx);
                    (level.a[at], level.b[at]) = t;
                }
                changed[k].push(rect);
            }
        }
        self.layout = patch.layout;
        for (k, c) in self.layout.centres.iter().enumerate() {
            self.spheres[k] = match c {
                Some(c) if !changed[k].is_empty() => {
                    blocks::level_spheres(&self.layout.frame, k, *c, &self.levels[k])
                }
                Some(_) => std::mem::take(&mut self.spheres[k]),
                None => Vec::new(),
            };
        }
        changed
    }

    /// Writes `relight` into the copy; false (nothing written) when it was
    /// computed for another layout.
    pub fn apply_relight(&mut self, relight: Relight) -> bool {
        if relight.layout != self.layout {
            return false;
        }
        for (level, lit) in self.levels.iter_mut().zip(relight.levels) {
            for (b, l) in level.b.iter_mut().zip(lit) {
                b[3] = l;
            }
        }
        for (b, l) in self.global.b.iter_mut().zip(relight.global) {
            b[3] = l;
        }
        true
    }

    /// Height (m) of the terrain as drawn at unit direction `dir`: the
    /// finest kept level holding it (nearest sample), else the global grid.
    pub fn height_at(&self, dir: DVec3) -> f64 {
        let frame = &self.layout.frame;
        if let Some((x, y)) = frame.plane_point(dir) {
            for (k, c) in self.layout.centres.iter().enumerate() {
                let Some(c) = c else { continue };
                let s = spacing_m(k);
                let (gx, gy) = ((x / s).round() as i64, (y / s).round() as i64);
                if (gx - c[0]).abs() <= HALF && (gy - c[1]).abs() <= HALF {
                    return self.levels[k].a[slot(gy) * SIZE + slot(gx)][0] as f64;
                }
            }
        }
        let lat = dir.z.clamp(-1.0, 1.0).asin().to_degrees();
        let lon = dir.y.atan2(dir.x).to_degrees().rem_euclid(360.0);
        let i = (lon / 360.0 * GLOBAL_W as f64).round() as usize % GLOBAL_W;
        let j = ((90.0 - lat) / 180.0 * (GLOBAL_H - 1) as f64).round() as usize;
        self.global.a[j.min(GLOBAL_H - 1) * GLOBAL_W + i][0] as f64
    }
}

/// The lattice coordinate in the window around `centre` that lives in slot
/// `slot`.
pub fn lattice(centre: i64, slot_index: usize) -> i64 {
    let lo = centre - HALF;
    lo + (slot_index as i64 - lo).rem_euclid(SIZE as i64)
}

/// Lit fractions of every sample of `layout` under `src`'s shadows
/// (pure: run it anywhere, then [`Clipmap::apply_relight`] the result).
pub fn relight(layout: &Layout, src: Sources) -> Relight {
    let started = std::time::Instant::now();
    let frame = layout.frame;
    let levels = layout
        .centres
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let Some(c) = c else { return Vec::new() };
            let s = spacing_m(k);
            (0..SIZE * SIZE)
                .into_par_iter()
                .map(|n| {
                    let (gx, gy) = (lattice(c[0], n % SIZE), lattice(c[1], n / SIZE));
                    src.lit(frame.direction(gx as f64 * s, gy as f64 * s))
                })
                .collect()
        })
        .collect();
    let global = (0..GLOBAL_W * GLOBAL_H)
        .into_par_iter()
        .map(|n| src.lit(global_direction(n % GLOBAL_W, n / GLOBAL_W)))
        .collect();
    Relight {
        layout: layout.clone(),
        levels,
        global,
        seconds: started.elapsed().as_secs_f64(),
    }
}

/// The samples `layout` needs that a GPU holding `old` does not have (pure:
/// run it anywhere, then [`Clipmap::apply`] the result).
pub fn patch(old: &Layout, layout: Layout, src: Sources) -> Patch {
    let started = std::time::Instant::now();
    let new_frame = old.frame != layout.frame;
    let levels = layout
        .centres
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let Some(c) = *c else { return Vec::new() };
            let before = if new_frame { None } else { old.centres[k] };
            entering(before, c)
                .into_iter()
                .map(|r| (r, compute(&layout.frame, k, r, src)))
                .collect()
        })
        .collect();
    Patch {
        layout,
        new_frame,
        levels,
        seconds: started.elapsed().as_secs_f64(),
    }
}

impl Clipmap {
    /// The clipmap `render` draws for `camera`, placed over ground
    /// `ground_m` above the datum: the plane under the camera, every level
    /// the camera can resolve from its clearance, computed now.
    pub fn for_camera(camera: &crate::PlacedCamera, ground_m: f64, src: Sources) -> Self {
        let clearance_m = camera.eye.length() - src.terrain.radius_m - ground_m;
        let nadir = camera.eye.normalize();
        let frame = PlaneFrame::new(src.terrain.radius_m, nadir);
        let layout = Layout::around(frame, nadir, clearance_m).expect("the nadir is the centre");
        Clipmap::new(layout, src)
    }
}
