//! Frustum culling of the clipmap in blocks: each level's grid is drawn as
//! 8 × 8 blocks of 32² cells (the global grid as 8 × 8 blocks), each with
//! a bounding sphere kept on the CPU from its samples, and only the blocks
//! whose sphere meets the view frustum are drawn. A ground view sees about
//! a sixth of each ring.

use super::{spacing_m, PlaneFrame, Samples, GLOBAL_H, GLOBAL_W, HALF, SIZE};
use crate::camera::PlacedCamera;
use glam::{DVec3, DVec4};

/// Cells per block side, and blocks per level side.
pub const BLOCK: usize = 32;
pub const BLOCKS: usize = (SIZE - 1) / BLOCK;
/// Global grid blocks: cells per block (longitude, latitude), blocks per
/// side.
pub const GLOBAL_BLOCK: (usize, usize) = (GLOBAL_W / 8, GLOBAL_H / 8);
pub const GLOBAL_BLOCKS: usize = 8;

/// A bounding sphere, planet frame (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    pub centre: DVec3,
    pub radius_m: f64,
}

/// The sphere around a surface whose points are `dir(u, v)` (u, v in
/// [0, 1]) at heights in [lo, hi] (m): 5 × 5 samples at both heights, with
/// a margin for the sphere's bulge between samples and for `slack_m`.
fn sphere(
    radius_m: f64,
    (lo, hi): (f64, f64),
    side_m: f64,
    slack_m: f64,
    dir: impl Fn(f64, f64) -> DVec3,
) -> Sphere {
    let mut points = Vec::with_capacity(50);
    for a in 0..5 {
        for b in 0..5 {
            let d = dir(a as f64 / 4.0, b as f64 / 4.0);
            points.push(d * (radius_m + lo));
            points.push(d * (radius_m + hi));
        }
    }
    let centre = points.iter().sum::<DVec3>() / points.len() as f64;
    let far = points
        .iter()
        .map(|p| p.distance(centre))
        .fold(0.0, f64::max);
    // A chord a quarter of the side long sags (L/4)²/(8R) below the arc.
    let bulge = (side_m / 4.0).powi(2) / (8.0 * radius_m);
    Sphere {
        centre,
        radius_m: far + bulge + slack_m,
    }
}

/// Height bounds (m) of the samples `at(i, j)` over the given inclusive
/// index ranges.
fn bounds(
    (i0, i1): (usize, usize),
    (j0, j1): (usize, usize),
    at: impl Fn(usize, usize) -> f32,
) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for j in j0..=j1 {
        for i in i0..=i1 {
            let h = at(i, j) as f64;
            lo = lo.min(h);
            hi = hi.max(h);
        }
    }
    (lo, hi)
}

/// The blocks' spheres of level `k` centred at lattice `centre` (row-major
/// by block). The shader moves vertices toward the coarser level near the
/// edge, by less than a cell: the spheres allow two.
pub fn level_spheres(frame: &PlaneFrame, k: usize, centre: [i64; 2], s: &Samples) -> Vec<Sphere> {
    let sp = spacing_m(k);
    let at = |i: usize, j: usize| {
        let (gx, gy) = (centre[0] - HALF + i as i64, centre[1] - HALF + j as i64);
        s.a[super::slot(gy) * SIZE + super::slot(gx)][0]
    };
    let side = BLOCK as f64 * sp;
    (0..BLOCKS * BLOCKS)
        .map(|b| {
            let (bi, bj) = (b % BLOCKS * BLOCK, b / BLOCKS * BLOCK);
            let h = bounds((bi, bi + BLOCK), (bj, bj + BLOCK), at);
            let x0 = (centre[0] - HALF + bi as i64) as f64 * sp;
            let y0 = (centre[1] - HALF + bj as i64) as f64 * sp;
            sphere(frame.radius_m, h, side, 2.0 * sp + 1.0, |u, v| {
                frame.direction(x0 + u * side, y0 + v * side)
            })
        })
        .collect()
}

/// The global grid's blocks' spheres (row-major by block).
pub fn global_spheres(radius_m: f64, s: &Samples) -> Vec<Sphere> {
    let (bw, bh) = GLOBAL_BLOCK;
    let at = |i: usize, j: usize| s.a[j * GLOBAL_W + i % GLOBAL_W][0];
    (0..GLOBAL_BLOCKS * GLOBAL_BLOCKS)
        .map(|b| {
            let (i0, j0) = (b % GLOBAL_BLOCKS * bw, b / GLOBAL_BLOCKS * bh);
            let j1 = (j0 + bh).min(GLOBAL_H - 1);
            let h = bounds((i0, i0 + bw), (j0, j1), at);
            let side = std::f64::consts::TAU * radius_m * bw as f64 / GLOBAL_W as f64;
            sphere(radius_m, h, side, 1.0, |u, v| {
                super::global_direction_at(
                    i0 as f64 + u * bw as f64,
                    j0 as f64 + v * (j1 - j0) as f64,
                )
            })
        })
        .collect()
}

/// The side planes of a camera's frustum, in eye-relative coordinates
/// (a·p + d ≥ 0 inside).
pub struct Frustum {
    planes: [DVec4; 4],
    eye: DVec3,
}

impl Frustum {
    pub fn new(camera: &PlacedCamera) -> Self {
        let mut rotation = camera.frame.view;
        rotation.w_axis = DVec4::new(0.0, 0.0, 0.0, 1.0);
        let m = (camera.frame.projection * rotation).transpose();
        // Rows of the view-projection: w ± x ≥ 0 and w ± y ≥ 0 inside.
        let (x, y, w) = (m.x_axis, m.y_axis, m.w_axis);
        let planes = [w + x, w - x, w + y, w - y].map(|p| p / p.truncate().length());
        Frustum {
            planes,
            eye: camera.eye,
        }
    }

    /// Whether any of `s` may be inside.
    pub fn sees(&self, s: &Sphere) -> bool {
        let c = s.centre - self.eye;
        self.planes
            .iter()
            .all(|p| p.truncate().dot(c) + p.w >= -s.radius_m)
    }
}
