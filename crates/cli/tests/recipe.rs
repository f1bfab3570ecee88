//! The CLI maps its flags and a scene onto the same recipe
//! (`aresky_model::AtmosphereRecipe`): `aresky precompute`/`query` with a
//! scene's atmosphere, orders and ground make the tables `render` makes.

use aresky_cli::options::AtmosphereArgs;
use aresky_model::{CacheMode, Device, Source, Wavelengths};
use clap::Parser;

#[derive(Parser)]
struct Flags {
    #[command(flatten)]
    atmosphere: AtmosphereArgs,
}

fn flags(args: &[&str]) -> AtmosphereArgs {
    Flags::try_parse_from(std::iter::once("aresky").chain(args.iter().copied()))
        .unwrap()
        .atmosphere
}

#[test]
fn a_recipe_from_flags_equals_the_same_recipe_from_a_scene() {
    let mut scene = aresky_cli::render::load_scene("mars-noon").unwrap();
    assert_eq!(scene.dust_optical_depth, None, "flags cannot say a τ");
    scene.ground_elevation_m = Some(-4500.0);
    let orders = match scene.orders {
        aresky_scene::Orders::Auto => "auto".to_string(),
        aresky_scene::Orders::Fixed(n) => n.to_string(),
    };
    let f = flags(&[
        "--atmosphere",
        &scene.atmosphere,
        "--orders",
        &orders,
        "--ground-elevation-m",
        "-4500",
        "--resolution",
        "16,64,16,8",
        "--wavelengths",
        "9",
        "--precompute-device",
        "cpu",
        "--no-cache",
    ]);
    let from_flags = f.recipe().unwrap();
    let template = f
        .tables
        .recipe(Source::Named("ignored".into()), Default::default())
        .unwrap();
    let datum = aresky_atmosphere::params::presets::preset(&scene.atmosphere)
        .unwrap()
        .bottom_radius_m;
    let from_scene = aresky_pipeline::scene_recipe(&scene, &template, Some(datum)).unwrap();
    assert_eq!(from_flags, from_scene);
    assert_eq!(from_flags.wavelengths, Wavelengths::Spectral(9));
    assert_eq!(from_flags.device, Device::Cpu);
    assert_eq!(from_flags.cache, CacheMode::Refresh);
    assert_eq!(from_flags.settings.resolution.scattering_mu, 64);
    // Another ground is another recipe.
    scene.ground_elevation_m = Some(-4000.0);
    let other = aresky_pipeline::scene_recipe(&scene, &template, Some(datum)).unwrap();
    assert_ne!(from_flags, other);
}

#[test]
fn the_default_flags_are_the_default_recipe() {
    let f = flags(&["--atmosphere", "mars"]);
    let r = f.recipe().unwrap();
    assert_eq!(
        r,
        aresky_model::AtmosphereRecipe::named("mars"),
        "4 orders, default tables, default wavelengths, any device, the cache"
    );
}
