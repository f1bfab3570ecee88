//! The recipe: a cached model equals a fresh one, a cancel stops the chain
//! and stores nothing, and each input's error names it.

use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::{PrecomputeSettings, Stage};
use aresky_atmosphere::tables::TableResolution;
use aresky_model::{AtmosphereRecipe, CacheMode, Device, Error, Field, Source, Wavelengths};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Small tables, two orders, on the CPU, in `root`.
fn small(name: &str, root: &std::path::Path) -> AtmosphereRecipe {
    AtmosphereRecipe {
        settings: PrecomputeSettings {
            resolution: TableResolution::small(),
            ..PrecomputeSettings::with_orders(2)
        },
        device: Device::Cpu,
        cache_root: Some(root.to_path_buf()),
        ..AtmosphereRecipe::named(name)
    }
}

fn quiet(_: Stage) {}

fn entries(root: &std::path::Path) -> usize {
    std::fs::read_dir(root).map(|d| d.count()).unwrap_or(0)
}

#[test]
fn a_cached_model_equals_a_fresh_one() {
    let root = tempfile::tempdir().unwrap();
    let recipe = small("mars-collienne", root.path());
    let first = recipe.build(&quiet).unwrap();
    let computed = first.computed.as_ref().expect("an empty cache computes");
    assert_eq!((computed.groups, computed.of), (1, 1));
    assert_eq!(computed.reason, "not in cache");
    assert_eq!(computed.order_contributions.len(), 2, "{computed}");
    let second = recipe.build(&quiet).unwrap();
    assert!(second.computed.is_none(), "the second build loads");
    let fresh = AtmosphereRecipe {
        cache: CacheMode::Off,
        ..recipe.clone()
    }
    .build(&quiet)
    .unwrap();
    assert!(fresh.computed.is_some());
    assert_eq!(second.model.tables, fresh.model.tables);
    assert_eq!(first.model.tables, fresh.model.tables);
    assert_eq!(second.model.params, fresh.model.params);
    // The cache off stores nothing; refresh replaces the one entry.
    assert_eq!(entries(root.path()), 1);
    let refreshed = AtmosphereRecipe {
        cache: CacheMode::Refresh,
        ..recipe
    }
    .build(&quiet)
    .unwrap();
    assert_eq!(refreshed.computed.unwrap().reason, "cache disabled");
    assert_eq!(entries(root.path()), 1);
}

#[test]
fn a_cancel_stops_the_chain_and_stores_nothing() {
    let root = tempfile::tempdir().unwrap();
    let recipe = small("mars-collienne", root.path());
    let told = AtomicUsize::new(0);
    // Cancelled at the single scattering: the transmittance was computed.
    let cancel = |s: Stage| -> bool {
        told.fetch_add(1, Ordering::Relaxed);
        s != Stage::SingleScattering
    };
    struct Cancel<F>(F);
    impl<F: Fn(Stage) -> bool + Sync> aresky_atmosphere::precompute::Progress for Cancel<F> {
        fn stage(&self, stage: Stage) -> bool {
            (self.0)(stage)
        }
    }
    let e = recipe.build(&Cancel(cancel)).unwrap_err();
    assert!(e.is_cancelled(), "{e}");
    assert_eq!(told.load(Ordering::Relaxed), 2);
    assert!(!root.path().exists() || entries(root.path()) == 0);
    // Not cancelled, the same recipe builds.
    assert!(recipe.build(&Cancel(|_| true)).is_ok());
}

#[test]
fn the_dust_optical_depth_replaces_the_atmospheres_own() {
    let root = tempfile::tempdir().unwrap();
    let recipe = AtmosphereRecipe {
        dust_optical_depth: Some(1.5),
        ..small("mars-dusty", root.path())
    };
    let params = recipe.parameters().unwrap();
    assert_eq!(params.dust.as_ref().unwrap().optical_depth, 1.5);
    let own = preset("mars-dusty").unwrap();
    assert_eq!(params, own.with_dust_optical_depth(1.5));
    assert_ne!(own.dust.unwrap().optical_depth, 1.5);
}

/// Each input's error names the input, its value and the reason.
#[test]
fn errors_name_the_input() {
    let root = tempfile::tempdir().unwrap();
    let field = |recipe: AtmosphereRecipe| match recipe.resolve() {
        Err(Error::Field {
            field,
            value,
            reason,
        }) => (field, value, reason),
        other => panic!("expected a field error, got {other:?}"),
    };
    let no_dust = AtmosphereRecipe {
        dust_optical_depth: Some(1.0),
        ..small("earth-rgb", root.path())
    };
    let (f, v, why) = field(no_dust);
    assert_eq!((f, v.as_str()), (Field::DustOpticalDepth, "1"));
    assert!(why.contains("no [dust]"), "{why}");
    let absurd = AtmosphereRecipe {
        dust_optical_depth: Some(1e9),
        ..small("mars", root.path())
    };
    let (f, _, why) = field(absurd);
    assert_eq!(f, Field::DustOpticalDepth);
    assert!(why.contains("[0, 20]"), "{why}");
    let deep = AtmosphereRecipe {
        ground_elevation_m: Some(-1e6),
        ..small("mars", root.path())
    };
    let (f, v, why) = field(deep);
    assert_eq!((f, v.as_str()), (Field::GroundElevation, "-1000000"));
    assert!(why.contains("ground_elevation_m"), "{why}");
    let spectral = AtmosphereRecipe {
        wavelengths: Wavelengths::Spectral(6),
        ..small("mars-collienne", root.path())
    };
    let (f, v, why) = field(spectral);
    assert_eq!((f, v.as_str()), (Field::Wavelengths, "6"));
    assert!(why.contains("three wavelengths only"), "{why}");
    let missing = small("no-such-atmosphere.toml", root.path());
    let e = missing.resolve().unwrap_err().to_string();
    assert!(e.contains("no-such-atmosphere.toml"), "{e}");
    let nan_orders = AtmosphereRecipe {
        settings: PrecomputeSettings::with_orders(0),
        ..small("mars", root.path())
    };
    assert!(nan_orders.resolve().is_err());
}

/// The wavelengths: a spectral form's groups of three, the atmosphere's
/// own three, and the default by atmosphere.
#[test]
fn wavelengths_decide_the_groups() {
    let root = tempfile::tempdir().unwrap();
    let groups = |name: &str, w: Wavelengths| {
        let r = AtmosphereRecipe {
            wavelengths: w,
            ..small(name, root.path())
        }
        .resolve()
        .unwrap();
        (r.groups().len(), r.wavelength_count())
    };
    assert_eq!(groups("mars", Wavelengths::Spectral(6)), (2, Some(6)));
    assert_eq!(groups("mars", Wavelengths::Spectral(7)), (3, Some(7)));
    assert_eq!(groups("mars", Wavelengths::Own), (1, None));
    assert_eq!(groups("mars", Wavelengths::Default), (5, Some(15)));
    assert_eq!(groups("mars-collienne", Wavelengths::Default), (1, None));
    for text in ["rgb", "3", "96"] {
        let w: Wavelengths = text.parse().unwrap();
        assert_eq!(w.to_string(), text);
    }
    for bad in ["2", "97", "-3", "many"] {
        assert!(bad.parse::<Wavelengths>().is_err(), "{bad}");
    }
}

/// A spectral recipe's model is its groups folded; the ground raises
/// every group, the datum stays the atmosphere's.
#[test]
fn a_spectral_recipe_over_a_raised_ground() {
    let root = tempfile::tempdir().unwrap();
    let recipe = AtmosphereRecipe {
        wavelengths: Wavelengths::Spectral(6),
        ground_elevation_m: Some(-2000.0),
        ..small("mars", root.path())
    };
    let built = recipe.build(&quiet).unwrap();
    let spectral = built.spectral.as_ref().expect("spectral");
    assert_eq!(spectral.groups.len(), 2);
    assert_eq!(built.computed.as_ref().unwrap().of, 2);
    let datum = preset("mars").unwrap().bottom_radius_m;
    assert_eq!(built.model.datum_radius_m, datum);
    for g in &spectral.groups {
        assert_eq!(g.params.bottom_radius_m, datum - 2000.0);
    }
    assert_eq!(built.model.params.bottom_radius_m, datum - 2000.0);
    assert!(built.params.dust.is_some(), "params keep the dust");
    assert!(Source::Named("mars".into()).input_file().is_none());
    assert!(Source::Named("my.toml".into()).input_file().is_some());
}
