//! Built-in terrains, scaled to the atmosphere's planet radius.

use crate::crater_field::{CraterField, RockField};
use crate::noise::value_noise;
use crate::terrain::{direction, Crater, Mound, Palette, ProceduralTerrain};
use glam::DVec3;

/// Names of the built-in terrains.
pub const TERRAINS: [&str; 5] = ["gale", "jezero", "ares-vallis", "mars", "earth-alps"];

/// Mars soil and rock reflectance (R 680 nm, G 550 nm, B 440 nm).
/// The bright unit is dust-mantled soil; the dark one basaltic sand and
/// rock (albedo ~0.1–0.15 in red against ~0.25–0.3, Mustard & Bell 1994).
const MARS_PALETTE: Palette = Palette {
    low: [0.26, 0.14, 0.07],
    high: [0.33, 0.20, 0.11],
    snow: None,
    dark: Some([0.13, 0.09, 0.065]),
};

/// Small craters on Mars: radii 4 m – 500 m (the listed craters are larger).
const MARS_CRATER_FIELD: CraterField = CraterField {
    largest_radius_m: 250.0,
    smallest_radius_m: 3.9,
    probability: 0.35,
};

/// Boulders on Mars: radii 1–2 m, ~1 % of the ground (the
/// heightfield around a camera 2 m up is 0.5 m fine: smaller rocks would
/// alias).
const MARS_ROCKS: RockField = RockField {
    largest_radius_m: 1.0,
    smallest_radius_m: 1.0,
    probability: 0.06,
};

/// `count` craters of 0.3–8 km radius within `spread_m` of `center`.
fn scattered_craters(
    center: DVec3,
    radius_m: f64,
    spread_m: f64,
    count: usize,
    seed: u64,
) -> Vec<Crater> {
    let (east, north) = crate::heightfield::tangent_basis(center);
    (0..count)
        .map(|i| {
            let r =
                |k: u64| 0.5 * (1.0 + value_noise([i as f64 + 0.5, k as f64 + 0.5, 0.25], seed));
            let (a, b) = (2.0 * r(1) - 1.0, 2.0 * r(2) - 1.0);
            let dir =
                (center + east * (a * spread_m / radius_m) + north * (b * spread_m / radius_m))
                    .normalize();
            // Small craters are many: radius ∝ u³.
            let size = 300.0 + 7700.0 * r(3).powi(3);
            Crater {
                center: dir,
                radius_m: size,
                depth_m: 0.2 * size,
                rim_m: 0.04 * size,
            }
        })
        .collect()
}

/// The built-in terrain `name` on a planet of `radius_m`; generic terrains
/// put their scattered craters around `center` (unit direction).
pub fn terrain(name: &str, radius_m: f64, seed: u64, center: DVec3) -> Option<ProceduralTerrain> {
    let base = |amplitude_m: f64, palette: Palette| ProceduralTerrain {
        radius_m,
        seed,
        largest_wavelength_m: 200_000.0,
        amplitude_m,
        gain: 0.6,
        finest_m: 0.25,
        craters: Vec::new(),
        crater_field: None,
        rocks: None,
        mounds: Vec::new(),
        base_elevation_m: 0.0,
        palette,
        elevation: None,
        colour: None,
    };
    Some(match name {
        // Gale crater (154 km, ~3 km deep here) with Aeolis Mons (Mount
        // Sharp, ~5 km above the floor) south-east of Curiosity's landing site.
        "gale" => {
            let gale = direction(-5.4, 137.8);
            let mut t = base(400.0, MARS_PALETTE);
            t.crater_field = Some(MARS_CRATER_FIELD);
            t.rocks = Some(MARS_ROCKS);
            // Curiosity's landing site is 4.5 km below the datum (MOLA).
            t.base_elevation_m = -3600.0;
            t.craters.push(Crater {
                center: gale,
                radius_m: 77_000.0,
                depth_m: 3000.0,
                rim_m: 800.0,
            });
            t.mounds.push(Mound {
                center: direction(-5.08, 137.85),
                sigma_m: 17_000.0,
                height_m: 5000.0,
                // Aeolis Mons is layered sediment: benches every ~150 m.
                layer_m: 150.0,
            });
            t.craters.extend(scattered_craters(
                gale,
                radius_m,
                250_000.0,
                60,
                seed ^ 0x6a1e,
            ));
            t
        }
        // Jezero crater (45 km), Perseverance's landing site near its
        // western rim, in the Isidis plains.
        "jezero" => {
            let jezero = direction(18.38, 77.58);
            let mut t = base(300.0, MARS_PALETTE);
            t.crater_field = Some(MARS_CRATER_FIELD);
            t.rocks = Some(MARS_ROCKS);
            // Perseverance's landing site is 2.6 km below the datum (MOLA).
            t.base_elevation_m = -2000.0;
            t.craters.push(Crater {
                center: jezero,
                radius_m: 22_500.0,
                depth_m: 600.0,
                rim_m: 250.0,
            });
            t.craters.extend(scattered_craters(
                jezero,
                radius_m,
                200_000.0,
                50,
                seed ^ 0x1e2e,
            ));
            t
        }
        // Ares Vallis, Pathfinder's site: a flood plain 3.7 km below the
        // datum (MOLA), gently rolling, with scattered craters.
        "ares-vallis" => {
            let site = direction(19.13, 326.78);
            let mut t = base(250.0, MARS_PALETTE);
            t.crater_field = Some(MARS_CRATER_FIELD);
            t.rocks = Some(MARS_ROCKS);
            t.base_elevation_m = -3700.0;
            t.craters.extend(scattered_craters(
                site,
                radius_m,
                150_000.0,
                40,
                seed ^ 0xa7e5,
            ));
            t
        }
        "mars" => {
            let mut t = base(900.0, MARS_PALETTE);
            t.crater_field = Some(MARS_CRATER_FIELD);
            t.rocks = Some(MARS_ROCKS);
            t.craters
                .extend(scattered_craters(center, radius_m, 400_000.0, 80, seed));
            t
        }
        // Alpine relief: rolling ground and three massifs, snow above 2.8 km.
        "earth-alps" => {
            let mut t = base(
                700.0,
                Palette {
                    low: [0.10, 0.13, 0.05],
                    high: [0.22, 0.20, 0.18],
                    snow: Some(([0.80, 0.82, 0.86], 2800.0)),
                    dark: None,
                },
            );
            // Alpine valleys lie ~1 km above sea level.
            t.base_elevation_m = 1000.0;
            for (lat, lon, h) in [
                (45.9, 7.0, 3300.0),
                (45.95, 7.25, 2800.0),
                (45.75, 6.85, 2500.0),
            ] {
                t.mounds.push(Mound {
                    center: direction(lat, lon),
                    sigma_m: 6000.0,
                    height_m: h,
                    layer_m: 0.0,
                });
            }
            t
        }
        _ => return None,
    })
}
