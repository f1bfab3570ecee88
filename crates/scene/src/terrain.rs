//! Procedural planetary terrain: fractal noise on the sphere plus craters
//! (bowl, raised rim) and mounds. Heights are metres above the datum sphere;
//! positions are unit directions from the planet's centre (planet frame:
//! z north, x toward longitude 0).

use crate::crater::{crater_shape, CraterShape};
use crate::maps::{ElevationMap, LatLonGrid};
use crate::noise::{fbm, fbm_bound, value_noise};
use glam::DVec3;
use std::sync::Arc;

/// A crater: a parabolic bowl inside `radius_m` and a rim that decays
/// outside it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crater {
    pub center: DVec3,
    pub radius_m: f64,
    /// Depth of the floor below the surroundings, m.
    pub depth_m: f64,
    /// Height of the rim crest, m.
    pub rim_m: f64,
}

impl Crater {
    pub(crate) fn shape(&self) -> CraterShape {
        CraterShape {
            radius_m: self.radius_m,
            depth_m: self.depth_m,
            rim_m: self.rim_m,
        }
    }
}

/// A Gaussian mound (e.g. Aeolis Mons in Gale).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mound {
    pub center: DVec3,
    /// Standard deviation of the Gaussian, m.
    pub sigma_m: f64,
    pub height_m: f64,
    /// Thickness of its sedimentary layers, m (0: none): the slope steps
    /// between steeper risers and gentler benches.
    pub layer_m: f64,
}

/// Surface colours: albedo per channel (R, G, B as the atmosphere's
/// wavelengths) of the low ground and of the high ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Palette {
    pub low: [f64; 3],
    pub high: [f64; 3],
    /// Albedo above the snow line (Earth), if any.
    pub snow: Option<([f64; 3], f64)>,
    /// A second, darker unit (Mars' basalt beside its bright dust), in
    /// regional patches (tens of kilometres) and on steep slopes, where
    /// dust does not stay; if any.
    pub dark: Option<[f64; 3]>,
}

/// The terrain of a planet.
#[derive(Debug, Clone, PartialEq)]
pub struct ProceduralTerrain {
    pub radius_m: f64,
    pub seed: u64,
    /// Wavelength of the coarsest octave, m.
    pub largest_wavelength_m: f64,
    /// Amplitude of the coarsest octave, m.
    pub amplitude_m: f64,
    /// Amplitude ratio between octaves (2^−H for a Hurst exponent H).
    pub gain: f64,
    /// Finest detail generated, m.
    pub finest_m: f64,
    pub craters: Vec<Crater>,
    /// Small craters everywhere (none if None).
    pub crater_field: Option<crate::crater_field::CraterField>,
    /// Rocks and boulders (none if None).
    pub rocks: Option<crate::crater_field::RockField>,
    pub mounds: Vec<Mound>,
    /// The region's mean height above the datum, m, added everywhere (a
    /// site's real altitude: Gale's floor is 4.5 km below the Mars datum).
    pub base_elevation_m: f64,
    pub palette: Palette,
    /// A user's elevation map (m): replaces the fractal's octaves coarser
    /// than its cells (the finer ones add detail near the camera).
    pub elevation: Option<Arc<ElevationMap>>,
    /// A user's albedo map, replacing the palette.
    pub colour: Option<Arc<LatLonGrid<[f32; 3]>>>,
}

/// Unit direction of (planetocentric latitude, east longitude), degrees.
pub fn direction(latitude_deg: f64, longitude_deg: f64) -> DVec3 {
    let (la, lo) = (latitude_deg.to_radians(), longitude_deg.to_radians());
    DVec3::new(la.cos() * lo.cos(), la.cos() * lo.sin(), la.sin())
}

impl ProceduralTerrain {
    /// Height above the datum, m, at unit direction `dir`, with detail down
    /// to `lod_m` (never finer than `finest_m`).
    pub fn height(&self, dir: DVec3, lod_m: f64) -> f64 {
        let p = dir * self.radius_m;
        let finest = lod_m.max(self.finest_m);
        let mut h = match &self.elevation {
            None => fbm(
                p.to_array(),
                self.seed,
                self.largest_wavelength_m,
                self.amplitude_m,
                self.gain,
                finest,
            ),
            Some(map) => {
                // The map's relief plus the fractal below its resolution.
                let cell_m = map.grid.cell_rad() * self.radius_m;
                let mut amp = self.amplitude_m;
                let mut lambda = self.largest_wavelength_m;
                while lambda > cell_m {
                    lambda *= 0.5;
                    amp *= self.gain;
                }
                map.grid.sample(dir, |a, b, f| a + (b - a) * f as f32) as f64
                    + fbm(p.to_array(), self.seed, lambda, amp, self.gain, finest)
            }
        };
        h += self.base_elevation_m;
        for c in &self.craters {
            h += crater_profile(c, dir, self.radius_m);
        }
        if let Some(f) = &self.crater_field {
            h += f.height_m(p, self.radius_m, finest, self.seed);
        }
        if let Some(f) = &self.rocks {
            h += f.height_m(p, self.radius_m, finest, self.seed);
        }
        for m in &self.mounds {
            // Beyond 8σ the Gaussian is below 1e-14 of its height.
            let reach = 8.0 * m.sigma_m / self.radius_m;
            if reach < 1.0 && dir.dot(m.center) < 1.0 - 0.5 * reach * reach * 1.01 {
                continue;
            }
            let d = great_circle_m(dir, m.center, self.radius_m);
            let g = m.height_m * (-0.5 * (d / m.sigma_m).powi(2)).exp();
            h += match m.layer_m > 0.0 {
                // A smoothed staircase, monotonic (slope factor 1 − 0.8
                // cos ≥ 0.2): benches and risers at every layer.
                true => {
                    let w = std::f64::consts::TAU / m.layer_m;
                    g - 0.8 * (w * g).sin() / w
                }
                false => g,
            };
        }
        h
    }

    /// Bounds (m) on the height anywhere.
    pub fn height_bounds(&self) -> (f64, f64) {
        let n = fbm_bound(
            self.largest_wavelength_m,
            self.amplitude_m,
            self.gain,
            self.finest_m,
        );
        let down: f64 = self.craters.iter().map(|c| c.depth_m).sum();
        let up: f64 = self.craters.iter().map(|c| c.rim_m).sum::<f64>()
            + self.mounds.iter().map(|m| m.height_m.max(0.0)).sum::<f64>();
        let (map_lo, map_hi) = self.elevation.as_ref().map_or((0.0, 0.0), |m| m.range_m);
        let (field_lo, field_hi) = self.crater_field.map_or((0.0, 0.0), |f| f.bounds_m());
        let b = self.base_elevation_m + field_lo;
        let rocks = self.rocks.map_or(0.0, |r| r.max_height_m());
        let t = self.base_elevation_m + field_hi + rocks;
        (b - n - down + map_lo.min(0.0), t + n + up + map_hi.max(0.0))
    }

    /// Albedo at a point of height `h_m` and local slope `slope` (tan),
    /// sampled `lod_m` metres apart (a pixel's footprint, a vertex spacing):
    /// detail finer than that is left out, so that every sampling of the
    /// ground sees the same mottling where it resolves it and none where
    /// it would alias.
    pub fn albedo(&self, dir: DVec3, h_m: f64, slope: f64, lod_m: f64) -> [f64; 3] {
        let (lo, hi) = self.height_bounds();
        let f = ((h_m - lo) / (hi - lo).max(1.0)).clamp(0.0, 1.0);
        let pal = &self.palette;
        if let Some(map) = &self.colour {
            let c = map.sample(dir, |a, b, t| {
                std::array::from_fn(|k| a[k] + (b[k] - a[k]) * t as f32)
            });
            let shade = 1.0 - 0.25 * (slope / (1.0 + slope)).clamp(0.0, 1.0);
            return c.map(|v| (v as f64 * shade).clamp(0.0, 1.0));
        }
        // Patchy variation at ~2 km and steep slopes a little darker.
        let p = dir * (self.radius_m / 2000.0);
        let q = dir * self.radius_m;
        // Mottling from 8 m down to the sampling (dust drifts, pebbles,
        // dark clasts): octaves shorter than 4 samples are left out.
        let mottle = fbm(
            q.to_array(),
            self.seed ^ 0x3077,
            MOTTLE_LARGEST_M,
            MOTTLE_AMPLITUDE,
            0.6,
            4.0 * lod_m,
        );
        let var = (1.0 + 0.12 * value_noise(p.to_array(), self.seed ^ 0xA1B3)) * (1.0 + mottle);
        let shade = 1.0 - 0.25 * (slope / (1.0 + slope)).clamp(0.0, 1.0);
        let mut a: [f64; 3] =
            std::array::from_fn(|c| (pal.low[c] + (pal.high[c] - pal.low[c]) * f) * var * shade);
        if let Some(dark) = pal.dark {
            // Dark regions from noise at ~40 km (regional units, resolved
            // by every level of detail), and slopes steeper than ~20°
            // (dust slides off).
            let n = value_noise((q / 40_000.0).to_array(), self.seed ^ 0xD4);
            let patch = ((n - 0.3) / 0.3).clamp(0.0, 1.0);
            let steep = ((slope - 0.3) / 0.4).clamp(0.0, 1.0);
            let m = patch.max(steep);
            let m = m * m * (3.0 - 2.0 * m);
            for (v, d) in a.iter_mut().zip(dark) {
                *v += (d * var * shade - *v) * m;
            }
        }
        if let Some((snow, line_m)) = pal.snow {
            let s = ((h_m - line_m) / 200.0).clamp(0.0, 1.0) * (1.0 - slope.min(1.0));
            for (v, w) in a.iter_mut().zip(snow) {
                *v += (w - *v) * s;
            }
        }
        a.map(|v| v.clamp(0.0, 1.0))
    }
}

/// Longest wavelength of the albedo's mottling, m, and its first octave's
/// relative amplitude (five octaves reach ±0.35 at most, ±0.1 typically).
const MOTTLE_LARGEST_M: f64 = 8.0;
const MOTTLE_AMPLITUDE: f64 = 0.15;

/// Distance along the sphere between two unit directions, m.
pub fn great_circle_m(a: DVec3, b: DVec3, radius_m: f64) -> f64 {
    a.cross(b).length().atan2(a.dot(b)) * radius_m
}

/// Crater height offset: a parabolic bowl inside the radius joined to a
/// rim that falls off as (R/d)³ outside (the simple-crater shape of
/// Melosh), tapered to 0 at four radii.
fn crater_profile(c: &Crater, dir: DVec3, planet_radius_m: f64) -> f64 {
    // Cheap rejection first: most craters are far from any given point.
    let reach = 4.0 * c.radius_m / planet_radius_m;
    if reach < 1.0 && dir.dot(c.center) < 1.0 - 0.5 * reach * reach * 1.01 {
        return 0.0;
    }
    let d = great_circle_m(dir, c.center, planet_radius_m);
    crater_shape(&c.shape(), d / c.radius_m)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(radius_m: f64) -> ProceduralTerrain {
        ProceduralTerrain {
            radius_m,
            seed: 1,
            largest_wavelength_m: 1000.0,
            amplitude_m: 0.0,
            gain: 0.5,
            finest_m: 1.0,
            craters: vec![],
            crater_field: None,
            rocks: None,
            mounds: vec![],
            base_elevation_m: 0.0,
            palette: Palette {
                low: [0.2; 3],
                high: [0.3; 3],
                snow: None,
                dark: None,
            },
            elevation: None,
            colour: None,
        }
    }

    #[test]
    fn crater_has_a_floor_a_rim_and_is_continuous() {
        let r = 3.3895e6;
        let mut t = flat(r);
        let center = direction(0.0, 0.0);
        t.craters.push(Crater {
            center,
            radius_m: 10_000.0,
            depth_m: 2000.0,
            rim_m: 300.0,
        });
        let at = |d_m: f64| t.height(direction(0.0, (d_m / r).to_degrees()), 1.0);
        // A complex crater (D = 20 km > 7 km): flat floor, central peak of
        // half the depth.
        assert!((at(4_000.0) + 2000.0).abs() < 1.0, "floor {}", at(4_000.0));
        assert!((at(0.0) + 1000.0).abs() < 1.0, "central peak {}", at(0.0));
        assert!((at(10_000.0) - 300.0).abs() < 1.0, "rim {}", at(10_000.0));
        assert!(at(40_001.0).abs() < 1e-9, "far field {}", at(40_001.0));
        for d in [9_999.0, 39_999.0] {
            assert!((at(d) - at(d + 2.0)).abs() < 1.0, "jump at {d}");
        }
        let (lo, hi) = t.height_bounds();
        assert!(lo <= -2000.0 && hi >= 300.0);
        // A simple one (D = 2 km): a bowl, deepest at the centre.
        let simple = Crater {
            center,
            radius_m: 1000.0,
            depth_m: 200.0,
            rim_m: 40.0,
        };
        assert_eq!(crater_shape(&simple.shape(), 0.0), -200.0);
        assert!((crater_shape(&simple.shape(), 1.0) - 40.0).abs() < 1e-12);
    }

    #[test]
    fn the_crater_field_is_deterministic_cratered_and_bounded() {
        let r = 3.3895e6;
        let field = crate::crater_field::CraterField {
            largest_radius_m: 100.0,
            smallest_radius_m: 3.0,
            probability: 0.35,
        };
        let (lo, hi) = field.bounds_m();
        let site = direction(-4.6, 137.4) * r;
        let (east, _) = crate::heightfield::tangent_basis(site.normalize());
        let heights: Vec<f64> = (0..4000)
            .map(|i| field.height_m((site + east * (i as f64)).normalize() * r, r, 1.0, 7))
            .collect();
        let again = field.height_m((site + east * 1234.0).normalize() * r, r, 1.0, 7);
        assert_eq!(again, heights[1234], "deterministic");
        assert!(
            heights.iter().all(|h| (lo..=hi).contains(h)),
            "within bounds"
        );
        // Along 4 km, some ground in bowls (deeper than 1 m) and some on rims.
        let bowls = heights.iter().filter(|&&h| h < -1.0).count();
        let rims = heights.iter().filter(|&&h| h > 0.2).count();
        assert!(bowls > 40 && rims > 40, "bowls {bowls}, rims {rims}");
        // A coarser level of detail leaves the small craters out.
        let coarse = field.height_m((site + east * 1234.0).normalize() * r, r, 500.0, 7);
        assert_eq!(coarse, 0.0);
        // Boulders: a few per cent of the ground, never below it, never
        // taller than their bound, gone where the sampling is too coarse.
        let rocks = crate::crater_field::RockField {
            largest_radius_m: 1.0,
            smallest_radius_m: 1.0,
            probability: 0.06,
        };
        let h: Vec<f64> = (0..4000)
            .map(|i| {
                rocks.height_m(
                    (site + east * (0.25 * i as f64)).normalize() * r,
                    r,
                    0.25,
                    7,
                )
            })
            .collect();
        let on_rock = h.iter().filter(|&&h| h > 0.05).count() as f64 / h.len() as f64;
        assert!(h.iter().all(|&h| (0.0..=rocks.max_height_m()).contains(&h)));
        assert!(
            (0.005..0.2).contains(&on_rock),
            "{:.1} % on rocks",
            100.0 * on_rock
        );
        assert_eq!(
            rocks.height_m(site, r, 1.0, 7),
            0.0,
            "aliasing rocks are left out"
        );
    }

    #[test]
    fn mound_peaks_at_its_height() {
        let mut t = flat(6.36e6);
        t.mounds.push(Mound {
            center: direction(10.0, 20.0),
            sigma_m: 5000.0,
            height_m: 1500.0,
            layer_m: 0.0,
        });
        assert!((t.height(direction(10.0, 20.0), 1.0) - 1500.0).abs() < 1e-6);
        assert!(t.height(direction(10.0, 21.0), 1.0) < 1.0);
    }

    #[test]
    fn albedo_mottling_follows_the_sampling() {
        let r = 3.3895e6;
        let t = flat(r);
        let (east, _) = crate::heightfield::tangent_basis(direction(0.0, 0.0));
        let at = |k: usize, lod_m: f64| {
            let d = (direction(0.0, 0.0) + east * (k as f64 * 0.37 / r)).normalize();
            t.albedo(d, 0.0, 0.0, lod_m)[0]
        };
        let n = 400;
        // Sampled 4 m apart or coarser there is none: the plain albedo.
        for k in 0..n {
            assert_eq!(at(k, 4.0), at(k, 100.0), "mottled at 4 m, point {k}");
        }
        // Sampled at 0.25 m it varies by ~10 % about the same mean, and
        // fades in with the sampling (no jump between nearby spacings).
        let fine: Vec<f64> = (0..n).map(|k| at(k, 0.25)).collect();
        let plain: f64 = (0..n).map(|k| at(k, 100.0)).sum::<f64>() / n as f64;
        let mean = fine.iter().sum::<f64>() / n as f64;
        let sd = (fine.iter().map(|a| (a - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
        assert!(sd > 0.03 * mean && sd < 0.2 * mean, "spread {sd} of {mean}");
        assert!(
            (mean - plain).abs() < 0.05 * plain,
            "mean {mean} against {plain}"
        );
        for k in 0..n {
            assert!((at(k, 1.0) - at(k, 1.0001)).abs() < 1e-3 * plain);
        }
    }
}
