//! A scene's recipe: the scene's atmosphere, orders, dust and ground with
//! the template's tables.

use aresky_atmosphere::precompute::PrecomputeSettings;
use aresky_atmosphere::tables::TableResolution;
use aresky_model::{AtmosphereRecipe, CacheMode, Device, Source, Wavelengths};
use aresky_pipeline::{scene_ground_elevation_m, scene_recipe};
use aresky_scene::Scene;

fn template() -> AtmosphereRecipe {
    AtmosphereRecipe {
        wavelengths: Wavelengths::Own,
        settings: PrecomputeSettings {
            resolution: TableResolution::small(),
            ..PrecomputeSettings::with_orders(7)
        },
        device: Device::Cpu,
        cache: CacheMode::Off,
        ..AtmosphereRecipe::named("earth")
    }
}

#[test]
fn the_scene_says_what_the_template_says_how() {
    let mut scene = Scene::builtin("mars-dust-storm").unwrap();
    scene.ground_elevation_m = Some(-1500.0);
    let datum = aresky_atmosphere::params::presets::preset(&scene.atmosphere)
        .unwrap()
        .bottom_radius_m;
    let r = scene_recipe(&scene, &template(), Some(datum)).unwrap();
    assert_eq!(r.source, Source::Named(scene.atmosphere.clone()));
    assert_eq!(r.dust_optical_depth, scene.dust_optical_depth);
    assert_eq!(r.ground_elevation_m, Some(-1500.0));
    // The scene's orders, the template's tables, device, cache, wavelengths.
    let orders = match scene.orders {
        aresky_scene::Orders::Auto => PrecomputeSettings::converged_orders(),
        aresky_scene::Orders::Fixed(n) => PrecomputeSettings::with_orders(n),
    };
    assert_eq!(r.settings.scattering_orders, orders.scattering_orders);
    assert_eq!(r.settings.order_tolerance, orders.order_tolerance);
    assert_eq!(r.settings.resolution, TableResolution::small());
    assert_eq!(
        (r.device, r.cache, r.wavelengths),
        (Device::Cpu, CacheMode::Off, Wavelengths::Own)
    );
    // At the datum: no ground elevation.
    let at_datum = scene_recipe(&scene, &template(), None).unwrap();
    assert_eq!(at_datum.ground_elevation_m, None);
}

/// Without a ground elevation in the file, the site's ground is the
/// terrain's under the camera; a scene at the datum has none.
#[test]
fn the_ground_is_found_from_the_terrain() {
    let scene = Scene::builtin("mars-sunset-gale-sol956").unwrap();
    let radius = aresky_atmosphere::params::presets::preset(&scene.atmosphere)
        .unwrap()
        .bottom_radius_m;
    let h = scene_ground_elevation_m(&scene, radius).unwrap();
    let r = scene_recipe(&scene, &template(), Some(radius)).unwrap();
    assert_eq!(r.ground_elevation_m, (h != 0.0).then_some(h));
    assert!(
        h < -1000.0,
        "Gale's floor lies kilometres below the datum: {h}"
    );
}
