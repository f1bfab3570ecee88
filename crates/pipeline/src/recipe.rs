//! A scene's atmosphere as a recipe: the scene says which atmosphere, its
//! orders, its dust and its ground; the caller's template says how the
//! tables are made (sizes, wavelengths, device, cache).

use crate::Result;
use aresky_atmosphere::precompute::PrecomputeSettings;
use aresky_model::AtmosphereRecipe;
use aresky_scene::{Orders, Scene};

/// The recipe of `scene`'s atmosphere: its atmosphere, orders and dust
/// optical depth, with `template`'s table sizes, quadratures, wavelengths,
/// device and cache. With `site_datum_radius_m` (the atmosphere's bottom
/// radius, m) the tables start at the site's ground
/// ([`scene_ground_elevation_m`]; None where that is the datum), else at
/// the datum.
pub fn scene_recipe(
    scene: &Scene,
    template: &AtmosphereRecipe,
    site_datum_radius_m: Option<f64>,
) -> Result<AtmosphereRecipe> {
    let orders = match scene.orders {
        Orders::Auto => PrecomputeSettings::converged_orders(),
        Orders::Fixed(n) => PrecomputeSettings::with_orders(n),
    };
    let mut recipe = AtmosphereRecipe {
        dust_optical_depth: scene.dust_optical_depth,
        ground_elevation_m: None,
        settings: PrecomputeSettings {
            resolution: template.settings.resolution,
            density: template.settings.density,
            ..orders
        },
        ..AtmosphereRecipe {
            source: aresky_model::Source::Named(scene.atmosphere.clone()),
            ..template.clone()
        }
    };
    if let Some(datum) = site_datum_radius_m {
        let ground_m = scene_ground_elevation_m(scene, datum)?;
        recipe.ground_elevation_m = (ground_m != 0.0).then_some(ground_m);
    }
    Ok(recipe)
}

/// Where the tables of `scene` start, m above the datum: the file's
/// value, else found from its terrain on a planet of `datum_radius_m`
/// ([`Scene::ground_elevation_m`]; the terrain is only built then).
pub fn scene_ground_elevation_m(scene: &Scene, datum_radius_m: f64) -> Result<f64> {
    if let Some(h) = scene.ground_elevation_m {
        return Ok(h);
    }
    let site =
        aresky_scene::terrain::direction(scene.camera.latitude_deg, scene.camera.longitude_deg);
    let terrain = scene.terrain(datum_radius_m, site)?;
    Ok(scene.ground_elevation_m(&terrain))
}
