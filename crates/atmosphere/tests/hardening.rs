//! Issue 12's cases in the atmosphere core: parameter ranges, table sizes,
//! thin shells, non-finite tables, total evaluation, the query protocol and
//! safe output writing.

use aresky_atmosphere::evaluate::query::{answer, answer_line, MAX_POSITION_M};
use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::io::output::{
    classify, remove_stale_temporaries, write_output, OutputKind, OutputSet,
};
use aresky_atmosphere::params::file::parse_atmosphere_toml;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::quadrature::{RayQuadrature, Segment};
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_atmosphere::tables::TableResolution;
use glam::DVec3;
use proptest::prelude::*;
use serde_json::{json, Map, Value};
use std::sync::OnceLock;

fn small_model() -> &'static AtmosphereModel {
    static M: OnceLock<AtmosphereModel> = OnceLock::new();
    M.get_or_init(|| {
        let p = preset("mars-collienne").unwrap();
        let s = PrecomputeSettings {
            resolution: TableResolution::small(),
            ..PrecomputeSettings::with_orders(2)
        };
        AtmosphereModel::new(p.clone(), precompute(&p, &s, &|_| {}).unwrap())
    })
}

const MARS_COLLIENNE: &str = include_str!("../../../atmospheres/mars-collienne.toml");

/// The mars-collienne file with `key = value` lines replaced.
fn edited(replacements: &[(&str, &str)]) -> String {
    MARS_COLLIENNE
        .lines()
        .map(|l| {
            for (key, value) in replacements {
                if l.starts_with(&format!("{key} =")) {
                    return format!("{key} = {value}");
                }
            }
            l.to_string()
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn parse_error(replacements: &[(&str, &str)]) -> String {
    match parse_atmosphere_toml(&edited(replacements), "x.toml") {
        Ok(_) => panic!("{replacements:?} was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn out_of_range_parameters_are_refused_naming_the_key() {
    let r = 3389500.0;
    for (edit, key) in [
        (
            vec![("bottom_radius", "1e300"), ("top_radius", "2e300")],
            "bottom_radius",
        ),
        (vec![("top_radius", "1e300")], "top_radius"),
        (
            vec![("bottom_radius", "500.0"), ("top_radius", "600.0")],
            "bottom_radius",
        ),
        (
            vec![("top_radius", &format!("{}", r + 0.001))],
            "top_radius",
        ),
        (vec![("top_radius", &format!("{}", 2.5 * r))], "top_radius"),
        (
            vec![("solar_irradiance", "[1e300, 1.0, 1.0]")],
            "solar_irradiance[0]",
        ),
        (
            vec![("solar_irradiance", "[1.0, 2e6, 1.0]")],
            "solar_irradiance[1]",
        ),
    ] {
        let e = parse_error(&edit);
        assert!(e.contains(key), "{edit:?}: {e}");
    }
    // Coefficients live in tables: edit their text directly.
    let rayleigh = MARS_COLLIENNE.replace(
        "scattering = [1.9918e-5, 1.357e-5, 5.75e-6]",
        "scattering = [1e300, 1.357e-5, 5.75e-6]",
    );
    assert_ne!(rayleigh, MARS_COLLIENNE);
    let e = parse_atmosphere_toml(&rayleigh, "x.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("rayleigh.scattering[0]") && e.contains("1e0"),
        "{e}"
    );
    // The edge values themselves are accepted.
    parse_atmosphere_toml(&edited(&[("top_radius", &format!("{}", r + 1.0))]), "x").unwrap();
    parse_atmosphere_toml(&edited(&[("top_radius", &format!("{}", 2.0 * r))]), "x").unwrap();
}

#[test]
fn dust_too_thick_for_the_coefficient_limit_is_refused() {
    let p = preset("mars").unwrap().with_dust_optical_depth(1e9);
    let e = aresky_atmosphere::params::file::validate_parameters(&p).unwrap_err();
    assert!(
        e.to_string().contains("mars: dust.optical_depth") && e.to_string().contains("[0, 20]"),
        "{e}"
    );
    // The largest accepted τ passes.
    let storm = preset("mars").unwrap().with_dust_optical_depth(20.0);
    aresky_atmosphere::params::file::validate_parameters(&storm).unwrap();
}

#[test]
fn absurd_resolutions_are_errors_not_aborts() {
    let huge = TableResolution {
        scattering_r: 65536,
        scattering_mu: 65536,
        scattering_mu_s: 65536,
        scattering_nu: 65536,
        ..TableResolution::default()
    };
    let e = huge.validate().unwrap_err().to_string();
    assert!(e.contains("too large"), "{e}");
    // Each axis is bounded alone: 65536 radii with 32 texels in all
    // passed the texel limit and ran for minutes.
    let max = aresky_atmosphere::tables::MAX_SCATTERING_AXES;
    let names = [
        "scattering_r",
        "scattering_mu",
        "scattering_mu_s",
        "scattering_nu",
    ];
    for axis in 0..4 {
        let mut dims = [2, 4, 2, 2];
        dims[axis] = 65536;
        let one_long = TableResolution {
            scattering_r: dims[0],
            scattering_mu: dims[1],
            scattering_mu_s: dims[2],
            scattering_nu: dims[3],
            ..TableResolution::default()
        };
        let e = one_long.validate().unwrap_err().to_string();
        assert!(
            e.contains(names[axis]) && e.contains(&format!("at most {}", max[axis])),
            "{e}"
        );
        // The largest axis alone is accepted.
        dims[axis] = max[axis];
        let at_max = TableResolution {
            scattering_r: dims[0],
            scattering_mu: dims[1],
            scattering_mu_s: dims[2],
            scattering_nu: dims[3],
            ..TableResolution::default()
        };
        at_max.validate().unwrap();
    }
    // Every axis at its largest is refused by the product.
    let all_max = TableResolution {
        scattering_r: max[0],
        scattering_mu: max[1],
        scattering_mu_s: max[2],
        scattering_nu: max[3],
        ..TableResolution::default()
    };
    let e = all_max.validate().unwrap_err().to_string();
    assert!(e.contains("exceeds the limit"), "{e}");
    assert_eq!(huge.precompute_bytes(), None);
    let p = preset("earth").unwrap();
    let s = PrecomputeSettings {
        resolution: huge,
        ..PrecomputeSettings::with_orders(1)
    };
    assert!(precompute(&p, &s, &|_| {}).is_err());
    // The memory check refuses what the machine cannot hold.
    let e = aresky_atmosphere::memory::check("x", Some(u64::MAX)).unwrap_err();
    assert!(e.to_string().contains("GiB"), "{e}");
    assert!(aresky_atmosphere::memory::check("x", None).is_err());
}

/// Pieces of the longest ray in the shell: horizontal at the ground.
fn pieces_of_horizontal_ray(top_above_ground_m: f64) -> usize {
    let text = edited(&[("top_radius", &format!("{}", 3389500.0 + top_above_ground_m))]);
    let p = parse_atmosphere_toml(&text, "thin").unwrap();
    let q = RayQuadrature::new(&p, 4);
    let shell = p.shell();
    let d = shell.distance_to_top_boundary(shell.bottom_radius_m, 0.0);
    let mut segs: Vec<Segment> = Vec::new();
    q.segments(shell.bottom_radius_m, 0.0, d, &mut segs);
    segs.len()
}

#[test]
fn a_thin_shell_costs_no_more_than_a_thick_one() {
    // 137 s for a 1 m atmosphere before: 1300 pieces per horizontal ray.
    let thick = pieces_of_horizontal_ray(80_000.0);
    for t in [1.0, 10.0, 1000.0] {
        let thin = pieces_of_horizontal_ray(t);
        assert!(
            thin <= thick + 16,
            "{t} m shell: {thin} pieces vs {thick} for 80 km"
        );
    }
    // And the tables of a 1 m shell are finite, with transmittance ≈ 1.
    let p = parse_atmosphere_toml(&edited(&[("top_radius", "3389501.0")]), "thin").unwrap();
    let s = PrecomputeSettings {
        resolution: TableResolution::small(),
        ..PrecomputeSettings::with_orders(2)
    };
    let tables = precompute(&p, &s, &|_| {}).unwrap();
    let m = AtmosphereModel::new(p, tables);
    let t = m.transmittance_to_top(3389500.0, 1.0);
    assert!((t - DVec3::ONE).abs().max_element() < 1e-4, "{t}");
}

#[test]
fn non_finite_tables_are_caught() {
    let mut tables = small_model().tables.clone();
    tables.check_finite().unwrap();
    tables.scattering.data[17] = f32::NAN;
    let e = tables.check_finite().unwrap_err().to_string();
    assert!(
        e.contains("tables.scattering") && e.contains("index 17"),
        "{e}"
    );
    tables.scattering.data[17] = 0.0;
    tables.irradiance.data[3] = f32::INFINITY;
    assert!(tables
        .check_finite()
        .unwrap_err()
        .to_string()
        .contains("irradiance"));
}

fn ask(q: Value) -> Result<Map<String, Value>, String> {
    answer(small_model(), q.as_object().unwrap())
}

fn vec3(v: &Value) -> DVec3 {
    let a = v.as_array().unwrap();
    DVec3::new(
        a[0].as_f64().unwrap(),
        a[1].as_f64().unwrap(),
        a[2].as_f64().unwrap(),
    )
}

#[test]
fn far_points_are_too_large_and_far_cameras_see_the_planet() {
    let r = small_model().params.bottom_radius_m;
    // Case 9: a point 1e155 m away once indexed past the end of a table.
    let e =
        ask(json!({"kind":"sky_to_point","camera":[0,0,r+2.0],"point":[0,1e155,r],"sun":[0,0,1]}))
            .unwrap_err();
    assert!(e.contains("`point` is too large"), "{e}");
    let e =
        ask(json!({"kind":"sky","camera":[1e200,0,0],"view":[-1,0,0],"sun":[0,0,1]})).unwrap_err();
    assert!(e.contains("too large"), "{e}");
    // Case 17: a camera 1e25 m out reported transmittance 1 looking at
    // the planet; now refused, and up to the limit the planet is seen.
    let e =
        ask(json!({"kind":"sky","camera":[0,0,1e25],"view":[0,0,-1],"sun":[1,0,0]})).unwrap_err();
    assert!(e.contains("too large"), "{e}");
    let near =
        ask(json!({"kind":"sky","camera":[0,r * 0.5, r * 3.0],"view":[0,0,-1],"sun":[1,0,1]}))
            .unwrap();
    for z in [1e9, 1e11, 0.99 * MAX_POSITION_M] {
        let far = ask(json!({"kind":"sky","camera":[0,r * 0.5,z],"view":[0,0,-1],"sun":[1,0,1]}))
            .unwrap();
        assert_eq!(vec3(&far["transmittance"]), DVec3::ZERO, "camera at {z} m");
        let (a, b) = (vec3(&far["radiance"]), vec3(&near["radiance"]));
        assert!(
            ((a - b).abs() / b).max_element() < 1e-6,
            "camera at {z} m: {a} vs {b}"
        );
        let beside =
            ask(json!({"kind":"sky","camera":[0,r * 1.1,z],"view":[0,0,-1],"sun":[1,0,1]}))
                .unwrap();
        assert_eq!(
            vec3(&beside["transmittance"]),
            DVec3::ONE,
            "beside the planet from {z} m"
        );
    }
    // A direction of any size is a direction.
    let big = ask(
        json!({"kind":"sky","camera":[0,0,r+10.0],"view":[1e200,0,1e200],"sun":[0,1e-300,1e-300]}),
    )
    .unwrap();
    let unit =
        ask(json!({"kind":"sky","camera":[0,0,r+10.0],"view":[1,0,1],"sun":[0,1,1]})).unwrap();
    assert_eq!(big, unit);
}

#[test]
fn invalid_utf8_and_blank_lines() {
    let m = small_model();
    let (v, failed) = answer_line(m, b"\xff\xfe{\"id\":2}", 4).unwrap();
    assert!(failed);
    assert!(
        v["error"]
            .as_str()
            .unwrap()
            .starts_with("line 4: not valid UTF-8"),
        "{v}"
    );
    assert!(answer_line(m, b"   ", 5).is_none());
    let (v, failed) = answer_line(m, br#"{"id":"a","kind":"solar_radiance"}"#, 6).unwrap();
    assert!(!failed && v["id"] == "a", "{v}");
}

/// A position anywhere from the centre to past the limit, with extremes.
fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        -4e6..4e6f64,
        -1e13..1e13f64,
        Just(0.0),
        Just(3389500.0),
        Just(3469500.0),
        Just(-3389500.0),
        Just(1e-300),
        Just(MAX_POSITION_M),
    ]
}

fn position() -> impl Strategy<Value = [f64; 3]> {
    [coordinate(), coordinate(), coordinate()]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Every evaluation is total: finite numbers in, finite numbers out or
    /// an error for that line, never null and never a panic.
    #[test]
    fn every_query_is_finite_or_an_error(a in position(), b in position(), c in position(), kind in 0usize..5) {
        let q = match kind {
            0 => json!({"kind":"sky","camera":a,"view":b,"sun":c}),
            1 => json!({"kind":"sky_to_point","camera":a,"point":b,"sun":c}),
            2 => json!({"kind":"irradiance","point":a,"normal":b,"sun":c}),
            3 => json!({"kind":"transmittance","from":a,"to":b}),
            _ => json!({"kind":"transmittance_to_top","r":a[0].abs(),"mu":(b[0] / 1e13).clamp(-1.0, 1.0)}),
        };
        let line = q.to_string();
        let (v, _) = answer_line(small_model(), line.as_bytes(), 1).unwrap();
        let text = v.to_string();
        prop_assert!(!text.contains("null") || v["id"].is_null() && text.matches("null").count() == 1, "{text}");
        if v.get("error").is_none() {
            for (k, x) in v.as_object().unwrap() {
                if let Some(arr) = x.as_array() {
                    for e in arr {
                        prop_assert!(e.as_f64().is_some_and(f64::is_finite), "{k}: {text}");
                    }
                }
            }
        }
    }
}

#[test]
fn outputs_write_through_devices_and_fifos_and_replace_files() {
    let dir = tempfile::tempdir().unwrap();
    // /dev/null is written through and stays a device.
    assert!(matches!(
        classify(std::path::Path::new("/dev/null")).unwrap(),
        OutputKind::WriteThrough { .. }
    ));
    write_output(std::path::Path::new("/dev/null"), b"png bytes").unwrap();
    use std::os::unix::fs::FileTypeExt;
    let is_char = |p: &str| std::fs::metadata(p).unwrap().file_type().is_char_device();
    assert!(is_char("/dev/null"));
    // /dev/full fails, and stays a device.
    let e = write_output(std::path::Path::new("/dev/full"), b"x").unwrap_err();
    assert!(e.to_string().contains("/dev/full"), "{e}");
    assert!(is_char("/dev/full"));
    // A symlink to a regular file: the target is replaced, the link kept.
    let target = dir.path().join("real.png");
    std::fs::write(&target, b"old").unwrap();
    let link = dir.path().join("link.png");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    write_output(&link, b"new").unwrap();
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(std::fs::read(&target).unwrap(), b"new");
    // A symlink to /dev/null is written through.
    let null_link = dir.path().join("null.png");
    std::os::unix::fs::symlink("/dev/null", &null_link).unwrap();
    write_output(&null_link, b"x").unwrap();
    assert!(is_char("/dev/null"));
    // A dangling symlink, a folder and a missing folder are refused.
    let dangling = dir.path().join("dangling.png");
    std::os::unix::fs::symlink(dir.path().join("nowhere"), &dangling).unwrap();
    assert!(write_output(&dangling, b"x").is_err());
    assert!(write_output(dir.path(), b"x").is_err());
    assert!(write_output(&dir.path().join("no/such.png"), b"x").is_err());
    // Nothing but the files asked for is left.
    let mut names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names, ["dangling.png", "link.png", "null.png", "real.png"]);
}

#[test]
fn a_fifo_is_written_through() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("out.png");
    let status = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(status.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    write_output(&fifo, b"through the pipe").unwrap();
    assert_eq!(reader.join().unwrap(), b"through the pipe");
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::symlink_metadata(&fifo)
        .unwrap()
        .file_type()
        .is_fifo());
}

#[test]
fn an_output_set_is_all_or_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.png");
    let b = dir.path().join("b.exr");
    // The second output fails: the first is not left behind.
    let mut set = OutputSet::default();
    set.stage(&a, b"a").unwrap();
    set.stage(&b, b"b").unwrap();
    set.stage(std::path::Path::new("/dev/full"), b"c").unwrap();
    assert!(set.commit().is_err());
    assert!(!a.exists() && !b.exists());
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "temporaries removed"
    );
    // A set dropped uncommitted leaves nothing.
    let mut set = OutputSet::default();
    set.stage(&a, b"a").unwrap();
    drop(set);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    // The same file twice is refused.
    let mut set = OutputSet::default();
    set.stage(&a, b"a").unwrap();
    let e = set
        .stage(&dir.path().join(".").join("a.png"), b"again")
        .unwrap_err();
    assert!(e.to_string().contains("two outputs"), "{e}");
    drop(set);
    // All succeed: all are in place.
    let mut set = OutputSet::default();
    set.stage(&a, b"a").unwrap();
    set.stage(&b, b"b").unwrap();
    set.stage(std::path::Path::new("/dev/null"), b"c").unwrap();
    set.commit().unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), b"a");
    assert_eq!(std::fs::read(&b).unwrap(), b"b");
}

#[test]
fn stale_temporaries_of_dead_processes_are_removed() {
    let dir = tempfile::tempdir().unwrap();
    // pid_max is at most 2^22: this process cannot exist.
    let dead = dir.path().join(".0123abcd.tmp4999999");
    std::fs::create_dir(&dead).unwrap();
    std::fs::write(dead.join("scattering.npy"), b"half").unwrap();
    let dead_file = dir.path().join(".out.png.tmp-4999998");
    std::fs::write(&dead_file, b"half").unwrap();
    // Our own and a live process's (pid 1) are kept, and so are entries.
    let mine = dir
        .path()
        .join(format!(".0123abcd.tmp{}", std::process::id()));
    std::fs::create_dir(&mine).unwrap();
    let live = dir.path().join(".0123abcd.tmp1");
    std::fs::create_dir(&live).unwrap();
    let entry = dir.path().join("0123abcd");
    std::fs::create_dir(&entry).unwrap();
    assert_eq!(remove_stale_temporaries(dir.path()), 2);
    assert!(!dead.exists() && !dead_file.exists());
    assert!(mine.exists() && live.exists() && entry.exists());
}

#[test]
fn the_cache_cleans_up_after_killed_runs() {
    let dir = tempfile::tempdir().unwrap();
    let dead = dir.path().join(".feedface.tmp4999997");
    std::fs::create_dir(&dead).unwrap();
    let p = preset("mars-collienne").unwrap();
    let s = PrecomputeSettings {
        resolution: TableResolution::small(),
        ..PrecomputeSettings::with_orders(1)
    };
    aresky_atmosphere::io::cache::load_or_compute_in(dir.path(), &p, &s, true, &|_| {}).unwrap();
    assert!(!dead.exists(), "a killed run's temporary folder is removed");
}
