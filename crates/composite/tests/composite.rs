//! The CPU compositing against the evaluation functions, across depth
//! conventions and length units, and with bad input.

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_atmosphere::tables::TableResolution;
use aresky_composite::synthetic::{sphere_frame, SphereFrameSpec, SyntheticFrame};
use aresky_composite::*;
use glam::{DMat4, DVec3, DVec4};
use std::f64::consts::PI;
use std::sync::OnceLock;

fn model() -> &'static AtmosphereModel {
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

const W: usize = 48;
const H: usize = 32;
const TERRAIN_ABOVE_DATUM_M: f64 = 500.0;

type Scene = SyntheticFrame;

/// Camera at `altitude_m` above the pole looking `pitch_deg` below the
/// horizon; world unit = `unit_m` metres.
fn scene(altitude_m: f64, pitch_deg: f64, unit_m: f64, convention: DepthConvention) -> Scene {
    sphere_frame(&SphereFrameSpec {
        terrain_above_datum_m: TERRAIN_ABOVE_DATUM_M,
        altitude_m,
        pitch_deg,
        unit_m,
        depth: convention,
        ..SphereFrameSpec::new(W, H, model().params.bottom_radius_m)
    })
}

fn settings(surface: SurfaceMode) -> CompositeSettings {
    CompositeSettings {
        surface,
        ..CompositeSettings::new(DVec3::new(0.6, 0.2, 0.5))
    }
}

fn run(s: &Scene, mode: SurfaceMode) -> LinearImage {
    let inputs = Inputs {
        color: &s.color,
        depth: &s.depth,
        normals: Some(&s.normals),
        sun_visibility: None,
    };
    composite(model(), &s.camera, &s.planet, &settings(mode), &inputs).unwrap()
}

fn max_rel_diff(a: &LinearImage, b: &LinearImage) -> f64 {
    a.data
        .iter()
        .zip(&b.data)
        .flat_map(|(p, q)| {
            (0..3).map(move |c| ((p[c] - q[c]).abs() / q[c].abs().max(1e-12)) as f64)
        })
        .fold(0.0, f64::max)
}

#[test]
fn pixels_equal_the_evaluation_functions() {
    let s = scene(2000.0, 5.0, 1.0, DepthConvention::Standard);
    let img = run(&s, SurfaceMode::LitColor);
    let m = model();
    let cam = DVec3::Z * (m.params.bottom_radius_m + 2000.0);
    let sun = settings(SurfaceMode::LitColor)
        .sun_direction_world
        .normalize();
    let inv = (s.camera.projection * s.camera.view).inverse();
    let (mut sky, mut ground) = (0, 0);
    for y in (0..H).step_by(5) {
        for x in (0..W).step_by(7) {
            let i = y * W + x;
            let ndc = DVec4::new(
                2.0 * (x as f64 + 0.5) / W as f64 - 1.0,
                1.0 - 2.0 * (y as f64 + 0.5) / H as f64,
                0.5,
                1.0,
            );
            let p = inv * ndc;
            let dir = (p.truncate() / p.w - (s.planet.center + cam)).normalize();
            let want = if s.depth[i] >= 1.0 {
                sky += 1;
                m.sky_radiance(cam, dir, sun).radiance
            } else {
                ground += 1;
                let clip_point = inv * DVec4::new(ndc.x, ndc.y, s.depth[i] as f64, 1.0);
                let point = clip_point.truncate() / clip_point.w - s.planet.center;
                let seg = m.sky_radiance_to_point(cam, point, sun);
                let r = point.length();
                seg.radiance
                    + seg.transmittance
                        * DVec3::new(0.05, 0.03, 0.02)
                        * m.transmittance_to_sun(r, point.dot(sun) / r)
            };
            let got = DVec3::new(
                img.data[i][0] as f64,
                img.data[i][1] as f64,
                img.data[i][2] as f64,
            );
            assert!(
                ((got - want).abs() / want.abs().max(DVec3::splat(1e-12))).max_element() < 2e-3,
                "pixel ({x},{y}): {got:?} vs {want:?}"
            );
        }
    }
    assert!(
        sky > 3 && ground > 3,
        "the view must show sky and ground ({sky}, {ground})"
    );
}

#[test]
fn depth_conventions_and_length_units_give_the_same_image() {
    for (altitude, pitch) in [(2.0, 2.0), (2000.0, 10.0), (400_000.0, 25.0)] {
        let standard = run(
            &scene(altitude, pitch, 1.0, DepthConvention::Standard),
            SurfaceMode::LitColor,
        );
        let reversed = run(
            &scene(altitude, pitch, 1.0, DepthConvention::ReversedZ),
            SurfaceMode::LitColor,
        );
        let km = run(
            &scene(altitude, pitch, 1000.0, DepthConvention::Standard),
            SurfaceMode::LitColor,
        );
        let d_rev = max_rel_diff(&reversed, &standard);
        let d_km = max_rel_diff(&km, &standard);
        println!("altitude {altitude} m: reversed-Z vs standard {d_rev:.2e}, km vs m {d_km:.2e}");
        assert!(d_rev < 5e-3, "reversed-Z differs by {d_rev}");
        assert!(d_km < 5e-3, "kilometres differ by {d_km}");
    }
}

#[test]
fn albedo_mode_lights_the_surface_with_sun_and_sky() {
    let s = scene(2000.0, 20.0, 1.0, DepthConvention::ReversedZ);
    let lit = run(&s, SurfaceMode::Albedo);
    let m = model();
    let i = (H - 2) * W + W / 2; // a ground pixel near the bottom
    assert!(s.depth[i] > 0.0, "test pixel must be ground");
    let sun = settings(SurfaceMode::Albedo)
        .sun_direction_world
        .normalize();
    let inv = (s.camera.projection * s.camera.view).inverse();
    let ndc = DVec4::new(
        2.0 * (W / 2) as f64 / W as f64 + 1.0 / W as f64 - 1.0,
        1.0 - 2.0 * ((H - 2) as f64 + 0.5) / H as f64,
        s.depth[i] as f64,
        1.0,
    );
    let q = inv * ndc;
    let point = q.truncate() / q.w - s.planet.center;
    let cam = DVec3::Z * (m.params.bottom_radius_m + 2000.0);
    let seg = m.sky_radiance_to_point(cam, point, sun);
    let (e_sun, e_sky) = m.sun_and_sky_irradiance(point, point.normalize(), sun);
    let want =
        seg.radiance + seg.transmittance * DVec3::new(0.05, 0.03, 0.02) / PI * (e_sun + e_sky);
    let got = DVec3::new(
        lit.data[i][0] as f64,
        lit.data[i][1] as f64,
        lit.data[i][2] as f64,
    );
    assert!(
        ((got - want).abs() / want).max_element() < 2e-3,
        "{got:?} vs {want:?}"
    );
}

/// The sun's visibility scales the direct sun only: L(v) = L(0) + v (L(1) −
/// L(0)) on the ground, where L(0) is still lit by the sky, and sky pixels
/// do not change.
#[test]
fn sun_visibility_shadows_the_direct_sun_but_not_the_sky() {
    let s = scene(2000.0, 20.0, 1.0, DepthConvention::ReversedZ);
    let with = |v: f32| {
        let visibility = vec![v; W * H];
        let inputs = Inputs {
            color: &s.color,
            depth: &s.depth,
            normals: Some(&s.normals),
            sun_visibility: Some(&visibility),
        };
        composite(
            model(),
            &s.camera,
            &s.planet,
            &settings(SurfaceMode::Albedo),
            &inputs,
        )
        .unwrap()
    };
    let (dark, lit, third) = (with(0.0), with(1.0), with(1.0 / 3.0));
    assert_eq!(
        lit,
        run(&s, SurfaceMode::Albedo),
        "visibility 1 is no shadow"
    );
    let air = run(
        &SyntheticFrame {
            color: LinearImage::new(W, H),
            ..s.clone()
        },
        SurfaceMode::Albedo,
    );
    let mut ground = 0;
    for i in 0..W * H {
        for c in 0..3 {
            let (d, l, t) = (dark.data[i][c], lit.data[i][c], third.data[i][c]);
            if s.depth[i] == 0.0 {
                assert_eq!((d, t), (l, l), "sky pixel {i} changed");
                continue;
            }
            ground += 1;
            let want = d + (l - d) / 3.0;
            assert!((t - want).abs() <= 1e-5 * l, "pixel {i}: {t} vs {want}");
            // In full shadow the skylight still lights the ground.
            assert!(
                d > air.data[i][c] && l > d,
                "pixel {i}: {} < {d} < {l}",
                air.data[i][c]
            );
        }
    }
    assert!(ground > 0, "the view must show ground");
    let bad = vec![1.5; W * H];
    let e = composite(
        model(),
        &s.camera,
        &s.planet,
        &settings(SurfaceMode::Albedo),
        &Inputs {
            color: &s.color,
            depth: &s.depth,
            normals: Some(&s.normals),
            sun_visibility: Some(&bad),
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("sun_visibility"), "{e}");
}

#[test]
fn sky_pixels_over_the_planet_fall_back_to_a_ground_sphere() {
    // Orbit view with nothing drawn: the planet still appears.
    let mut s = scene(400_000.0, 30.0, 1.0, DepthConvention::Standard);
    s.depth.iter_mut().for_each(|d| *d = 1.0);
    let img = run(&s, SurfaceMode::LitColor);
    let bottom = img.data[(H - 1) * W + W / 2];
    assert!(
        bottom.iter().all(|v| *v > 0.0),
        "lit ground sphere expected: {bottom:?}"
    );
}

#[test]
fn bad_inputs_are_errors() {
    let s = scene(2000.0, 5.0, 1.0, DepthConvention::Standard);
    let m = model();
    let ok = settings(SurfaceMode::LitColor);
    let inputs = Inputs {
        color: &s.color,
        depth: &s.depth,
        normals: None,
        sun_visibility: None,
    };
    let short = &s.depth[..10];
    let e = composite(
        m,
        &s.camera,
        &s.planet,
        &ok,
        &Inputs {
            depth: short,
            ..inputs
        },
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("depth") && e.to_string().contains("48×32"),
        "{e}"
    );
    let singular = CameraFrame {
        projection: DMat4::ZERO,
        ..s.camera
    };
    assert!(composite(m, &singular, &s.planet, &ok, &inputs)
        .unwrap_err()
        .to_string()
        .contains("singular"));
    let nan = CameraFrame {
        view: DMat4::from_cols_array(&[f64::NAN; 16]),
        ..s.camera
    };
    assert!(composite(m, &nan, &s.planet, &ok, &inputs)
        .unwrap_err()
        .to_string()
        .contains("non-finite"));
    let no_sun = CompositeSettings {
        sun_direction_world: DVec3::ZERO,
        ..ok
    };
    assert!(composite(m, &s.camera, &s.planet, &no_sun, &inputs)
        .unwrap_err()
        .to_string()
        .contains("sun"));
    let albedo = CompositeSettings {
        surface: SurfaceMode::Albedo,
        ..ok
    };
    assert!(composite(m, &s.camera, &s.planet, &albedo, &inputs)
        .unwrap_err()
        .to_string()
        .contains("normals"));
    let bad_unit = PlanetFrame {
        metres_per_unit: 0.0,
        ..s.planet
    };
    assert!(composite(m, &s.camera, &bad_unit, &ok, &inputs).is_err());
}

#[test]
fn solar_scale_scales_the_atmosphere_but_not_a_lit_colour() {
    let s = scene(2000.0, 5.0, 1.0, DepthConvention::ReversedZ);
    let base = run(&s, SurfaceMode::LitColor);
    let inputs = Inputs {
        color: &s.color,
        depth: &s.depth,
        normals: None,
        sun_visibility: None,
    };
    let half = CompositeSettings {
        solar_scale: 0.5,
        sun_disc: false,
        ..settings(SurfaceMode::LitColor)
    };
    let img = composite(model(), &s.camera, &s.planet, &half, &inputs).unwrap();
    let black = LinearImage::new(W, H);
    let no_surface = composite(
        model(),
        &s.camera,
        &s.planet,
        &settings(SurfaceMode::LitColor),
        &Inputs {
            color: &black,
            ..inputs
        },
    )
    .unwrap();
    for i in 0..W * H {
        for c in 0..3 {
            // Sky pixels: exactly half (the sun is above the view). Surface
            // pixels: half the air light plus the unchanged attenuated colour.
            let air = no_surface.data[i][c] as f64;
            let surface = base.data[i][c] as f64 - air;
            let want = 0.5 * air + surface;
            let got = img.data[i][c] as f64;
            assert!(
                (got - want).abs() <= 1e-4 * want.abs().max(1e-9),
                "pixel {i} channel {c}: {got} vs {want}"
            );
        }
    }
}

/// docs/composite.md's worked example: a renderer lights the ground itself
/// (ρ/π · E₀ · n·s, sun 30° up, no attenuation) and composites in lit mode;
/// the same frame composited as albedo comes out brighter by exactly the
/// skylight T · ρ/π · E_sky.
#[test]
fn surface_modes_follow_the_documented_formulas() {
    let m = model();
    let rho = 0.25;
    let e0 = m.params.solar_irradiance;
    assert!((e0.x - 0.6461).abs() < 1e-4, "the doc's E₀: {e0}");
    let s = scene(
        TERRAIN_ABOVE_DATUM_M + 2.0,
        8.0,
        1.0,
        DepthConvention::Standard,
    );
    let sun = DVec3::new(30f64.to_radians().cos(), 0.0, 30f64.to_radians().sin());
    // The doc's number: flat ground, n·s = 0.5.
    let c_flat = rho / PI * e0.x * sun.z;
    assert!((c_flat - 0.02571).abs() < 5e-6, "C = {c_flat}");
    let lit_colour = LinearImage {
        width: W,
        height: H,
        data: s
            .normals
            .iter()
            .map(|n| {
                let n = DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64);
                (rho / PI * e0 * n.dot(sun).max(0.0)).as_vec3().to_array()
            })
            .collect(),
    };
    let albedo = LinearImage {
        width: W,
        height: H,
        data: vec![[rho as f32; 3]; W * H],
    };
    let run_mode = |colour: &LinearImage, surface: SurfaceMode| {
        let settings = CompositeSettings {
            surface,
            sun_disc: false,
            ..CompositeSettings::new(sun)
        };
        let inputs = Inputs {
            color: colour,
            depth: &s.depth,
            normals: Some(&s.normals),
            sun_visibility: None,
        };
        composite(m, &s.camera, &s.planet, &settings, &inputs).unwrap()
    };
    let lit = run_mode(&lit_colour, SurfaceMode::LitColor);
    let lit_by_pass = run_mode(&albedo, SurfaceMode::Albedo);
    let inv = (s.camera.projection * s.camera.view).inverse();
    let cam = DVec3::Z * (m.params.bottom_radius_m + TERRAIN_ABOVE_DATUM_M + 2.0);
    let mut checked = 0;
    for y in (0..H).step_by(3) {
        for x in (0..W).step_by(5) {
            let i = y * W + x;
            if s.depth[i] >= 1.0 {
                continue;
            }
            let ndc = DVec4::new(pixel_ndc_x(x, W), pixel_ndc_y(y, H), s.depth[i] as f64, 1.0);
            let p = inv * ndc;
            let point = p.truncate() / p.w - s.planet.center;
            let seg = m.sky_radiance_to_point(cam, point, sun);
            let r = point.length();
            let t_sun = m.transmittance_to_sun(r, point.dot(sun) / r);
            let c = lit_colour.data[i];
            let c = DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64);
            let want_lit = seg.radiance + seg.transmittance * t_sun * c;
            let n = s.normals[i];
            let n = DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64);
            let (_, e_sky) = m.sun_and_sky_irradiance(point, n, sun);
            let want_gap = seg.transmittance * rho / PI * e_sky;
            let px = |img: &LinearImage| {
                let v = img.data[i];
                DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64)
            };
            let rel = |a: DVec3, b: DVec3| {
                ((a - b).abs() / b.abs().max(DVec3::splat(1e-9))).max_element()
            };
            assert!(
                rel(px(&lit), want_lit) < 2e-3,
                "lit ({x},{y}): {} vs {want_lit}",
                px(&lit)
            );
            let gap = px(&lit_by_pass) - px(&lit);
            assert!(
                rel(gap, want_gap) < 5e-3,
                "albedo − lit at ({x},{y}): {gap} vs T·ρ/π·E_sky = {want_gap}"
            );
            checked += 1;
        }
    }
    assert!(checked > 20, "the view must show ground ({checked} pixels)");
}
