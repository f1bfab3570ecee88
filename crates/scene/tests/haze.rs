//! The rough-terrain correction on real terrain (the paper's figure 2):
//! Gale's floor lies ~1.3 km below the datum, its mound rises above it.
//! Every ground pixel must be hazed, the haze must grow with distance and
//! the transmittance fall, whatever the terrain's height relative to the
//! datum. (The values themselves are checked against direct integrals in
//! aresky-atmosphere's tests.)

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_atmosphere::tables::TableResolution;
use aresky_composite::{composite, CompositeSettings, Inputs, LinearImage, PlanetFrame};
use aresky_scene::{render, Heightfield, Lighting, Scene, Shading};
use glam::{DQuat, DVec3};

#[test]
fn terrain_below_and_above_the_datum_is_hazed_with_distance() {
    let p = preset("mars").unwrap();
    let s = PrecomputeSettings {
        resolution: TableResolution::small(),
        ..PrecomputeSettings::with_orders(2)
    };
    let model = AtmosphereModel::new(p.clone(), precompute(&p, &s, &|_| {}).unwrap());
    let mut scene = Scene::builtin("mars-noon").unwrap();
    scene.camera.width = 48;
    scene.camera.height = 96;
    scene.camera.pitch_deg = -6.0;
    let site =
        aresky_scene::terrain::direction(scene.camera.latitude_deg, scene.camera.longitude_deg);
    let terrain = aresky_scene::presets::terrain("gale", p.bottom_radius_m, 7, site).unwrap();
    let hf = Heightfield::new(&terrain, site, 0.5, 3.0e6);
    let cam = scene.camera.place(p.bottom_radius_m, hf.height(site));
    let sun = (cam.up * 0.8 + cam.north * 0.6).normalize();
    let frame = render(
        &hf,
        &terrain,
        &cam,
        &Lighting {
            sun,
            sun_irradiance: p.solar_irradiance,
            shading: Shading::Lit,
        },
        &|| {},
    );
    let planet = PlanetFrame {
        center: DVec3::ZERO,
        orientation: DQuat::IDENTITY,
        metres_per_unit: 1.0,
    };
    let settings = CompositeSettings::new(sun);
    let run = |color: &LinearImage| {
        composite(
            &model,
            &cam.frame,
            &planet,
            &settings,
            &Inputs {
                color,
                depth: &frame.depth,
                normals: None,
                sun_visibility: None,
            },
        )
        .unwrap()
    };
    let lit = run(&frame.color);
    let black = LinearImage::new(48, 96);
    let air = run(&black);
    let x = 24;
    let un = aresky_composite::Unprojector::new(&cam.frame).unwrap();
    let mut below = 0;
    let mut above = 0;
    let mut samples: Vec<(f64, f64, f64)> = Vec::new(); // distance, air light, transmittance
    for y in 0..96 {
        let i = y * 48 + x;
        if frame.depth[i] <= 0.0 {
            continue;
        }
        let d = frame.distance_m[i] as f64;
        let point = {
            let ndc_y = 1.0 - 2.0 * (y as f64 + 0.5) / 96.0;
            let ndc_x = 2.0 * (x as f64 + 0.5) / 48.0 - 1.0;
            cam.eye + un.offset(ndc_x, ndc_y, frame.depth[i] as f64)
        };
        let height = point.length() - p.bottom_radius_m;
        if height < 0.0 {
            below += 1;
        } else {
            above += 1;
        }
        let a = air.data[i][0] as f64;
        let c = frame.color.data[i][0] as f64;
        // View transmittance: the lit colour arrives × T_sun × T_view.
        let r = point.length();
        let t_sun = model.transmittance_to_sun(r, point.dot(sun) / r).x;
        let t = if c > 0.0 && t_sun > 0.0 {
            (lit.data[i][0] as f64 - a) / (c * t_sun)
        } else {
            f64::NAN
        };
        assert!(
            a > 0.0,
            "row {y} ({height:.0} m vs datum, {d:.0} m away) has no haze"
        );
        samples.push((d, a, t));
    }
    assert!(
        below >= 5,
        "the column must see ground below the datum ({below})"
    );
    samples.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Rows differ in direction too (phase angle): compare points at least
    // 1.5× farther, beyond 100 m (nearer, the craters' slopes put rows of
    // very different directions a few metres apart).
    for (k, &(d0, a0, t0)) in samples.iter().enumerate().filter(|(_, s)| s.0 > 100.0) {
        for &(d1, a1, t1) in samples[k..].iter().filter(|s| s.0 >= 1.5 * d0) {
            assert!(
                a1 > a0,
                "haze falls from {d0:.0} m ({a0:.3e}) to {d1:.0} m ({a1:.3e})"
            );
            // Below ~500 m the segment's optical depth (< 0.02) is within
            // the interpolation error of the difference of two table
            // lookups that gives it (Bruneton's method).
            if t0.is_finite() && t1.is_finite() && d0 > 500.0 {
                assert!(
                    t1 <= t0 * (1.0 + 1e-4),
                    "transmittance rises from {d0:.0} m ({t0}) to {d1:.0} m ({t1})"
                );
            }
        }
    }
    println!(
        "{below} ground pixels below the datum, {above} above; haze from {:.3e} to {:.3e}",
        samples[0].1,
        samples.last().unwrap().1
    );
}
