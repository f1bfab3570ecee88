//! Where a ray meets the terrain: marched through the heightfield in steps
//! of a fraction of the clearance above it (never less than a fraction of
//! the pixel footprint), then bisected. Used by the renderer's primary rays
//! and by the sun shadows alike.

use crate::heightfield::Heightfield;
use glam::DVec3;

/// Fraction of the clearance a step may take (safe for slopes up to ~60°).
const STEP_FRACTION: f64 = 0.6;
/// Bisections of the last step: the hit to 1/256 of it (near grazing, where
/// steps are a pixel's footprint, to 1/256 of a pixel).
const BISECTIONS: usize = 8;
/// Steps before a ray is given up as sky.
const MAX_STEPS: usize = 4000;

/// Marches the ray `origin + t·dir` (unit `dir`, planet frame, m) to the
/// first terrain hit; `footprint` is the allowed step floor per metre of
/// distance (radians).
pub fn intersect(hf: &Heightfield, origin: DVec3, dir: DVec3, footprint: f64) -> Option<f64> {
    intersect_from(hf, origin, dir, footprint, 0.0)
}

/// [`intersect`] starting at `t_start` (known to be before the hit, e.g.
/// from a neighbouring ray); from 0 if the point there is under the terrain.
pub fn intersect_from(
    hf: &Heightfield,
    origin: DVec3,
    dir: DVec3,
    footprint: f64,
    t_start: f64,
) -> Option<f64> {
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
    if t_start > t {
        let (c, _, _) = clearance(t_start);
        if c > 0.0 {
            t = t_start;
        }
    }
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
            for _ in 0..BISECTIONS {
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
