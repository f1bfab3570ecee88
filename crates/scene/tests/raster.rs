//! The GPU clipmap terrain against the CPU ray marcher on the same terrain:
//! same silhouettes, depths and colours (triangles over the clipmap's
//! samples vs bilinear patches of the heightfield's differ a little). Runs
//! on lavapipe in CI.

use aresky_gpu::test_context;
use aresky_scene::clipmap::{gpu::render_gpu, Clipmap, Sources};
use aresky_scene::raster::read_back;
use aresky_scene::shadows::SunShadows;
use aresky_scene::{render, Heightfield, Lighting, Scene, Shading};

fn compare(scene_name: &str, width: usize, height: usize) {
    let Some(ctx) = test_context() else { return };
    let mut scene = Scene::builtin(scene_name).unwrap();
    scene.camera.width = width;
    scene.camera.height = height;
    let radius = if scene_name.starts_with("earth") {
        6.36e6
    } else {
        3.3895e6
    };
    let site =
        aresky_scene::terrain::direction(scene.camera.latitude_deg, scene.camera.longitude_deg);
    let terrain = aresky_scene::presets::terrain(&scene.terrain, radius, scene.seed, site).unwrap();
    let reference = match scene.camera.altitude_reference {
        aresky_scene::AltitudeReference::Terrain => scene.camera.altitude_m,
        aresky_scene::AltitudeReference::Datum => scene.camera.altitude_m.max(1.0),
    };
    let hf = Heightfield::new(&terrain, site, (reference * 0.25).max(0.25), 3.0e6);
    let cam = scene.camera.place(radius, hf.height(site));
    let sun = (cam.up * 0.5 + cam.east * 0.7 + cam.north * 0.3).normalize();
    let lighting = Lighting {
        sun,
        sun_irradiance: glam::DVec3::new(0.6, 0.7, 0.8),
        shading: Shading::Lit,
    };
    let cpu = render(&hf, &terrain, &cam, &lighting, &|| {});
    let shadows = SunShadows::new(&hf, sun);
    let src = Sources {
        terrain: &terrain,
        shadows: Some((&hf, &shadows)),
    };
    let map = Clipmap::for_camera(&cam, hf.height(site), src);
    let gpu = read_back(&ctx, &render_gpu(&ctx, &map, &cam, &lighting)).unwrap();
    let n = width * height;
    let (mut both, mut mask_differs, mut near) = (0, 0, 0);
    let (mut colour_err, mut colour_sum) = (0.0f64, 0.0f64);
    for i in 0..n {
        let (c, g) = (cpu.depth[i] > 0.0, gpu.depth[i] > 0.0);
        if c != g {
            mask_differs += 1;
            continue;
        }
        if !c {
            continue;
        }
        both += 1;
        let (dc, dg) = (cpu.distance_m[i] as f64, gpu.distance_m[i] as f64);
        if (dc - dg).abs() <= 0.02 * dc + 0.05 {
            near += 1;
        }
        colour_err += (cpu.color.data[i][1] - gpu.color.data[i][1]).abs() as f64;
        colour_sum += cpu.color.data[i][1].abs() as f64;
    }
    let mask = mask_differs as f64 / n as f64;
    let depth_ok = near as f64 / both.max(1) as f64;
    let colour = colour_err / colour_sum.max(1e-30);
    println!(
        "{scene_name}: {} levels; silhouette differs at {:.2} % of pixels, distance within 2 % at {:.1} % of ground pixels, colour differs by {:.2} % on average",
        map.layout.centres.iter().flatten().count(),
        100.0 * mask,
        100.0 * depth_ok,
        100.0 * colour
    );
    assert!(
        both > n / 10,
        "{scene_name}: the view must show ground ({both})"
    );
    assert!(mask < 0.02, "{scene_name}: silhouettes differ at {mask}");
    assert!(
        depth_ok > 0.95,
        "{scene_name}: depths agree at only {depth_ok}"
    );
    assert!(colour < 0.08, "{scene_name}: colours differ by {colour}");
}

#[test]
fn gpu_raster_matches_the_cpu_ray_marcher_on_the_ground() {
    compare("mars-noon", 160, 90);
}

#[test]
fn gpu_raster_matches_the_cpu_ray_marcher_from_orbit() {
    compare("mars-orbit", 160, 90);
}
