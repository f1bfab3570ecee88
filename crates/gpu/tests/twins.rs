//! The WGSL functions of `shaders/atmosphere/` and of the display
//! (`aresky_frame`'s `display.wgsl`) against their Rust twins of the same
//! names (`aresky_gpu::twin`): each function over a grid of inputs on the
//! GPU (lavapipe in CI), compared with the Rust function in f64.
//!
//! The bound is a relative error of 1e-5 where the function is well
//! conditioned in f32. Where it is not, the bound says why: distances along
//! rays are differences of radii (~3.4e6 m on Mars, f32 steps of 0.25 m),
//! so they are held to 1e-5 of the radius; polynomial fits are compared in
//! absolute terms on their unit range.

mod common;

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::math;
use aresky_atmosphere::physics::phase;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_atmosphere::tables::parameterization as param;
use aresky_atmosphere::tables::TableResolution;
use aresky_gpu::twin::run_twin;
use aresky_gpu::{GpuAtmosphere, GpuContext};
use common::{check_rows, f32_rows, integrated_model, small_model, Bound, F32};
use glam::DVec3;

/// Runs `body` on the GPU over `inputs` and checks each output component
/// `k < outputs` against `cpu` within `bound` (|Δ| ≤ rel |cpu| + abs).
fn check(
    (ctx, atmosphere): (&GpuContext, &GpuAtmosphere),
    name: &str,
    body: &str,
    inputs: &[[f64; 4]],
    outputs: usize,
    bound: Bound,
    cpu: impl Fn([f64; 4]) -> [f64; 4],
) {
    let rows = f32_rows(inputs);
    let gpu = run_twin(&ctx.device, &ctx.queue, atmosphere, body, &rows)
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    check_rows(name, (&rows, &gpu), outputs, (bound, &|_| 1.0), cpu);
}

/// (a, b) on an n × n grid, a from `a` and b from `b` (inclusive).
fn grid2(n: usize, a: (f64, f64), b: (f64, f64)) -> Vec<[f64; 4]> {
    let at = |(lo, hi): (f64, f64), i: usize| lo + (hi - lo) * i as f64 / (n - 1) as f64;
    (0..n * n)
        .map(|i| [at(a, i / n), at(b, i % n), 0.0, 0.0])
        .collect()
}

fn v3(v: DVec3) -> [f64; 4] {
    [v.x, v.y, v.z, 0.0]
}

/// `atmospheres/examples/mars-two-term-hg.toml` (two-term Henyey–Greenstein
/// aerosols), small tables.
fn two_term_model() -> AtmosphereModel {
    let params = common::two_term_params();
    let settings = PrecomputeSettings {
        resolution: TableResolution::small(),
        ..PrecomputeSettings::with_orders(2)
    };
    let tables = precompute(&params, &settings, &|_| {}).unwrap();
    AtmosphereModel::new(params, tables)
}

#[test]
fn phase_functions_match_their_rust_twins() {
    let Some(ctx) = aresky_gpu::test_context() else {
        return;
    };
    let model = small_model("mars", 2);
    let atm = GpuAtmosphere::upload(&ctx.device, &ctx.queue, model).unwrap();
    // (g, ν) away from |g| → 1 at ν = 1, where HG is 1/(1 − g)² and f32's
    // 1 − 2gν + g² cancels.
    let g_nu = grid2(12, (-0.8, 0.85), (-1.0, 0.99));
    check(
        (&ctx, &atm),
        "rayleigh_phase",
        "return vec4<f32>(rayleigh_phase(x.y), 0.0, 0.0, 0.0);",
        &g_nu,
        1,
        F32,
        |x| [phase::rayleigh_phase(x[1]), 0.0, 0.0, 0.0],
    );
    check(
        (&ctx, &atm),
        "cornette_shanks_phase",
        "return vec4<f32>(cornette_shanks_phase(vec3<f32>(x.x), x.y), 0.0);",
        &g_nu,
        3,
        F32,
        |x| [phase::cornette_shanks_phase(x[0], x[1]); 4],
    );
    check(
        (&ctx, &atm),
        "henyey_greenstein_phase",
        "return vec4<f32>(henyey_greenstein_phase(vec3<f32>(x.x), x.y), 0.0);",
        &g_nu,
        3,
        F32,
        |x| [phase::henyey_greenstein_phase(x[0], x[1]); 4],
    );
    // (g1, g2, α, ν): a forward and a backward lobe.
    let two: Vec<[f64; 4]> = grid2(12, (0.2, 0.85), (-1.0, 0.99))
        .into_iter()
        .enumerate()
        .map(|(i, r)| {
            [
                r[0],
                -0.6 + 0.1 * (i % 7) as f64,
                (i % 11) as f64 / 10.0,
                r[1],
            ]
        })
        .collect();
    check(
        (&ctx, &atm),
        "two_term_henyey_greenstein_phase",
        "return vec4<f32>(two_term_henyey_greenstein_phase(vec3<f32>(x.x), vec3<f32>(x.y), vec3<f32>(x.z), x.w), 0.0);",
        &two,
        3,
        F32,
        |x| [phase::two_term_henyey_greenstein_phase(x[0], x[1], x[2], x[3]); 4],
    );
    // `mars`'s Mie dust: a tabulated phase function, through the switch.
    let nus: Vec<[f64; 4]> = (0..200)
        .map(|i| [1.0 - 2.0 * (i as f64 / 199.0).powi(2), 0.0, 0.0, 0.0])
        .collect();
    check(
        (&ctx, &atm),
        "mie_phase (tabulated)",
        "return vec4<f32>(mie_phase(x.x), 0.0);",
        &nus,
        3,
        F32,
        |x| v3(model.params.mie_phase(x[0])),
    );
    // The two-term phase function through the atmosphere's constants.
    let two_model = two_term_model();
    let two_atm = GpuAtmosphere::upload(&ctx.device, &ctx.queue, &two_model).unwrap();
    check(
        (&ctx, &two_atm),
        "mie_phase (two-term Henyey–Greenstein)",
        "return vec4<f32>(mie_phase(x.x), 0.0);",
        &nus,
        3,
        F32,
        |x| v3(two_model.params.mie_phase(x[0])),
    );
}

#[test]
fn math_and_geometry_match_their_rust_twins() {
    let Some(ctx) = aresky_gpu::test_context() else {
        return;
    };
    let model = small_model("mars", 2);
    let atm = GpuAtmosphere::upload(&ctx.device, &ctx.queue, model).unwrap();
    let unit: Vec<[f64; 4]> = (0..101)
        .map(|i| [-1.0 + 0.02 * i as f64, 0.0, 0.0, 0.0])
        .collect();
    // Polynomial fits of |error| ~1e-7 rad: compared in absolute terms.
    let angle = Bound {
        rel: 0.0,
        abs: 2e-6,
    };
    check(
        (&ctx, &atm),
        "acos_poly",
        "return vec4<f32>(acos_poly(x.x), 0.0, 0.0, 0.0);",
        &unit,
        1,
        angle,
        |x| [math::acos_poly(x[0]), 0.0, 0.0, 0.0],
    );
    check(
        (&ctx, &atm),
        "atan_poly",
        "return vec4<f32>(atan_poly(x.x), 0.0, 0.0, 0.0);",
        &unit,
        1,
        angle,
        |x| [math::atan_poly(x[0]), 0.0, 0.0, 0.0],
    );
    let cs = grid2(11, (-1.0, 1.0), (0.0, 1.0));
    check(
        (&ctx, &atm),
        "angle_from_cos_sin",
        "return vec4<f32>(angle_from_cos_sin(x.x, x.y), 0.0, 0.0, 0.0);",
        &cs,
        1,
        angle,
        |x| [math::angle_from_cos_sin(x[0], x[1]), 0.0, 0.0, 0.0],
    );
    let shell = model.params.shell();
    let (bottom, top) = (model.params.bottom_radius_m, model.params.top_radius_m);
    // (r, μ) from the ground to the top, away from grazing rays (there the
    // distance's condition number grows without bound).
    let r_mu: Vec<[f64; 4]> = grid2(12, (bottom + 10.0, top - 10.0), (-1.0, 1.0))
        .into_iter()
        .filter(|x| (x[1] - shell.mu_horizon(x[0])).abs() > 0.02)
        .collect();
    let metres = Bound {
        rel: 1e-5,
        abs: 1e-5 * bottom,
    };
    check(
        (&ctx, &atm),
        "distance_to_top_boundary",
        "return vec4<f32>(distance_to_top_boundary(x.x, x.y), 0.0, 0.0, 0.0);",
        &r_mu,
        1,
        metres,
        |x| [shell.distance_to_top_boundary(x[0], x[1]), 0.0, 0.0, 0.0],
    );
    let down: Vec<[f64; 4]> = r_mu
        .iter()
        .copied()
        .filter(|x| shell.ray_intersects_ground(x[0], x[1]))
        .collect();
    assert!(down.len() > 10);
    check(
        (&ctx, &atm),
        "distance_to_bottom_boundary",
        "return vec4<f32>(distance_to_bottom_boundary(x.x, x.y), 0.0, 0.0, 0.0);",
        &down,
        1,
        metres,
        |x| [shell.distance_to_bottom_boundary(x[0], x[1]), 0.0, 0.0, 0.0],
    );
    check(
        (&ctx, &atm),
        "ray_intersects_ground",
        "return vec4<f32>(select(0.0, 1.0, ray_intersects_ground(x.x, x.y)), 0.0, 0.0, 0.0);",
        &r_mu,
        1,
        Bound { rel: 0.0, abs: 0.0 },
        |x| {
            let hit = shell.ray_intersects_ground(x[0], x[1]);
            [if hit { 1.0 } else { 0.0 }, 0.0, 0.0, 0.0]
        },
    );
    let radii: Vec<[f64; 4]> = (0..50)
        .map(|i| {
            [
                bottom + 1.0 + (top - bottom - 2.0) * i as f64 / 49.0,
                0.0,
                0.0,
                0.0,
            ]
        })
        .collect();
    check(
        (&ctx, &atm),
        "mu_horizon",
        "return vec4<f32>(mu_horizon(x.x), 0.0, 0.0, 0.0);",
        &radii,
        1,
        Bound {
            rel: 1e-4,
            abs: 1e-6,
        },
        |x| [shell.mu_horizon(x[0]), 0.0, 0.0, 0.0],
    );
    // (r, μ, d): the point 0–100 km along the ray.
    let along: Vec<[f64; 4]> = r_mu
        .iter()
        .enumerate()
        .map(|(i, x)| [x[0], x[1], 1000.0 * (i % 100) as f64, 0.0])
        .collect();
    check(
        (&ctx, &atm),
        "point_along_ray",
        "return vec4<f32>(point_along_ray(x.x, x.y, x.z), 0.0, 0.0);",
        &along,
        2,
        Bound {
            rel: 1e-5,
            abs: 1e-5,
        },
        |x| {
            let (r, mu) = shell.point_along_ray(x[0], x[1], x[2]);
            [r, mu, 0.0, 0.0]
        },
    );
}

#[test]
fn parameterisations_match_their_rust_twins() {
    let Some(ctx) = aresky_gpu::test_context() else {
        return;
    };
    let model = small_model("mars", 2);
    let atm = GpuAtmosphere::upload(&ctx.device, &ctx.queue, model).unwrap();
    let unit: Vec<[f64; 4]> = (0..101).map(|i| [0.01 * i as f64, 0.0, 0.0, 0.0]).collect();
    check(
        (&ctx, &atm),
        "unit_from_sky_distance",
        "return vec4<f32>(unit_from_sky_distance(x.x), 0.0, 0.0, 0.0);",
        &unit,
        1,
        Bound {
            rel: 1e-5,
            abs: 1e-6,
        },
        |x| [param::unit_from_sky_distance(x[0]), 0.0, 0.0, 0.0],
    );
    check(
        (&ctx, &atm),
        "sky_distance_from_unit",
        "return vec4<f32>(sky_distance_from_unit(x.x), 0.0, 0.0, 0.0);",
        &unit,
        1,
        Bound {
            rel: 1e-5,
            abs: 1e-6,
        },
        |x| [param::sky_distance_from_unit(x[0]), 0.0, 0.0, 0.0],
    );
    check(
        (&ctx, &atm),
        "blend_mu_s_units",
        "return vec4<f32>(blend_mu_s_units(x.x, 1.0 - x.x), 0.0, 0.0, 0.0);",
        &unit,
        1,
        Bound {
            rel: 1e-5,
            abs: 1e-6,
        },
        |x| [param::blend_mu_s_units(x[0], 1.0 - x[0]), 0.0, 0.0, 0.0],
    );
    check(
        (&ctx, &atm),
        "unit_from_azimuth",
        "return vec4<f32>(unit_from_azimuth(2.0 * x.x - 1.0), 0.0, 0.0, 0.0);",
        &unit,
        1,
        Bound {
            rel: 0.0,
            abs: 2e-6,
        },
        |x| [param::unit_from_azimuth(2.0 * x[0] - 1.0), 0.0, 0.0, 0.0],
    );
    // (μ, μs, ν) of real geometries: view and sun at zenith angles a and
    // b, azimuth c apart.
    let geometries: Vec<[f64; 4]> = (0..343)
        .map(|i| {
            let (a, b, c) = (i % 7, (i / 7) % 7, i / 49);
            let (ta, tb) = (0.1 + 0.45 * a as f64, 0.1 + 0.45 * b as f64);
            let phi = 0.2 + 0.45 * c as f64;
            let nu = ta.cos() * tb.cos() + ta.sin() * tb.sin() * phi.cos();
            [ta.cos(), tb.cos(), nu, 0.0]
        })
        .collect();
    check(
        (&ctx, &atm),
        "cos_sun_azimuth",
        "return vec4<f32>(cos_sun_azimuth(x.x, x.y, x.z), 0.0, 0.0, 0.0);",
        &geometries,
        1,
        Bound {
            rel: 1e-4,
            abs: 1e-5,
        },
        |x| [param::cos_sun_azimuth(x[0], x[1], x[2]), 0.0, 0.0, 0.0],
    );
    let tgrid = model.transmittance_grid();
    let shell = model.params.shell();
    let (bottom, top) = (model.params.bottom_radius_m, model.params.top_radius_m);
    let r_mu: Vec<[f64; 4]> = grid2(12, (bottom + 10.0, top - 10.0), (-1.0, 1.0))
        .into_iter()
        .filter(|x| !shell.ray_intersects_ground(x[0], x[1]))
        .collect();
    check(
        (&ctx, &atm),
        "transmittance_unit_from_r_mu",
        "return vec4<f32>(transmittance_unit_from_r_mu(x.x, x.y), 0.0, 0.0);",
        &r_mu,
        2,
        Bound {
            rel: 1e-4,
            abs: 1e-5,
        },
        |x| {
            let (u, v) = tgrid.unit_from_r_mu(x[0], x[1]);
            [u, v, 0.0, 0.0]
        },
    );
    let sgrid = model.scattering_grid();
    check(
        (&ctx, &atm),
        "unit_from_r",
        "return vec4<f32>(unit_from_r(x.x), 0.0, 0.0, 0.0);",
        &r_mu,
        1,
        Bound {
            rel: 1e-4,
            abs: 1e-5,
        },
        |x| [sgrid.unit_from_r(x[0]), 0.0, 0.0, 0.0],
    );
    let mu_s: Vec<[f64; 4]> = (0..60)
        .map(|i| {
            [
                model.params.mu_s_min() + (1.0 - model.params.mu_s_min()) * i as f64 / 59.0,
                0.0,
                0.0,
                0.0,
            ]
        })
        .collect();
    check(
        (&ctx, &atm),
        "unit_from_mu_s",
        "return vec4<f32>(unit_from_mu_s(x.x), 0.0, 0.0, 0.0);",
        &mu_s,
        1,
        Bound {
            rel: 1e-4,
            abs: 1e-5,
        },
        |x| [sgrid.unit_from_mu_s(x[0]), 0.0, 0.0, 0.0],
    );
    check(
        (&ctx, &atm),
        "shadow_weight",
        "return vec4<f32>(shadow_weight(x.x), 0.0, 0.0, 0.0);",
        &mu_s,
        1,
        Bound {
            rel: 1e-5,
            abs: 1e-6,
        },
        |x| {
            [
                aresky_atmosphere::tables::grid::shadow_weight(x[0]),
                0.0,
                0.0,
                0.0,
            ]
        },
    );
    let igrid = model.irradiance_grid();
    let r_mu_s: Vec<[f64; 4]> = grid2(10, (bottom, top), (-0.2, 1.0));
    check(
        (&ctx, &atm),
        "irradiance_unit_from_r_mu_s",
        "return vec4<f32>(irradiance_unit_from_r_mu_s(x.x, x.y), 0.0, 0.0);",
        &r_mu_s,
        2,
        Bound {
            rel: 1e-4,
            abs: 1e-5,
        },
        |x| {
            let (u, v) = igrid.unit_from_r_mu_s(x[0], x[1]);
            [u, v, 0.0, 0.0]
        },
    );
}

#[test]
fn table_lookups_match_their_rust_twins() {
    let Some(ctx) = aresky_gpu::test_context() else {
        return;
    };
    let model = small_model("mars", 2);
    let atm = GpuAtmosphere::upload(&ctx.device, &ctx.queue, model).unwrap();
    let (bottom, top) = (model.params.bottom_radius_m, model.params.top_radius_m);
    let shell = model.params.shell();
    let r_mu: Vec<[f64; 4]> = grid2(12, (bottom + 10.0, top - 10.0), (-1.0, 1.0))
        .into_iter()
        .filter(|x| (x[1] - shell.mu_horizon(x[0])).abs() > 0.02)
        .collect();
    // The tables are f32 on both sides; the GPU interpolates in f32.
    let table = Bound {
        rel: 1e-4,
        abs: 1e-7,
    };
    check(
        (&ctx, &atm),
        "transmittance_to_top",
        "return vec4<f32>(transmittance_to_top(x.x, x.y), 0.0);",
        &r_mu,
        3,
        table,
        |x| v3(model.transmittance_to_top(x[0], x[1])),
    );
    check(
        (&ctx, &atm),
        "transmittance_to_sun",
        "return vec4<f32>(transmittance_to_sun(x.x, x.y), 0.0);",
        &r_mu,
        3,
        table,
        |x| v3(model.transmittance_to_sun(x[0], x[1])),
    );
    // Sky irradiance on a horizontal surface: (r, μs).
    let r_mu_s = grid2(10, (bottom, top), (-0.2, 1.0));
    check(
        (&ctx, &atm),
        "irradiance",
        "return vec4<f32>(irradiance(x.x, x.y), 0.0);",
        &r_mu_s,
        3,
        Bound {
            rel: 1e-4,
            abs: 1e-9,
        },
        |x| {
            v3(aresky_atmosphere::tables::lookup::irradiance(
                &model.tables.irradiance,
                model.irradiance_grid(),
                x[0],
                x[1],
            ))
        },
    );
}

/// The sky's radiance, the tables' 4D lookup with its (μs, ν) blend: a
/// camera at altitude x (m), a view at zenith angle y, the sun at zenith
/// angle z and azimuth w from the view (radians).
const SKY_BODY: &str = "
    let camera = vec3<f32>(0.0, 0.0, atmosphere.bottom_radius + x.x);
    let view = vec3<f32>(sin(x.y), 0.0, cos(x.y));
    let sun = vec3<f32>(sin(x.z) * cos(x.w), sin(x.z) * sin(x.w), cos(x.z));
    return vec4<f32>(sky_radiance(camera, view, sun).radiance, 0.0);";

fn sky_geometry(model: &AtmosphereModel, x: [f64; 4]) -> (DVec3, DVec3, DVec3) {
    // The GPU builds the camera in f32 from the f32 bottom radius.
    let bottom = model.params.bottom_radius_m as f32 as f64;
    let camera = DVec3::new(0.0, 0.0, bottom + x[0]);
    let view = DVec3::new(x[1].sin(), 0.0, x[1].cos());
    let sun = DVec3::new(x[2].sin() * x[3].cos(), x[2].sin() * x[3].sin(), x[2].cos());
    (camera, view, sun)
}

#[test]
fn the_sky_radiance_matches_its_rust_twin() {
    let Some(ctx) = aresky_gpu::test_context() else {
        return;
    };
    let model = small_model("mars", 2);
    let atm = GpuAtmosphere::upload(&ctx.device, &ctx.queue, model).unwrap();
    // Views from 2 m and 10 km, 10–80° from the zenith (away from the
    // horizon's split), suns 20–95° from the zenith, every azimuth.
    let cases: Vec<[f64; 4]> = (0..2 * 4 * 5 * 7)
        .map(|i| {
            let alt = [2.0, 10_000.0][i % 2];
            let view = [10.0f64, 35.0, 60.0, 80.0][(i / 2) % 4].to_radians();
            let sun = [20.0f64, 45.0, 70.0, 85.0, 95.0][(i / 8) % 5].to_radians();
            let az = (5.0 + 29.0 * (i / 40) as f64).to_radians();
            [alt, view, sun, az]
        })
        .collect();
    // f32 texel weights, and geometric means of radiances that span 10⁶
    // between texels at twilight: 1e-4 (measured on lavapipe: 1.2e-5), and
    // 1e-12 of the noon zenith's radiance where the sky is dark.
    let noon = model.sky_radiance(DVec3::Z * model.params.bottom_radius_m, DVec3::Z, DVec3::Z);
    let bound = Bound {
        rel: 1e-4,
        abs: 1e-12 * noon.radiance.max_element(),
    };
    check(
        (&ctx, &atm),
        "sky_radiance",
        SKY_BODY,
        &cases,
        3,
        bound,
        |x| {
            let (c, v, s) = sky_geometry(model, x);
            v3(model.sky_radiance(c, v, s).radiance)
        },
    );
}

/// Single scattering integrated along each ray (`evaluate::single`): the
/// shadow's crossings and the integral from a camera at radius x (m), a
/// view of zenith cosine y, the sun at zenith cosine z, view–sun cosine w,
/// to the ray's nearest boundary; then the sky's radiance of a model that
/// integrates it (tables of multiple scattering alone), twilight included.
#[test]
fn integrated_single_scattering_matches_its_rust_twin() {
    let Some(ctx) = aresky_gpu::test_context() else {
        return;
    };
    let model = common::integrated_model("mars", 2);
    let atm = GpuAtmosphere::upload(&ctx.device, &ctx.queue, model).unwrap();
    assert!(atm.single_integrated);
    let shell = model.params.shell();
    let bottom = model.params.bottom_radius_m;
    // Rays from 2 m, 5 km and 60 km up, up and down, suns from 30° above
    // to 15° below the horizon, views toward and away from the sun (ν from
    // the view's and the sun's zenith angles and their azimuth).
    let mut cases = Vec::new();
    for alt in [2.0, 5_000.0, 60_000.0] {
        for mu in [-0.6, -0.1, 0.02, 0.3, 0.9] {
            for mu_s in [0.5, 0.1, -0.02, -0.1, -0.25] {
                for az in [0.0f64, 60.0, 120.0, 180.0] {
                    let (sv, ss) = ((1.0f64 - mu * mu).sqrt(), (1.0f64 - mu_s * mu_s).sqrt());
                    let nu = mu * mu_s + sv * ss * az.to_radians().cos();
                    cases.push([bottom + alt, mu, mu_s, nu]);
                }
            }
        }
    }
    let to_boundary = |x: [f64; 4]| {
        let ground = shell.ray_intersects_ground(x[0], x[1]);
        shell.distance_to_nearest_boundary(x[0], x[1], ground)
    };
    // The crossings are roots of a quadratic in f32 from radii of 3.4e6 m:
    // held to 1e-5 of the radius, and only where they exist on both sides
    // (a graze within f32's resolution of the edge may have one on one).
    let crossings = run_twin(
        &ctx.device,
        &ctx.queue,
        &atm,
        "let d = distance_to_nearest_boundary(x.x, x.y, ray_intersects_ground(x.x, x.y));
        return vec4<f32>(shadow_crossings(x.x, x.y, x.z, x.w, d), 0.0, 0.0);",
        &f32_rows(&cases),
    )
    .unwrap();
    let mut found = 0;
    for (x, g) in cases.iter().zip(&crossings) {
        let cpu = aresky_atmosphere::evaluate::single::shadow_crossings(
            x[0],
            x[1],
            x[2],
            x[3],
            bottom,
            to_boundary(*x),
        );
        for (c, g) in cpu.iter().zip(g) {
            if c.is_finite() && *g >= 0.0 {
                found += 1;
                assert!((c - *g as f64).abs() <= 1e-5 * bottom, "{x:?}: {c} vs {g}");
            }
        }
    }
    assert!(found >= 20, "only {found} crossings on both sides");
    // The integral over the GPU's own ray length: a ray 3 m long from 2 m
    // up has its length from radii of 3.4e6 m in f32 (0.25 m steps).
    let rows = f32_rows(&cases);
    let lengths = run_twin(
        &ctx.device,
        &ctx.queue,
        &atm,
        "return vec4<f32>(distance_to_nearest_boundary(x.x, x.y, ray_intersects_ground(x.x, x.y)), 0.0, 0.0, 0.0);",
        &rows,
    )
    .unwrap();
    let length_of = |x: [f64; 4]| {
        let i = rows
            .iter()
            .position(|r| r.iter().zip(x).all(|(a, b)| *a as f64 == b))
            .expect("a case's row");
        lengths[i][0] as f64
    };
    // f32 along the ray's nodes (optical depths to e⁻¹⁰ and the sun's
    // table): 1e-4 relative (measured on lavapipe: 1e-5), and 1e-9 of the
    // noon zenith where the planet's shadow leaves almost nothing.
    let noon = model.single_scattering(
        bottom,
        1.0,
        1.0,
        1.0,
        shell.distance_to_top_boundary(bottom, 1.0),
    );
    check(
        (&ctx, &atm),
        "single_scattering",
        "let d = distance_to_nearest_boundary(x.x, x.y, ray_intersects_ground(x.x, x.y));
        return vec4<f32>(single_scattering(x.x, x.y, x.z, x.w, d), 0.0);",
        &cases,
        3,
        Bound {
            rel: 1e-4,
            abs: 1e-9 * noon.max_element(),
        },
        |x| v3(model.single_scattering(x[0], x[1], x[2], x[3], length_of(x))),
    );
    // The sky functions add it: the sky's radiance under suns up to 12°
    // below the horizon, as the_sky_radiance_matches_its_rust_twin (1e-4,
    // measured 1e-5).
    let cases: Vec<[f64; 4]> = (0..2 * 4 * 6 * 7)
        .map(|i| {
            let alt = [2.0, 10_000.0][i % 2];
            let view = [10.0f64, 35.0, 60.0, 80.0][(i / 2) % 4].to_radians();
            let sun = [20.0f64, 45.0, 70.0, 85.0, 95.0, 102.0][(i / 8) % 6].to_radians();
            let az = (5.0 + 29.0 * (i / 48) as f64).to_radians();
            [alt, view, sun, az]
        })
        .collect();
    let noon = model.sky_radiance(DVec3::Z * bottom, DVec3::Z, DVec3::Z);
    check(
        (&ctx, &atm),
        "sky_radiance (single scattering integrated)",
        SKY_BODY,
        &cases,
        3,
        Bound {
            rel: 1e-4,
            abs: 1e-9 * noon.radiance.max_element(),
        },
        |x| {
            let (c, v, s) = sky_geometry(model, x);
            v3(model.sky_radiance(c, v, s).radiance)
        },
    );
}

/// The display's tone curves, sRGB encoding and dither noise
/// (`display.wgsl`, `aresky_frame::tonemap`).
#[test]
fn display_functions_match_their_rust_twins() {
    use aresky_frame::tonemap::{hash, srgb_encode, triangular_noise, ToneMapper};
    let Some(ctx) = aresky_gpu::test_context() else {
        return;
    };
    let source = aresky_frame::gpu::display::display_wgsl();
    let run = |name: &str, body: &str, inputs: &[[f32; 4]]| {
        let out = aresky_gpu::twin::run_twin_in(&ctx.device, &ctx.queue, &source, body, inputs)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        println!("{name}: {} inputs", inputs.len());
        out
    };
    // (mapper code, exposed radiance) for each curve, 0 to 20.
    let curves: Vec<[f32; 4]> = (0..4 * 201)
        .map(|i| [(i / 201) as f32, 0.1 * (i % 201) as f32, 0.0, 0.0])
        .collect();
    let out = run(
        "apply",
        "return vec4<f32>(apply(u32(x.x), x.y), 0.0, 0.0, 0.0);",
        &curves,
    );
    for (x, g) in curves.iter().zip(&out) {
        let want = ToneMapper::ALL[x[0] as usize].apply(x[1]);
        assert!(
            (g[0] - want).abs() <= 1e-6 + 1e-5 * want.abs(),
            "apply({x:?}): GPU {}, Rust {want}",
            g[0]
        );
    }
    let unit: Vec<[f32; 4]> = (0..=1000)
        .map(|i| [i as f32 / 1000.0, 0.0, 0.0, 0.0])
        .collect();
    let out = run(
        "srgb_encode",
        "return vec4<f32>(srgb_encode(x.x), 0.0, 0.0, 0.0);",
        &unit,
    );
    for (x, g) in unit.iter().zip(&out) {
        let want = srgb_encode(x[0]);
        // pow in f32 on the GPU: 2e-6 of the unit range.
        assert!(
            (g[0] - want).abs() <= 2e-6,
            "srgb_encode({}): GPU {}, Rust {want}",
            x[0],
            g[0]
        );
    }
    // Integer hashes: exactly equal (as bits, carried in a float's bits;
    // from 0x40000000 up, normal floats that no GPU flushes to zero).
    let bits = |v: u32| f32::from_bits(0x4000_0000 + v);
    let pixels: Vec<[f32; 4]> = (0..500u32)
        .map(|i| [bits(i * 7919), bits(i % 37), bits(i % 3), 0.0])
        .collect();
    let out = run(
        "hash, triangular_noise",
        "let v = bitcast<vec4<u32>>(x);
         return vec4<f32>(bitcast<f32>(hash(v.x)), triangular_noise(v.x, v.y, v.z), 0.0, 0.0);",
        &pixels,
    );
    for (x, g) in pixels.iter().zip(&out) {
        let (a, b, c) = (x[0].to_bits(), x[1].to_bits(), x[2].to_bits());
        assert_eq!(g[0].to_bits(), hash(a), "hash({a})");
        assert_eq!(
            g[1],
            triangular_noise(a, b, c),
            "triangular_noise({a}, {b}, {c})"
        );
    }
}

/// `phase_convolution_at` (the pass's K(ν) of the Mie quotient) against
/// `PhaseConvolution::at` of the tables' shape, over every angle: from the
/// forward peak of the truncated dust through its backscatter. Relative
/// 1e-4: the shape is read linearly between angles 0.1° apart, and an
/// f32 angle near the peak moves the reading by its slope.
#[test]
fn phase_convolution_at_matches_its_rust_twin() {
    let Some(ctx) = aresky_gpu::test_context() else {
        return;
    };
    let model = integrated_model("mars", 2);
    let shape = &model.tables.mie_quotient.as_ref().unwrap().shape;
    let atm = GpuAtmosphere::upload(&ctx.device, &ctx.queue, model).unwrap();
    let nus: Vec<[f64; 4]> = (0..=400)
        .map(|i| {
            [
                (std::f64::consts::PI * i as f64 / 400.0).cos(),
                0.0,
                0.0,
                0.0,
            ]
        })
        .chain([0.9999, 0.99999, 1.0, -1.0].map(|nu| [nu, 0.0, 0.0, 0.0]))
        .collect();
    check(
        (&ctx, &atm),
        "phase_convolution_at",
        "return vec4<f32>(phase_convolution_at(x.x), 0.0);",
        &nus,
        3,
        Bound {
            rel: 1e-4,
            abs: 0.0,
        },
        |x| {
            let k = shape.at(x[0]);
            [k.x, k.y, k.z, 0.0]
        },
    );
}
