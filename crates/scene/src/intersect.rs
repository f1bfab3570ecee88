//! Where a ray meets the terrain: marched through the heightfield in steps
//! of a fraction of the clearance above it (never less than a fraction of
//! the pixel footprint), then bisected. Used by the renderer's primary rays
//! and by the sun shadows alike.

use crate::heightfield::Heightfield;
use glam::DVec3;

/// Fraction of the clearance a step may take (safe for slopes up to ~60°).
const STEP_FRACTION: f64 = 0.6;
/// Refinements of the last step by false position (Illinois): the
/// clearance is nearly linear across one step, so three of them place the
/// hit as close as eight bisections did (within 1/256 of the step, a few
/// thousandths at worst on Gale's terrain) for fewer height lookups.
const REFINEMENTS: usize = 3;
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
    let from_start = (t_start > t)
        .then(|| clearance(t_start).0)
        .filter(|c| *c > 0.0);
    let mut c = match from_start {
        Some(c) => {
            t = t_start;
            c
        }
        None => clearance(t).0,
    };
    if c < 0.0 {
        return Some(t);
    }
    for _ in 0..MAX_STEPS {
        let step = (c * STEP_FRACTION).max(t * footprint).max(0.02);
        let t_prev = t;
        t += step;
        let (c_new, p, r) = clearance(t);
        if c_new < 0.0 {
            return Some(refine(&clearance, t_prev, c, t, c_new));
        }
        if r > r_top && p.dot(dir) > 0.0 {
            return None;
        }
        c = c_new;
    }
    None
}

/// The root of `clearance` between `lo` (clearance `c_lo` ≥ 0) and `hi`
/// (`c_hi` < 0) by the Illinois variant of false position: the end kept
/// twice in a row has its value halved, so the bracket shrinks from both
/// sides even where the clearance curves.
fn refine(
    clearance: &impl Fn(f64) -> (f64, DVec3, f64),
    mut lo: f64,
    mut c_lo: f64,
    mut hi: f64,
    mut c_hi: f64,
) -> f64 {
    let secant = |lo: f64, c_lo: f64, hi: f64, c_hi: f64| lo + (hi - lo) * c_lo / (c_lo - c_hi);
    let mut kept = 0i8; // +1: `lo` kept last time, −1: `hi`
    for _ in 0..REFINEMENTS {
        let mid = secant(lo, c_lo, hi, c_hi);
        let c = clearance(mid).0;
        if c < 0.0 {
            (hi, c_hi) = (mid, c);
            if kept == 1 {
                c_lo *= 0.5;
            }
            kept = 1;
        } else {
            (lo, c_lo) = (mid, c);
            if kept == -1 {
                c_hi *= 0.5;
            }
            kept = -1;
        }
    }
    secant(lo, c_lo, hi, c_hi)
}
