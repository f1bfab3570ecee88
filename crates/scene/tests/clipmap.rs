//! The clipmap: a level's window is covered exactly by what it kept and
//! what entered; samples updated incrementally as the camera moves equal
//! the samples computed whole for the new layout (on the CPU and, after the
//! toroidal uploads, on the GPU); the drawn terrain has no cracks and
//! culling removes nothing visible; and the
//! shader's f32 position formula keeps centimetres a thousand kilometres
//! from the plane's centre.

use aresky_gpu::test_context;
use aresky_scene::clipmap::gpu::{render_gpu, FrameUniform, GpuClipmap};
use aresky_scene::clipmap::{self, entering, Clipmap, Layout, PlaneFrame, Rect, Sources, HALF};
use aresky_scene::raster::{read_back, GpuTerrainFrame};
use aresky_scene::terrain::{direction, ProceduralTerrain};
use aresky_scene::{Lighting, PlacedCamera, Scene, Shading};
use glam::{DVec3, Vec2};
use std::collections::HashSet;

const MARS_RADIUS_M: f64 = 3.3895e6;

fn scene_terrain(name: &str) -> (Scene, ProceduralTerrain, DVec3) {
    let scene = Scene::builtin(name).unwrap();
    let site = direction(scene.camera.latitude_deg, scene.camera.longitude_deg);
    let terrain =
        aresky_scene::presets::terrain(&scene.terrain, MARS_RADIUS_M, scene.seed, site).unwrap();
    (scene, terrain, site)
}

fn src(terrain: &ProceduralTerrain) -> Sources<'_> {
    Sources {
        terrain,
        shadows: None,
    }
}

#[test]
fn entering_rows_and_columns_complete_the_window_exactly_once() {
    let offsets = [-300, -129, -128, -40, -4, 0, 4, 8, 127, 128, 129, 260];
    for &dx in &offsets {
        for &dy in &offsets {
            let (old, new) = ([12, -8], [12 + dx, -8 + dy]);
            let mut seen = HashSet::new();
            let inside = |r: &Rect, c: [i64; 2]| {
                (r.x[0]..=r.x[1]).all(|x| (x - c[0]).abs() <= HALF)
                    && (r.y[0]..=r.y[1]).all(|y| (y - c[1]).abs() <= HALF)
            };
            for r in entering(Some(old), new) {
                assert!(inside(&r, new), "{r:?} leaves the window around {new:?}");
                for x in r.x[0]..=r.x[1] {
                    for y in r.y[0]..=r.y[1] {
                        let in_old = (x - old[0]).abs() <= HALF && (y - old[1]).abs() <= HALF;
                        assert!(!in_old, "({x}, {y}) was kept, yet entered again");
                        assert!(seen.insert((x, y)), "({x}, {y}) entered twice");
                    }
                }
            }
            let kept = (new[0] - HALF..=new[0] + HALF)
                .flat_map(|x| (new[1] - HALF..=new[1] + HALF).map(move |y| (x, y)))
                .filter(|&(x, y)| (x - old[0]).abs() <= HALF && (y - old[1]).abs() <= HALF)
                .count();
            let side = (2 * HALF + 1) as usize;
            assert_eq!(seen.len() + kept, side * side, "move ({dx}, {dy})");
        }
    }
}

#[test]
fn toroidal_slots_hold_each_window_point_once() {
    for c in [-1000, -3, 0, 5, 777] {
        let mut slots = HashSet::new();
        for g in c - HALF..=c + HALF {
            let s = clipmap::slot(g);
            assert!(slots.insert(s));
            assert_eq!(clipmap::lattice(c, s), g);
        }
    }
}

/// The layouts a camera passes through: small moves, a diagonal, a climb
/// (finer levels dropped), a descent (added), a jump past whole windows
/// and one far enough for a new plane.
fn moves(start: &Layout, nadir: DVec3, clearance: f64) -> Vec<(String, Layout)> {
    let f = start.frame;
    let at = |east_m: f64, north_m: f64| {
        (nadir * f.radius_m + f.east * east_m + f.north * north_m).normalize()
    };
    let mut out = Vec::new();
    for (what, dir, h) in [
        ("3 m east", at(3.0, 0.0), clearance),
        ("40 m diagonal", at(40.0, -40.0), clearance),
        ("climb to 400 m", at(40.0, -40.0), 400.0),
        ("descend to 1 m", at(60.0, -20.0), 1.0),
        ("30 km north", at(60.0, 30e3), 1.0),
        ("1500 km", at(1.5e6, 0.0), 50.0),
    ] {
        let layout = Layout::around(
            if what == "1500 km" {
                PlaneFrame::new(f.radius_m, dir)
            } else {
                f
            },
            dir,
            h,
        )
        .unwrap();
        out.push((what.to_string(), layout));
    }
    out
}

#[test]
fn incremental_samples_equal_samples_computed_whole() {
    let (scene, terrain, site) = scene_terrain("mars-noon");
    let clearance = scene.camera.altitude_m;
    let frame = PlaneFrame::new(MARS_RADIUS_M, site);
    let start = Layout::around(frame, site, clearance).unwrap();
    let mut map = Clipmap::new(start.clone(), src(&terrain));
    for (what, layout) in moves(&start, site, clearance) {
        let patch = clipmap::patch(&map.layout, layout.clone(), src(&terrain));
        let computed: usize = patch
            .levels
            .iter()
            .flatten()
            .map(|(r, _)| r.width() * r.height())
            .sum();
        map.apply(patch);
        let whole = Clipmap::new(layout.clone(), src(&terrain));
        let kept = layout.centres.iter().flatten().count();
        println!("{what}: {computed} samples computed for {kept} levels");
        for (k, (a, b)) in map.levels.iter().zip(&whole.levels).enumerate() {
            assert_eq!(a.a.len(), b.a.len(), "{what}: level {k} kept differently");
            assert!(
                a.a == b.a && a.b == b.b,
                "{what}: level {k} differs from a whole computation"
            );
        }
    }
}

fn lighting(camera: &PlacedCamera) -> Lighting {
    Lighting {
        sun: (camera.up * 0.3 + camera.east * 0.9).normalize(),
        sun_irradiance: DVec3::new(0.6, 0.7, 0.8),
        shading: Shading::Lit,
    }
}

#[test]
fn uploaded_changes_draw_what_a_whole_upload_draws() {
    let Some(ctx) = test_context() else { return };
    let (mut scene, terrain, site) = scene_terrain("mars-noon");
    scene.camera.width = 160;
    scene.camera.height = 90;
    let clearance = scene.camera.altitude_m;
    let start = Layout::around(PlaneFrame::new(MARS_RADIUS_M, site), site, clearance).unwrap();
    let mut map = Clipmap::new(start.clone(), src(&terrain));
    let gpu = GpuClipmap::new(&ctx.device, &ctx.queue, &map);
    let targets = GpuTerrainFrame::new(&ctx.device, 160, 90);
    for (what, layout) in moves(&start, site, clearance).into_iter().take(5) {
        let changed = map.apply(clipmap::patch(&map.layout, layout.clone(), src(&terrain)));
        gpu.upload_changes(&ctx.queue, &map, &changed);
        // The camera over the new layout's finest level.
        let k = layout.centres.iter().position(|c| c.is_some()).unwrap();
        let c = layout.centres[k].unwrap();
        let s = clipmap::spacing_m(k);
        let nadir = layout.frame.direction(c[0] as f64 * s, c[1] as f64 * s);
        scene.camera.latitude_deg = nadir.z.asin().to_degrees();
        scene.camera.longitude_deg = nadir.y.atan2(nadir.x).to_degrees();
        let camera = scene.camera.place(MARS_RADIUS_M, map.height_at(nadir));
        let light = lighting(&camera);
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        gpu.encode(&ctx.queue, &mut encoder, &map, &camera, &light, &targets);
        ctx.queue.submit([encoder.finish()]);
        let moved = read_back(&ctx, &targets).unwrap();
        let whole = Clipmap::new(layout, src(&terrain));
        let fresh = read_back(&ctx, &render_gpu(&ctx, &whole, &camera, &light)).unwrap();
        let ground = fresh.depth.iter().filter(|d| **d > 0.0).count();
        assert!(
            ground > 160 * 90 / 4,
            "{what}: the camera must see ground ({ground})"
        );
        assert_eq!(moved.depth, fresh.depth, "{what}: depths differ");
        assert!(
            moved.color.data == fresh.color.data,
            "{what}: colours differ"
        );
    }
}

/// Sky pixels with ground both above and below them in their column: holes
/// in the terrain (the horizon is a single curve in these views).
fn holes(depth: &[f32], width: usize, height: usize) -> usize {
    (0..width)
        .map(|x| {
            let col: Vec<bool> = (0..height).map(|y| depth[y * width + x] > 0.0).collect();
            let first = col.iter().position(|&g| g);
            first.map_or(0, |f| col[f..].iter().filter(|&&g| !g).count())
        })
        .sum()
}

#[test]
fn the_drawn_terrain_has_no_cracks() {
    let Some(ctx) = test_context() else { return };
    for name in ["mars-noon", "mars-sunset", "mars-orbit"] {
        let (mut scene, terrain, site) = scene_terrain(name);
        scene.camera.width = 640;
        scene.camera.height = 360;
        for pitch in [-2.0, -12.0, -35.0] {
            if name != "mars-orbit" {
                scene.camera.pitch_deg = pitch;
            }
            let ground = terrain.height(site, 1.0);
            let camera = scene.camera.place(MARS_RADIUS_M, ground);
            let map = Clipmap::for_camera(&camera, ground, src(&terrain));
            let frame =
                read_back(&ctx, &render_gpu(&ctx, &map, &camera, &lighting(&camera))).unwrap();
            let n = holes(&frame.depth, 640, 360);
            let ground_px = frame.depth.iter().filter(|d| **d > 0.0).count();
            println!("{name}, pitch {pitch}°: {n} holes in {ground_px} ground pixels");
            assert!(
                ground_px > 640 * 360 / 10,
                "{name}: the view must show ground"
            );
            assert_eq!(
                n, 0,
                "{name}, pitch {pitch}°: sky shows through the terrain"
            );
        }
    }
}

#[test]
fn f32_positions_keep_centimetres_far_from_the_plane_centre() {
    // A level-0 centre 1,000 km from the plane's centre, on a 4 km high
    // terrain: the shader's formula in f32 against the direct one in f64.
    let frame = PlaneFrame::new(MARS_RADIUS_M, DVec3::new(0.3, -0.5, 0.8).normalize());
    let s = clipmap::spacing_m(0);
    let c = [(1.0e6 / s) as i64, (-4.0e5 / s) as i64];
    let layout = Layout {
        frame,
        centres: vec![Some(c)],
    };
    let map = Clipmap {
        layout,
        levels: vec![Default::default()],
        global: Default::default(),
        spheres: vec![Vec::new()],
        global_spheres: Vec::new(),
    };
    let centre = frame.direction(c[0] as f64 * s, c[1] as f64 * s) * MARS_RADIUS_M;
    let camera = Scene::builtin("mars-noon")
        .unwrap()
        .camera
        .place(MARS_RADIUS_M, 0.0);
    let mut camera = camera;
    camera.eye = centre + DVec3::splat(1.0);
    let u = FrameUniform::new(&map, &camera, &lighting(&camera));
    let mut worst: f64 = 0.0;
    let mut naive_worst: f64 = 0.0;
    for (i, j, h) in [
        (0, 0, 4000.0),
        (17, -90, 4012.5),
        (128, 128, -3.25),
        (-77, 5, 4100.0),
    ] {
        let exact = frame.direction((c[0] + i) as f64 * s, (c[1] + j) as f64 * s)
            * (MARS_RADIUS_M + h)
            - centre;
        let got = aresky_scene::clipmap::gpu::level_offset(
            &u,
            &u.levels[0],
            Vec2::new(i as f32, j as f32),
            h as f32,
        );
        worst = worst.max((got.as_dvec3() - exact).length());
        // Positions in f32 relative to the planet's centre, as a naive
        // shader would hold them.
        let p = (frame.direction((c[0] + i) as f64 * s, (c[1] + j) as f64 * s)
            * (MARS_RADIUS_M + h))
            .as_vec3();
        naive_worst = naive_worst.max(((p - centre.as_vec3()).as_dvec3() - exact).length());
    }
    println!(
        "f32 offset error: {:.2e} m (naive f32: {:.2} m)",
        worst, naive_worst
    );
    assert!(worst < 0.01, "the offset formula loses {worst} m");
    assert!(
        naive_worst > 0.05,
        "the naive form should lose precision here"
    );
}
