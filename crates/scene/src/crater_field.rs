//! Small impact craters and rocks everywhere, without a list: the space
//! around the planet is cut into cubic cells at each size class, and each
//! cell holds at most one feature, placed and sized by a hash of the cell.
//! Cells shrink with the features' radii, so equal odds per cell give the
//! cumulative size-frequency N(>R) ∝ R⁻² of small craters in equilibrium
//! (Hartmann 1984's saturation slope; Martian plains below ~1 km are near
//! it). Deterministic from the seed; a height sample looks at 8 cells per
//! class, and classes below the sample's level of detail are skipped.

use crate::crater::{crater_shape, CraterShape};
use crate::noise::hash;
use glam::DVec3;

/// The field's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CraterField {
    /// Radius of the largest class, m (craters of [R, 2R) in each class).
    pub largest_radius_m: f64,
    /// Radius of the smallest class, m.
    pub smallest_radius_m: f64,
    /// Chance that a cell holds a crater.
    pub probability: f64,
}

/// Cell side over the class radius: wide enough that craters seldom
/// overlap, close enough that the ground is well cratered.
const CELL_PER_RADIUS: f64 = 9.0;

/// A crater's reach in radii (where its rim and ejecta have faded).
const REACH: f64 = 4.0;

/// Uniform in [0, 1) from 16 bits of `h` starting at `bit`.
fn unit(h: u64, bit: u32) -> f64 {
    ((h >> bit) & 0xffff) as f64 / 65536.0
}

/// One size class of features: radii in [r_class, 2 r_class), one per
/// occupied cell of side `cell_per_radius` × r_class, reaching `reach`
/// radii from their centres.
struct Class {
    r_class: f64,
    cell_per_radius: f64,
    reach: f64,
    probability: f64,
    seed: u64,
}

/// The features of class `c` near `p_m` (planet frame, m, on the sphere of
/// `radius_m`): for each occupied cell whose feature may touch `p_m`, calls
/// `f(distance to its centre, m; its radius, m; a hash for its shape)`.
fn each_feature(p_m: DVec3, radius_m: f64, c: &Class, mut f: impl FnMut(f64, f64, u64)) {
    let Class {
        r_class,
        cell_per_radius,
        reach,
        probability,
        seed,
    } = *c;
    let cell = cell_per_radius * r_class;
    let far = reach * 2.0 * r_class;
    let lo = ((p_m - DVec3::splat(far)) / cell).floor();
    let hi = ((p_m + DVec3::splat(far)) / cell).floor();
    for ix in lo.x as i64..=hi.x as i64 {
        for iy in lo.y as i64..=hi.y as i64 {
            for iz in lo.z as i64..=hi.z as i64 {
                let k = hash(ix, iy, iz, seed);
                if unit(k, 0) >= probability {
                    continue;
                }
                // The cell's point, projected onto the sphere.
                let q = DVec3::new(
                    (ix as f64 + unit(k, 16)) * cell,
                    (iy as f64 + unit(k, 32)) * cell,
                    (iz as f64 + unit(k, 48)) * cell,
                );
                let d = p_m.distance(q.normalize() * radius_m);
                let shape = hash(ix, iy, iz, !seed);
                let radius = r_class * (1.0 + unit(shape, 0));
                if d <= reach * radius {
                    f(d, radius, shape);
                }
            }
        }
    }
}

impl CraterField {
    /// Height offset (m) of the field's craters at point `p_m` on the
    /// sphere of `radius_m` (planet frame, metres), craters smaller than
    /// `lod_m` left out (they are below the sample's resolution).
    pub fn height_m(&self, p_m: DVec3, radius_m: f64, lod_m: f64, seed: u64) -> f64 {
        let mut h = 0.0;
        let mut r_class = self.largest_radius_m;
        let mut class = 0u64;
        while r_class >= self.smallest_radius_m.max(0.5 * lod_m) && class < 24 {
            let s = seed ^ class.wrapping_mul(0xA24B_AED4_963E_E407);
            let c = Class {
                r_class,
                cell_per_radius: CELL_PER_RADIUS,
                reach: REACH,
                probability: self.probability,
                seed: s,
            };
            each_feature(p_m, radius_m, &c, |d, radius, shape| {
                // Older craters are shallower (infill, erosion).
                let fresh = 0.25 + 0.75 * unit(shape, 16).powi(2);
                let c = CraterShape {
                    radius_m: radius,
                    depth_m: 0.2 * radius * fresh,
                    rim_m: 0.05 * radius * fresh,
                };
                h += crater_shape(&c, d / radius);
            });
            r_class *= 0.5;
            class += 1;
        }
        h
    }

    /// Bounds (m) on the field's height offset (every class at its
    /// deepest and highest, the overlap of a few).
    pub fn bounds_m(&self) -> (f64, f64) {
        let mut r = self.largest_radius_m;
        let (mut lo, mut hi) = (0.0, 0.0);
        while r >= self.smallest_radius_m {
            lo -= 0.2 * 2.0 * r;
            hi += 0.05 * 2.0 * r;
            r *= 0.5;
        }
        (lo, hi)
    }
}

/// Rocks and boulders strewn on the ground: half-buried rounded blocks
/// (height 0.2–0.5 × radius), by size class like the
/// craters. They only show where the heightfield is finer than they are:
/// around a camera near the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RockField {
    /// Radius of the largest class, m.
    pub largest_radius_m: f64,
    /// Radius of the smallest class, m.
    pub smallest_radius_m: f64,
    /// Chance that a cell holds a rock.
    pub probability: f64,
}

/// Cell side over the class radius for rocks: ~10 % of the ground covered
/// per class at probability 0.5 (Pathfinder's site: 16 %, Golombek 1997).
const ROCK_CELL_PER_RADIUS: f64 = 6.0;

impl RockField {
    /// Height offset (m) of the rocks at `p_m` (as [`CraterField::height_m`]).
    pub fn height_m(&self, p_m: DVec3, radius_m: f64, lod_m: f64, seed: u64) -> f64 {
        let mut h: f64 = 0.0;
        let mut r_class = self.largest_radius_m;
        let mut class = 0u64;
        // Two samples per radius at least, or the rock aliases.
        while r_class >= self.smallest_radius_m.max(2.0 * lod_m) && class < 8 {
            let s = seed ^ 0x5EED_B0C4 ^ class.wrapping_mul(0x9FB2_1C65_1E98_DF25);
            let c = Class {
                r_class,
                cell_per_radius: ROCK_CELL_PER_RADIUS,
                reach: 1.0,
                probability: self.probability,
                seed: s,
            };
            each_feature(p_m, radius_m, &c, |d, radius, shape| {
                let height = radius * (0.2 + 0.3 * unit(shape, 16));
                let x = d / radius;
                // A smooth rounded block, (1 − x²)^1.5: no edge sharper than
                // the heightfield holds. Overlapping rocks: the higher shows.
                let base = (1.0 - x * x).max(0.0);
                h = h.max(height * base * base.sqrt());
            });
            r_class *= 0.5;
            class += 1;
        }
        h
    }

    /// The highest a rock stands, m.
    pub fn max_height_m(&self) -> f64 {
        2.0 * self.largest_radius_m * 0.5
    }
}
