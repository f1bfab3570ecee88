//! Atmosphere files and presets: round trips, shipped files, bad input.

use aresky_atmosphere::params::file::{
    load_atmosphere_file, parse_atmosphere_toml, to_toml_string,
};
use aresky_atmosphere::params::presets::{preset, preset_or_file, PRESET_NAMES};
use aresky_atmosphere::precompute::PrecomputeSettings;
use aresky_atmosphere::tables::TableResolution;
use std::path::PathBuf;

fn shipped(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../atmospheres")
        .join(format!("{name}.toml"))
}

#[test]
fn shipped_files_load_to_the_presets() {
    for name in PRESET_NAMES {
        let file = load_atmosphere_file(&shipped(name)).unwrap();
        assert_eq!(
            file,
            preset(name).unwrap(),
            "atmospheres/{name}.toml differs from the preset"
        );
    }
}

#[test]
fn toml_round_trip_is_exact() {
    for name in PRESET_NAMES {
        let p = preset(name).unwrap();
        let back = parse_atmosphere_toml(&to_toml_string(&p), name).unwrap();
        assert_eq!(back, p);
    }
}

#[test]
fn earth_preset_has_the_reference_values() {
    let p = preset("earth").unwrap();
    let o = p.absorption.as_ref().unwrap();
    // Ozone absorption (reference facts): (0.650, 1.881, 0.085)e-6 m⁻¹.
    for (got, want) in o
        .extinction_per_m
        .to_array()
        .iter()
        .zip([0.650e-6, 1.881e-6, 0.085e-6])
    {
        assert!((got / want - 1.0).abs() < 0.01, "{got} vs {want}");
    }
    // Ozone tent: 0 below 10 km, 1 at 25 km, 0 at 40 km.
    for (h, want) in [
        (5e3, 0.0),
        (10e3, 0.0),
        (17.5e3, 0.5),
        (25e3, 1.0),
        (32.5e3, 0.5),
        (40e3, 0.0),
        (50e3, 0.0),
    ] {
        assert!((o.density.density(h) - want).abs() < 1e-4, "ozone at {h} m");
    }
    let m = p.mie.as_ref().unwrap();
    assert!((m.extinction_per_m.x - 4.44e-6).abs() < 1e-9);
    assert!((m.scattering_per_m.x / m.extinction_per_m.x - 0.9).abs() < 1e-12);
}

#[test]
fn mars_collienne_has_the_papers_coefficients() {
    let p = preset("mars-collienne").unwrap();
    assert_eq!(p.wavelengths_nm.to_array(), [680.0, 510.0, 440.0]);
    let r = p.rayleigh.as_ref().unwrap();
    // Eq. (11): (19.918, 13.57, 5.75)e-3 km⁻¹ — more scattering in the red.
    assert_eq!(
        r.scattering_per_m.to_array(),
        [19.918e-6, 13.57e-6, 5.75e-6]
    );
    assert!((r.density.density(11_000.0) - (-1.0f64).exp()).abs() < 1e-12);
    assert_eq!(p.top_radius_m - p.bottom_radius_m, 80_000.0);
}

const GOOD: &str = r#"
name = "t"
bottom_radius = 6360000.0
top_radius = 6420000.0
wavelengths = [680.0, 550.0, 440.0]
solar_irradiance = [1.5, 1.5, 1.5]
sun_angular_radius = 0.004675
max_sun_zenith_angle = 120.0
ground_albedo = [0.1, 0.1, 0.1]

[rayleigh]
scattering = [5.802e-6, 13.558e-6, 33.1e-6]
density = [{ exp_term = 1.0, exp_scale = -1.25e-4 }]

[mie]
scattering = [3.996e-6, 3.996e-6, 3.996e-6]
extinction = [4.44e-6, 4.44e-6, 4.44e-6]
phase = { model = "cornette-shanks", g = 0.8 }
density = [{ exp_term = 1.0, exp_scale = -8.3333e-4 }]
"#;

fn err(text: &str) -> String {
    parse_atmosphere_toml(text, "test.toml")
        .unwrap_err()
        .to_string()
}

#[test]
fn the_issue_example_parses() {
    let p = parse_atmosphere_toml(GOOD, "good").unwrap();
    assert!(p.absorption.is_none());
    let per_channel = GOOD.replace("g = 0.8", "g = [0.7, 0.75, 0.8]");
    let p = parse_atmosphere_toml(&per_channel, "pc").unwrap();
    assert!(!p.mie.unwrap().phase.is_channel_independent());
    let hg = GOOD.replace("cornette-shanks", "henyey-greenstein");
    assert_eq!(
        parse_atmosphere_toml(&hg, "hg")
            .unwrap()
            .mie
            .unwrap()
            .phase
            .model_name(),
        "henyey-greenstein"
    );
}

/// The issue's example: `phase = { model = "two-term-henyey-greenstein",
/// g1 = 0.8, g2 = -0.3, alpha = 0.9 }`, each key one number or one per
/// channel; it survives the round trip through TOML, and bad values are
/// named.
#[test]
fn the_two_term_henyey_greenstein_phase_parses() {
    let two = GOOD.replace(
        r#"phase = { model = "cornette-shanks", g = 0.8 }"#,
        r#"phase = { model = "two-term-henyey-greenstein", g1 = 0.8, g2 = -0.3, alpha = [0.9, 0.85, 0.8] }"#,
    );
    assert_ne!(two, GOOD, "the example's phase line");
    let p = parse_atmosphere_toml(&two, "two").unwrap();
    let phase = &p.mie.as_ref().unwrap().phase;
    assert_eq!(phase.model_name(), "two-term-henyey-greenstein");
    assert!(!phase.is_channel_independent());
    let v = phase.evaluate(-1.0);
    let want = |a: f64| {
        aresky_atmosphere::physics::phase::two_term_henyey_greenstein_phase(0.8, -0.3, a, -1.0)
    };
    assert_eq!(v.to_array(), [want(0.9), want(0.85), want(0.8)]);
    let back = parse_atmosphere_toml(&to_toml_string(&p), "back").unwrap();
    assert_eq!(back, p);
    for (bad, field) in [
        ("alpha = [0.9, 0.85, 0.8]", "alpha = 1.5"),
        ("g1 = 0.8", "g1 = 1.0"),
        ("g2 = -0.3", "g2 = -1.2"),
    ] {
        let text = two.replace(bad, field);
        let key = field.split(' ').next().unwrap();
        let e = err(&text);
        assert!(e.contains(&format!("mie.phase.{key}")), "{e}");
    }
    let missing = two.replace("g2 = -0.3, ", "");
    assert!(err(&missing).contains("g2"), "{}", err(&missing));
}

#[test]
fn bad_files_name_the_field_and_the_reason() {
    let cases: Vec<(String, &[&str])> = vec![
        (
            GOOD.replace("name = \"t\"", "name = \"t\"\ncolour = 3"),
            &["colour"],
        ),
        (
            GOOD.replace("[5.802e-6, 13.558e-6, 33.1e-6]", "[5.802e-6, 13.558e-6]"),
            &["rayleigh.scattering", "expected 3 values"],
        ),
        (
            GOOD.replace("[5.802e-6, 13.558e-6, 33.1e-6]", "[5.802e-6, nan, 33.1e-6]"),
            &["rayleigh.scattering[1]", "finite"],
        ),
        (
            GOOD.replace(
                "[5.802e-6, 13.558e-6, 33.1e-6]",
                "[5.802e-6, -1e-6, 33.1e-6]",
            ),
            &["rayleigh.scattering[1]", "≥ 0"],
        ),
        (
            GOOD.replace("top_radius = 6420000.0", "top_radius = 6360000.0"),
            &["top_radius", "greater than bottom_radius"],
        ),
        (
            GOOD.replace("g = 0.8", "g = 1.0"),
            &["mie.phase.g", "(−1, 1)"],
        ),
        (
            GOOD.replace(
                "max_sun_zenith_angle = 120.0",
                "max_sun_zenith_angle = 80.0",
            ),
            &["max_sun_zenith_angle", "(90, 180]"],
        ),
        (
            GOOD.replace(
                "max_sun_zenith_angle = 120.0",
                "max_sun_zenith_angle = 190.0",
            ),
            &["max_sun_zenith_angle"],
        ),
        (
            GOOD.replace(
                "extinction = [4.44e-6, 4.44e-6, 4.44e-6]",
                "extinction = [1e-6, 4.44e-6, 4.44e-6]",
            ),
            &["mie.extinction[0]", "albedo > 1"],
        ),
        (
            GOOD.replace(
                "ground_albedo = [0.1, 0.1, 0.1]",
                "ground_albedo = [0.1, 1.1, 0.1]",
            ),
            &["ground_albedo"],
        ),
        (
            GOOD.replace("sun_angular_radius = 0.004675\n", ""),
            &["sun_angular_radius"],
        ),
        (
            GOOD.replace(
                "density = [{ exp_term = 1.0, exp_scale = -1.25e-4 }]",
                "density = []",
            ),
            &["rayleigh.density", "at least one layer"],
        ),
        (
            GOOD.replace(
                "exp_scale = -1.25e-4 }",
                "exp_scale = -1.25e-4, height = 3 }",
            ),
            &["height"],
        ),
        (
            GOOD.replace("cornette-shanks", "rayleigh-ish"),
            &["rayleigh-ish"],
        ),
        (
            GOOD.replace("bottom_radius = 6360000.0", "bottom_radius = -5.0"),
            &["bottom_radius", "must lie in [1e3, 1e9] metres"],
        ),
        ("name = ".to_string(), &["test.toml"]),
    ];
    for (text, needles) in cases {
        let e = err(&text);
        assert!(
            e.starts_with("test.toml"),
            "error does not name the file: {e}"
        );
        for n in needles {
            assert!(e.contains(n), "error `{e}` lacks `{n}`");
        }
    }
}

#[test]
fn unknown_atmosphere_argument_lists_the_presets() {
    let e = preset_or_file("venus").unwrap_err().to_string();
    assert!(e.contains("earth") && e.contains("mars-collienne"), "{e}");
    let e = preset_or_file("/no/such/file.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("/no/such/file.toml"), "{e}");
}

#[test]
fn bad_resolutions_and_settings_are_refused() {
    let base = TableResolution::default();
    let r = TableResolution {
        scattering_mu: 0,
        ..base
    };
    assert!(r
        .validate()
        .unwrap_err()
        .to_string()
        .contains("scattering_mu"));
    let r = TableResolution {
        scattering_mu: 63,
        ..base
    };
    assert!(r.validate().unwrap_err().to_string().contains("even"));
    let r = TableResolution {
        scattering_r: 256,
        scattering_mu: 1024,
        ..base
    };
    let e = r.validate().unwrap_err().to_string();
    assert!(e.contains("exceeds the limit"), "{e}");
    let s = PrecomputeSettings {
        scattering_orders: 0,
        ..Default::default()
    };
    assert!(s.validate().unwrap_err().to_string().contains("orders"));
    let mut s = PrecomputeSettings::default();
    s.density.azimuth = 31;
    assert!(s
        .validate()
        .unwrap_err()
        .to_string()
        .contains("density.azimuth"));
}
