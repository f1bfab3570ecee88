//! The GPU pass against its CPU twin (aresky-composite) and the CPU probe,
//! on the same synthetic frames. Runs on lavapipe in CI
//! (ARESKY_REQUIRE_GPU=1).

mod common;

use aresky_composite::synthetic::{sphere_frame, SphereFrameSpec};
use aresky_composite::{composite, CompositeSettings, DepthConvention, Inputs, SurfaceMode};
use aresky_gpu::test_context;
use aresky_gpu::PassConfig;
use common::{
    gpu_composite, gpu_composite_shadowed, gpu_pass, gpu_pass_with, integrated_model, psnr,
    small_model,
};
use glam::{DVec3, DVec4};

const W: usize = 96;
const H: usize = 64;

/// Sun `elevation_deg` above the horizon of the camera (above the pole),
/// in the direction `azimuth_deg` from the view's +x.
fn sun(elevation_deg: f64, azimuth_deg: f64) -> DVec3 {
    let (e, a) = (elevation_deg.to_radians(), azimuth_deg.to_radians());
    DVec3::new(e.cos() * a.cos(), e.cos() * a.sin(), e.sin())
}

fn views() -> [(&'static str, SphereFrameSpec, DVec3); 3] {
    let r = small_model("mars-collienne", 2).params.bottom_radius_m;
    let base = SphereFrameSpec::new(W, H, r);
    [
        (
            "ground",
            SphereFrameSpec {
                altitude_m: 2.0,
                terrain_above_datum_m: -30.0,
                pitch_deg: -5.0,
                ..base
            },
            sun(40.0, 30.0),
        ),
        (
            "sunset",
            SphereFrameSpec {
                altitude_m: 300.0,
                terrain_above_datum_m: 200.0,
                pitch_deg: -2.0,
                ..base
            },
            sun(2.0, 5.0),
        ),
        (
            "orbit",
            SphereFrameSpec {
                altitude_m: 400_000.0,
                terrain_above_datum_m: 0.0,
                pitch_deg: 25.0,
                depth: DepthConvention::Standard,
                ..base
            },
            sun(20.0, -60.0),
        ),
    ]
}

#[test]
fn gpu_pass_matches_the_cpu_twin() {
    let Some(ctx) = test_context() else { return };
    println!("adapter: {}", ctx.describe());
    // The classic tables, and tables of multiple scattering alone with
    // single scattering integrated per ray (both sides).
    let models = [
        ("mars-collienne", small_model("mars-collienne", 2)),
        ("mars", small_model("mars", 2)),
        ("mars, single integrated", integrated_model("mars", 2)),
    ];
    for (preset, model) in models {
        let pass = gpu_pass(&ctx, model);
        for (name, spec, sun) in views() {
            for surface in [SurfaceMode::LitColor, SurfaceMode::Albedo] {
                let frame = sphere_frame(&SphereFrameSpec {
                    datum_radius_m: model.params.bottom_radius_m,
                    color: if surface == SurfaceMode::Albedo {
                        [0.3, 0.2, 0.1]
                    } else {
                        [0.05, 0.03, 0.02]
                    },
                    ..spec
                });
                let settings = CompositeSettings {
                    surface,
                    // The disc's radiance is 10⁴ × the sky's: it would set
                    // the PSNR's peak.
                    sun_disc: false,
                    ..CompositeSettings::new(sun)
                };
                // Albedo: terrain shadows in bands (full, partial, none),
                // the CPU's input and the GPU's normals' alpha.
                let visibility: Vec<f32> = (0..W * H)
                    .map(|i| [0.0, 0.4, 1.0][(i % W) * 3 / W])
                    .collect();
                let visibility = (surface == SurfaceMode::Albedo).then_some(&visibility[..]);
                let cpu = composite(
                    model,
                    &frame.camera,
                    &frame.planet,
                    &settings,
                    &Inputs {
                        color: &frame.color,
                        depth: &frame.depth,
                        normals: Some(&frame.normals),
                        sun_visibility: visibility,
                    },
                )
                .unwrap();
                let gpu = gpu_composite_shadowed(&ctx, &pass, &frame, &settings, visibility);
                let p = psnr(&gpu, &cpu);
                println!("{preset} {name} {surface:?}: PSNR {p:.1} dB");
                assert!(p >= 45.0, "{preset} {name} {surface:?}: PSNR {p:.1} dB");
            }
        }
    }
}

#[test]
fn sky_pixels_equal_the_cpu_probe() {
    let Some(ctx) = test_context() else { return };
    let model = small_model("mars", 2);
    println!(
        "hardware filtering: {}",
        aresky_gpu::tables::hardware_filtering(&ctx.device)
    );
    // Both ways of reading the tables: filtered samples and texel loads.
    for filtering in [true, false] {
        let pass = gpu_pass_with(
            &ctx,
            model,
            PassConfig {
                hardware_filtering: filtering,
                ..PassConfig::default()
            },
        );
        for (name, spec, sun) in views() {
            let frame = sphere_frame(&SphereFrameSpec {
                datum_radius_m: model.params.bottom_radius_m,
                ..spec
            });
            let settings = CompositeSettings {
                sun_disc: false,
                ..CompositeSettings::new(sun)
            };
            let img = gpu_composite(&ctx, &pass, &frame, &settings);
            let inv = (frame.camera.projection * frame.camera.view).inverse();
            let eye = frame.camera.view.inverse().w_axis.truncate();
            let cam = frame.planet.point_to_planet_m(eye);
            let (mut n, mut worst) = (0, 0.0f64);
            for y in (0..H).step_by(7) {
                for x in (0..W).step_by(11) {
                    let i = y * W + x;
                    if !frame.camera.depth.is_far(frame.depth[i]) {
                        continue;
                    }
                    let ndc = DVec4::new(
                        2.0 * (x as f64 + 0.5) / W as f64 - 1.0,
                        1.0 - 2.0 * (y as f64 + 0.5) / H as f64,
                        0.5,
                        1.0,
                    );
                    let p = inv * ndc;
                    let dir = (p.truncate() / p.w - eye).normalize();
                    let shell = model.params.shell();
                    let mu = dir.dot(cam.normalize());
                    if shell.ray_intersects_ground(cam.length(), mu) {
                        continue; // the fallback ground sphere, not sky
                    }
                    let want = model.sky_radiance(cam, dir, sun).radiance;
                    let got = DVec3::from_array(img.data[i].map(|v| v as f64));
                    let rel = ((got - want).abs() / want).max_element();
                    worst = worst.max(rel);
                    n += 1;
                }
            }
            println!("{name} (filtering {filtering}): {n} sky pixels, worst relative difference {worst:.2e}");
            assert!(n >= 5, "{name}: too few sky pixels ({n})");
            // f32 against f64: 3e-6–3e-5 with the sun's azimuth from the
            // ray's vectors (`sun_across`); 6e-5–1.8e-4 when it came from
            // acos of a rounded cosine.
            assert!(worst <= 1e-4, "{name}: {worst}");
        }
    }
}

#[test]
fn no_horizon_seam_on_the_gpu() {
    let Some(ctx) = test_context() else { return };
    let model = small_model("mars-collienne", 2);
    let pass = gpu_pass(&ctx, model);
    // A tall, narrow view straddling the horizon from 2 m above terrain
    // 20 m above the datum: the column goes from sky through the horizon
    // to ground.
    let h = 400;
    let frame = sphere_frame(&SphereFrameSpec {
        width: 4,
        height: h,
        datum_radius_m: model.params.bottom_radius_m,
        terrain_above_datum_m: 20.0,
        altitude_m: 22.0,
        pitch_deg: 0.0,
        fov_deg: 4.0,
        ..SphereFrameSpec::new(4, h, 0.0)
    });
    let settings = CompositeSettings {
        sun_disc: false,
        ..CompositeSettings::new(sun(30.0, 60.0))
    };
    let img = gpu_composite(&ctx, &pass, &frame, &settings);
    let column: Vec<f64> = (0..h).map(|y| img.data[y * 4 + 1][0] as f64).collect();
    let jumps: Vec<f64> = column.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    let first_ground = (0..h)
        .find(|&y| !frame.camera.depth.is_far(frame.depth[y * 4 + 1]))
        .expect("the view must show ground");
    // The jump at the silhouette (sky → ground surface colour) is real;
    // elsewhere no jump may exceed 4× the largest of its neighbours' plus
    // f32 noise (the difference of two lookups near the horizon: ~5e-4 of
    // the radiance; without the horizon band the seam is a factor of 8).
    for i in 2..jumps.len() - 2 {
        if (i as isize - first_ground as isize).abs() <= 1 {
            continue;
        }
        let around = jumps[i - 2]
            .max(jumps[i - 1])
            .max(jumps[i + 1])
            .max(jumps[i + 2]);
        assert!(
            jumps[i] <= 4.0 * around + 1e-3 * column[i].abs(),
            "seam at row {i}: jump {:.3e}, neighbours {:.3e}",
            jumps[i],
            around
        );
    }
}

#[test]
fn depth_conventions_and_units_give_the_same_gpu_image() {
    let Some(ctx) = test_context() else { return };
    let model = small_model("mars-collienne", 2);
    let pass = gpu_pass(&ctx, model);
    for (name, spec, sun) in views() {
        let settings = CompositeSettings {
            sun_disc: false,
            ..CompositeSettings::new(sun)
        };
        let render = |depth, unit_m| {
            let frame = sphere_frame(&SphereFrameSpec {
                datum_radius_m: model.params.bottom_radius_m,
                depth,
                unit_m,
                ..spec
            });
            gpu_composite(&ctx, &pass, &frame, &settings)
        };
        let standard = render(DepthConvention::Standard, 1.0);
        let reversed = render(DepthConvention::ReversedZ, 1.0);
        let km = render(DepthConvention::ReversedZ, 1000.0);
        let (p_rev, p_km) = (psnr(&reversed, &standard), psnr(&km, &reversed));
        println!("{name}: reversed-Z vs standard {p_rev:.1} dB, km vs m {p_km:.1} dB");
        assert!(p_rev >= 45.0 && p_km >= 45.0, "{name}: {p_rev} / {p_km}");
    }
}
