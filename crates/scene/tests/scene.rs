//! The planet renderer against independent answers: analytic sphere hits,
//! the terrain function itself, the camera's own projection; scene files.

use aresky_scene::camera::{AltitudeReference, SceneCamera};
use aresky_scene::heightfield::Heightfield;
use aresky_scene::intersect::intersect;
use aresky_scene::scene::BUILTIN_NAMES;
use aresky_scene::terrain::{direction, Palette, ProceduralTerrain};
use aresky_scene::{render, Lighting, Scene, SceneError, Shading};
use glam::DVec3;

const R: f64 = 3.3895e6;

fn smooth_terrain(amplitude_m: f64) -> ProceduralTerrain {
    ProceduralTerrain {
        radius_m: R,
        seed: 3,
        largest_wavelength_m: 50_000.0,
        amplitude_m,
        gain: 0.55,
        finest_m: 1.0,
        craters: vec![],
        crater_field: None,
        rocks: None,
        mounds: vec![],
        base_elevation_m: 0.0,
        palette: Palette {
            low: [0.3, 0.2, 0.1],
            high: [0.3, 0.2, 0.1],
            snow: None,
            dark: None,
        },
        elevation: None,
        colour: None,
    }
}

#[test]
fn rays_hit_a_bare_sphere_where_geometry_says() {
    let t = smooth_terrain(0.0);
    let site = direction(10.0, 20.0);
    let hf = Heightfield::new(&t, site, 0.5, 3.0e6);
    let eye = site * (R + 1500.0);
    let (east, north) = aresky_scene::heightfield::tangent_basis(site);
    let mut worst: f64 = 0.0;
    for k in 0..40 {
        // Below the horizon (its dip from 1500 m is 0.03 rad).
        let down = -(0.035 + 0.04 * k as f64);
        let az = k as f64 * 0.7;
        let dir = (east * az.cos() + north * az.sin() + site * down).normalize();
        let b = eye.dot(dir);
        let disc = b * b - (eye.length_squared() - R * R);
        let want = -b - disc.sqrt();
        let got = intersect(&hf, eye, dir, 1e-4).expect("the ray points at the ground");
        worst = worst.max((got - want).abs() / want);
    }
    println!("worst relative distance error {worst:.2e}");
    assert!(worst < 1e-4, "{worst}");
    // Upward rays miss.
    assert!(intersect(&hf, eye, site, 1e-4).is_none());
}

#[test]
fn hits_on_rough_terrain_lie_on_the_surface() {
    // Gale's field (craters, rocks, the mound): where a ray is reported to
    // meet the ground, the distance to the true crossing, |clearance| over
    // its rate of change along the ray, is within 1/256 of the step there.
    let site = direction(-4.59, 137.44);
    let t = aresky_scene::presets::terrain("gale", R, 7, site).unwrap();
    let hf = Heightfield::new(&t, site, 0.5, 3.0e6);
    let (east, north) = aresky_scene::heightfield::tangent_basis(site);
    let eye = site * (R + hf.height(site) + 2.0);
    let footprint = 1e-3;
    let clearance = |d: DVec3, t: f64| {
        let p = eye + d * t;
        p.length() - R - hf.height(p.normalize())
    };
    let (mut hits, mut worst) = (0, 0.0f64);
    for k in 0..400 {
        let down = -0.002 - 0.3 * (k as f64 / 400.0).powi(2);
        let az = k as f64 * 0.37;
        let dir = (east * az.cos() + north * az.sin() + site * down).normalize();
        let Some(hit) = intersect(&hf, eye, dir, footprint) else {
            continue;
        };
        hits += 1;
        let step = (hit * footprint).max(0.02);
        let h = 1e-4 * step;
        let rate = (clearance(dir, hit + h) - clearance(dir, hit - h)) / (2.0 * h);
        let error = clearance(dir, hit).abs() / rate.abs().max(1e-9);
        worst = worst.max(error / step);
    }
    println!("{hits} hits, worst distance error {worst:.2e} steps");
    assert!(hits > 300, "{hits} of 400 rays hit");
    assert!(worst < 1.0 / 256.0, "{worst}");
}

#[test]
fn heightfield_reproduces_the_terrain_function() {
    let t = aresky_scene::presets::terrain("gale", R, 7, direction(-4.59, 137.44)).unwrap();
    let site = direction(-4.59, 137.44);
    let hf = Heightfield::new(&t, site, 0.5, 3.0e6);
    let (east, north) = aresky_scene::heightfield::tangent_basis(site);
    // At each distance, the field may differ from the function by what its
    // grid cannot hold: a small fraction of the terrain's relief.
    for (d, tol) in [
        (10.0, 0.5),
        (300.0, 1.0),
        (5_000.0, 10.0),
        (60_000.0, 60.0),
        (500_000.0, 400.0),
    ] {
        let mut worst: f64 = 0.0;
        for k in 0..16 {
            let a = k as f64 * 0.39;
            let dir = (site + (east * a.cos() + north * a.sin()) * (d / R)).normalize();
            let want = t.height(dir, hf.spacing_at(dir));
            worst = worst.max((hf.height(dir) - want).abs());
        }
        println!("{d} m: worst {worst:.3} m");
        assert!(worst < tol, "at {d} m: {worst} m");
    }
    let (lo, hi) = (hf.min_height_m, hf.max_height_m);
    // The floor lies 4.5 km below the Mars datum, Aeolis Mons 5 km above it.
    assert!(
        lo < -4500.0 && hi - lo > 5000.0,
        "Gale has a deep floor and a mound ({lo}, {hi})"
    );
}

fn camera(altitude_m: f64, pitch_deg: f64) -> SceneCamera {
    SceneCamera {
        latitude_deg: 10.0,
        longitude_deg: 20.0,
        altitude_m,
        altitude_reference: AltitudeReference::Terrain,
        heading_deg: 30.0,
        pitch_deg,
        roll_deg: 0.0,
        vertical_fov_deg: 50.0,
        width: 64,
        height: 36,
    }
}

#[test]
fn camera_points_where_heading_and_pitch_say_and_depth_inverts() {
    let c = camera(100.0, -20.0).place(R, 50.0);
    let site = direction(10.0, 20.0);
    assert!(((c.eye.length() - R) - 150.0).abs() < 1e-6);
    let (h, p) = (30f64.to_radians(), (-20f64).to_radians());
    let want = (c.east * h.sin() + c.north * h.cos()) * p.cos() + site * p.sin();
    assert!((c.forward - want).length() < 1e-12);
    // Depth of a point, unprojected, gives the point back.
    let un = aresky_composite::Unprojector::new(&c.frame).unwrap();
    let dir = un.ray_direction(0.3, -0.2);
    let d = c.depth_of(dir, 1234.0);
    let back = un.offset(0.3, -0.2, d as f64);
    assert!(
        ((back.length() - 1234.0) / 1234.0).abs() < 1e-4,
        "{}",
        back.length()
    );
}

#[test]
fn rendered_depth_matches_the_hit_distance_and_shading_is_lambert() {
    let t = smooth_terrain(0.0);
    let site = direction(10.0, 20.0);
    let hf = Heightfield::new(&t, site, 0.5, 3.0e6);
    let cam = camera(200.0, -30.0).place(R, 0.0);
    let sun = (site * 0.8 + cam.east * 0.6).normalize();
    let e = DVec3::new(0.6, 0.7, 0.8);
    let frame = render(
        &hf,
        &t,
        &cam,
        &Lighting {
            sun,
            sun_irradiance: e,
            shading: Shading::Lit,
        },
        &|| {},
    );
    let un = aresky_composite::Unprojector::new(&cam.frame).unwrap();
    let (w, h) = (64, 36);
    let mut ground = 0;
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            if frame.depth[i] <= 0.0 {
                continue;
            }
            ground += 1;
            let (nx, ny) = (
                2.0 * (x as f64 + 0.5) / w as f64 - 1.0,
                1.0 - 2.0 * (y as f64 + 0.5) / h as f64,
            );
            let p = cam.eye + un.offset(nx, ny, frame.depth[i] as f64);
            assert!((p.length() - R).abs() < 0.05 * frame.distance_m[i] as f64 * 1e-3 + 0.05);
            // Flat ground: normal = up, radiance = albedo E cos / π (no shadows).
            let up = p.normalize();
            let n = DVec3::from_array(frame.normals[i].map(|v| v as f64));
            assert!(n.dot(up) > 0.9999, "normal {n:?} vs up {up:?}");
            // The renderer's sampling: its heightfield or the pixel's footprint.
            let lod = hf
                .spacing_at(up)
                .max(frame.distance_m[i] as f64 * cam.pixel_angle);
            let albedo = t.albedo(up, p.length() - R, 0.0, lod)[0];
            let want = albedo * 0.6 * sun.dot(up) / std::f64::consts::PI;
            let got = frame.color.data[i][0] as f64;
            assert!((got - want).abs() < 0.03 * want, "{got} vs {want}");
        }
    }
    assert!(
        ground > w * h / 2,
        "the view looks down at the ground ({ground})"
    );
}

#[test]
fn a_mound_casts_a_shadow_toward_the_low_sun() {
    let mut t = smooth_terrain(0.0);
    let site = direction(0.0, 0.0);
    let (east, _) = aresky_scene::heightfield::tangent_basis(site);
    t.mounds.push(aresky_scene::terrain::Mound {
        center: site,
        sigma_m: 300.0,
        height_m: 300.0,
        layer_m: 0.0,
    });
    let hf = Heightfield::new(&t, site, 0.5, 3.0e6);
    let sun = (site * 0.2 + east).normalize(); // 11° up, from the east
                                               // West of the mound (behind it from the sun) is shadowed, east is lit.
    let ground_at = |dx: f64| {
        let d = (site + east * (dx / R)).normalize();
        hf.surface_point(d) + d * 0.1
    };
    assert!(
        intersect(&hf, ground_at(-1200.0), sun, 0.01).is_some(),
        "west must be in shadow"
    );
    assert!(
        intersect(&hf, ground_at(1200.0), sun, 0.01).is_none(),
        "east must be lit"
    );
}

#[test]
fn builtin_scenes_parse_and_bad_scenes_name_the_problem() {
    for name in BUILTIN_NAMES {
        let s = Scene::builtin(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(s.name, name);
    }
    let e = Scene::builtin("venus-noon").unwrap_err();
    assert!(matches!(e, SceneError::Unknown(_)));
    assert!(e.to_string().contains("mars-sunset") && e.to_string().contains("earth-orbit"));
    let base = aresky_scene::scene::BUILTIN[0].1;
    let cases = [
        (base.replace("width = 1280", "width = 0"), "camera.width"),
        (
            base.replace("altitude_m = 2.0", "altitude_m = -5.0"),
            "camera.altitude_m",
        ),
        (
            base.replace("preset = \"gale\"", "preset = \"olympus\""),
            "terrain.preset",
        ),
        (
            base.replace("elevation_deg = 65.0", "elevation_deg = 95.0"),
            "sun.elevation_deg",
        ),
        (
            base.replace("latitude_deg = -4.5895", "latitude_deg = -94.0"),
            "camera.latitude_deg",
        ),
        (base.replace("[render]", "[render]\nshiny = true"), "shiny"),
        (
            base.replace("tone_mapper = \"exponential\"", "tone_mapper = \"filmic9\""),
            "render.tone_mapper",
        ),
        (format!("{base}\n[sun2]"), "sun2"),
        (base.replace("orders = \"auto\"", "orders = 0"), "orders"),
        (
            base.replace("orders = \"auto\"", "orders = 2\nground_elevation_m = 1e6"),
            "ground_elevation_m",
        ),
        ("this is = = not toml".to_string(), "scene.toml"),
    ];
    for (text, key) in cases {
        let e = Scene::parse(&text, "scene.toml").unwrap_err().to_string();
        assert!(e.contains(key), "error should name `{key}`: {e}");
    }
    let dated = base.replace(
        "azimuth_deg = 20.0\nelevation_deg = 65.0",
        "utc = \"2015-02-30T10:00:00Z\"\nsite = \"gale\"",
    );
    let e = Scene::parse(&dated, "s").unwrap_err().to_string();
    assert!(e.contains("sun.utc"), "{e}");
    let unknown_site = base.replace(
        "azimuth_deg = 20.0\nelevation_deg = 65.0",
        "utc = \"2015-04-15T10:00:00Z\"\nsite = \"atlantis\"",
    );
    let e = Scene::parse(&unknown_site, "s").unwrap_err().to_string();
    assert!(e.contains("sun.site") && e.contains("gale"), "{e}");
}

#[test]
fn elevation_and_colour_maps_replace_the_procedural_terrain() {
    let dir = tempfile::tempdir().unwrap();
    let (w, h) = (73usize, 37usize); // 5° cells
    let mut grey = image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::new(w as u32, h as u32);
    for (x, y, p) in grey.enumerate_pixels_mut() {
        p[0] = (x * 100 + y) as u16;
    }
    grey.save(dir.path().join("elev.png")).unwrap();
    let mut rgb = image::RgbImage::new(4, 2);
    rgb.pixels_mut()
        .for_each(|p| *p = image::Rgb([188, 118, 61]));
    rgb.save(dir.path().join("colour.png")).unwrap();
    let base = aresky_scene::scene::BUILTIN[0].1.replace(
        "preset = \"gale\"",
        "preset = \"mars\"\nelevation_map = \"elev.png\"\nmetres_per_unit = 2.0\noffset_m = -3000.0\ncolour_map = \"colour.png\"",
    );
    let mut scene = Scene::parse(&base, "maps.toml").unwrap();
    scene.resolve_paths(dir.path(), &["mars-collienne"]);
    let mut t = scene.terrain(R, direction(0.0, 0.0)).unwrap();
    // A second terrain (render's: the site's ground, then the frame) reads
    // neither file again; a map rewritten since is read anew.
    let again = scene.terrain(R, direction(0.0, 0.0)).unwrap();
    fn same<T>(a: &Option<std::sync::Arc<T>>, b: &Option<std::sync::Arc<T>>) -> bool {
        std::sync::Arc::ptr_eq(a.as_ref().unwrap(), b.as_ref().unwrap())
    }
    assert!(same(&t.elevation, &again.elevation) && same(&t.colour, &again.colour));
    let mut bigger = grey.clone();
    bigger.put_pixel(0, 0, image::Luma([1]));
    let resized = image::imageops::resize(&bigger, 74, 37, image::imageops::FilterType::Nearest);
    resized.save(dir.path().join("elev.png")).unwrap();
    let rewritten = scene.terrain(R, direction(0.0, 0.0)).unwrap();
    assert!(
        !same(&t.elevation, &rewritten.elevation),
        "a rewritten map is read again"
    );
    grey.save(dir.path().join("elev.png")).unwrap();
    t.amplitude_m = 0.0; // only the map
    for (lat, lon) in [(0.0, 0.0), (45.0, 90.0), (-30.0, -120.0), (85.0, 175.0)] {
        let x = (lon + 180.0) / 5.0;
        let y = (90.0 - lat) / 5.0;
        let want = (x * 100.0 + y) * 2.0 - 3000.0;
        let got = t.height(direction(lat, lon), 1.0);
        assert!(
            (got - want).abs() < 1e-3 * want.abs().max(1.0),
            "({lat}, {lon}): {got} vs {want}"
        );
    }
    // sRGB 188/255 decodes to linear 0.5.
    let a = t.albedo(direction(10.0, 10.0), 0.0, 0.0, 1.0);
    assert!((a[0] - 0.5029).abs() < 2e-3, "{a:?}");
    // An 8-bit elevation map is refused, naming the file and the reason.
    rgb.save(dir.path().join("elev8.png")).unwrap();
    let mut bad = scene.clone();
    bad.maps.as_mut().unwrap().elevation = dir.path().join("elev8.png");
    let e = bad.terrain(R, direction(0.0, 0.0)).unwrap_err().to_string();
    assert!(e.contains("elev8.png") && e.contains("16-bit"), "{e}");
    bad.maps.as_mut().unwrap().elevation = dir.path().join("missing.png");
    let e = bad.terrain(R, direction(0.0, 0.0)).unwrap_err().to_string();
    assert!(e.contains("missing.png"), "{e}");
    let e = Scene::parse(
        &aresky_scene::scene::BUILTIN[0]
            .1
            .replace("seed = 7", "seed = 7\ncolour_map = \"c.png\""),
        "s.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("terrain.elevation_map"), "{e}");
}

/// An elevation map's range is found once, when it is loaded: shading
/// asks for the terrain's height bounds at every pixel (a 20000×10000 map
/// once took minutes for a 64×36 frame).
#[test]
fn elevation_map_bounds_are_found_once() {
    use aresky_scene::maps::{ElevationMap, LatLonGrid};
    let (w, h) = (4000, 2000);
    let data: Vec<f32> = (0..w * h).map(|i| (i % 7919) as f32 - 3000.0).collect();
    let map = ElevationMap::new(LatLonGrid {
        width: w,
        height: h,
        data,
    });
    assert_eq!(map.range_m, (-3000.0, 4918.0));
    let mut t = smooth_terrain(0.0);
    t.elevation = Some(std::sync::Arc::new(map));
    let (lo, hi) = t.height_bounds();
    assert!(lo <= -3000.0 && hi >= 4918.0, "({lo}, {hi})");
    // 20 000 albedo lookups: with a scan of 8 M heights each, hours.
    let mut sum = 0.0;
    for i in 0..20_000 {
        let d = direction((i % 170) as f64 - 85.0, (i % 360) as f64 - 180.0);
        sum += t.albedo(d, 100.0, 0.1, 1.0)[0];
    }
    assert!(sum.is_finite() && sum > 0.0);
}
