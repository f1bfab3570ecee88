//! The functions of `shaders/precompute/` against their Rust twins in
//! `aresky_atmosphere::precompute` and `params` (`aresky_gpu::twin::
//! run_precompute_twin`): the density profiles, the extinction, the ray's
//! points, the ladder of pieces, the optical depth, the path walk that every
//! scattering integral goes through, the table texels and the kernels' view
//! weights and Mie shape, each over a grid of inputs on the GPU (lavapipe in CI) against
//! the Rust function in f64.
//!
//! The bound is a relative error of 1e-5 where the function is well
//! conditioned in f32; where it is not, the bound says why.

mod common;

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::path::{
    ladder_piece_end, optical_depth, scattering_segments, trace_path, ExtinctionEnvelope,
};
use aresky_atmosphere::precompute::quadrature::{RayQuadrature, Segment};
use aresky_atmosphere::precompute::scattering_density::{PhaseKernels, ScatteringDensity};
use aresky_atmosphere::precompute::PrecomputeSettings;
use aresky_atmosphere::tables::parameterization::{clamp_nu, cos_azimuth_from_unit};
use aresky_atmosphere::tables::TableResolution;
use aresky_gpu::twin::run_precompute_twin;
use aresky_gpu::{GpuAtmosphere, GpuContext, GpuPrecomputer};
use common::{check_rows, f32_rows, small_model, Bound, F32};

/// What a twin runs on: the device, its precomputer, one atmosphere's
/// tables on the GPU and the model they came from.
struct Bench<'a> {
    precomputer: &'a GpuPrecomputer,
    atmosphere: GpuAtmosphere,
    model: &'a AtmosphereModel,
    settings: PrecomputeSettings,
}

impl<'a> Bench<'a> {
    fn new(ctx: &'a GpuContext, precomputer: &'a GpuPrecomputer, name: &str) -> Self {
        let model = small_model(name, 2);
        Bench {
            precomputer,
            atmosphere: GpuAtmosphere::upload(&ctx.device, &ctx.queue, model).unwrap(),
            model,
            settings: PrecomputeSettings {
                resolution: TableResolution::small(),
                ..PrecomputeSettings::with_orders(2)
            },
        }
    }

    fn params(&self) -> &AtmosphereParameters {
        &self.model.params
    }

    /// Runs `body` over `inputs` and checks output components `k <
    /// outputs` against `cpu` (given the inputs the GPU saw, rounded to
    /// f32) within `bound` (`common::check_rows`).
    fn check(
        &self,
        name: &str,
        body: &str,
        inputs: &[[f64; 4]],
        outputs: usize,
        bound: Bound,
        cpu: impl Fn([f64; 4]) -> [f64; 4],
    ) {
        self.check_scaled(name, body, inputs, outputs, bound, |_| 1.0, cpu)
    }

    /// [`Self::check`] with the absolute bound scaled per input row by
    /// `scale` (the conditioning of that row).
    #[allow(clippy::too_many_arguments)]
    fn check_scaled(
        &self,
        name: &str,
        body: &str,
        inputs: &[[f64; 4]],
        outputs: usize,
        bound: Bound,
        scale: impl Fn([f64; 4]) -> f64,
        cpu: impl Fn([f64; 4]) -> [f64; 4],
    ) {
        let rows = f32_rows(inputs);
        let gpu = run_precompute_twin(
            self.precomputer,
            &self.atmosphere,
            &self.settings,
            2,
            body,
            &rows,
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        let name = format!("{} {name}", self.params().name);
        check_rows(&name, (&rows, &gpu), outputs, (bound, &scale), cpu);
    }
}

fn setup() -> Option<(GpuContext, GpuPrecomputer)> {
    let ctx = aresky_gpu::test_context()?;
    let precomputer = GpuPrecomputer::new(&ctx.device, &ctx.queue);
    Some((ctx, precomputer))
}

/// Rays of the atmosphere (altitude m, μ, length m): from the ground, the
/// middle and near the top, up, grazing and down, to the nearest boundary.
fn rays(p: &AtmosphereParameters) -> Vec<[f64; 4]> {
    let shell = p.shell();
    let top = p.top_radius_m - p.bottom_radius_m;
    let mut out = Vec::new();
    for h in [0.0, 1.0, 0.02 * top, 0.3 * top, 0.9 * top] {
        let r = p.bottom_radius_m + h;
        for i in 0..=24 {
            let mu = -1.0 + 2.0 * i as f64 / 24.0;
            let ground = shell.ray_intersects_ground(r, mu);
            let d = if ground {
                shell.distance_to_bottom_boundary(r, mu)
            } else {
                shell.distance_to_top_boundary(r, mu)
            };
            out.push([h, mu, d, 0.0]);
        }
    }
    out
}

/// The WGSL of a ray's start at altitude x.x: r and ρ₀² (as a texel's,
/// from ρ, exact in f32 near the ground).
const RAY_START: &str = "let b = atmosphere.bottom_radius;
    let rho2 = x.x * (2.0 * b + x.x);
    let r = sqrt(rho2 + b * b);";

#[test]
fn medium_functions_match_their_rust_twins() {
    let Some((ctx, precomputer)) = setup() else {
        return;
    };
    for name in ["earth", "mars"] {
        let bench = Bench::new(&ctx, &precomputer, name);
        let p = bench.params();
        let top = p.top_radius_m - p.bottom_radius_m;
        let altitudes: Vec<[f64; 4]> = (0..=200)
            .map(|i| [top * i as f64 / 200.0, 0.0, 0.0, 0.0])
            .collect();
        let density = |c: Option<&aresky_atmosphere::params::density::DensityProfile>, h| {
            c.map_or(0.0, |d| d.density(h))
        };
        // A profile is clamped to [0, 1] and its layers meet where their
        // expressions agree, so the density's error is its f32 rounding at
        // the altitude (h ~1e5 m, f32 steps ~4e-3 m): 1e-5 of 1 at most.
        bench.check(
            "profile_density",
            "return vec4<f32>(profile_density(0u, x.x), profile_density(1u, x.x), profile_density(2u, x.x), 0.0);",
            &altitudes,
            3,
            Bound { rel: 1e-5, abs: 1e-6 },
            |x| {
                [
                    density(p.rayleigh.as_ref().map(|c| &c.density), x[0]),
                    density(p.mie.as_ref().map(|c| &c.density), x[0]),
                    density(p.absorption.as_ref().map(|c| &c.density), x[0]),
                    0.0,
                ]
            },
        );
        let beta = p.extinction_at(0.0).max_element();
        bench.check(
            "extinction_at",
            "return vec4<f32>(extinction_at(x.x), 0.0);",
            &altitudes,
            3,
            Bound {
                rel: 1e-5,
                abs: 1e-6 * beta,
            },
            |x| {
                let e = p.extinction_at(x[0]);
                [e.x, e.y, e.z, 0.0]
            },
        );
        // The ground's (and any radius') direct irradiance, W m⁻² nm⁻¹, from
        // the optical depth table (f32 on both sides, interpolated in f32
        // on the GPU: the table lookups' bound).
        let (bottom, top_r) = (p.bottom_radius_m, p.top_radius_m);
        let r_mu_s: Vec<[f64; 4]> = (0..=10)
            .flat_map(|i| {
                (0..=24).map(move |j| {
                    let r = bottom + (top_r - bottom) * i as f64 / 10.0;
                    [r, -0.2 + 1.2 * j as f64 / 24.0, 0.0, 0.0]
                })
            })
            .collect();
        let e0 = p.solar_irradiance.max_element();
        bench.check(
            "compute_direct_irradiance",
            "return vec4<f32>(compute_direct_irradiance(x.x, x.y), 0.0);",
            &r_mu_s,
            3,
            Bound {
                rel: 1e-4,
                abs: 1e-7 * e0,
            },
            |x| {
                let e = aresky_atmosphere::precompute::irradiance::compute_direct_irradiance(
                    p,
                    &bench.model.tables.optical_depth,
                    x[0],
                    x[1],
                );
                [e.x, e.y, e.z, 0.0]
            },
        );
    }
}

#[test]
fn path_functions_match_their_rust_twins() {
    let Some((ctx, precomputer)) = setup() else {
        return;
    };
    for name in ["earth", "mars-dust-storm"] {
        let bench = Bench::new(&ctx, &precomputer, name);
        let p = bench.params();
        let b = p.bottom_radius_m;
        let rays = rays(p);

        // point_at: radius and altitude at t along the ray. Radii are
        // ~6e6 m (f32 steps of 0.5 m): held to 1e-6 of the radius; the
        // altitude, from ρ², keeps its own precision.
        let points: Vec<[f64; 4]> = rays
            .iter()
            .flat_map(|x| (0..=4).map(move |k| [x[0], x[1], x[2] * k as f64 / 4.0, 0.0]))
            .collect();
        let point = |x: [f64; 4]| {
            let r = b + x[0];
            let t = x[2];
            let rho2 = t * t + 2.0 * r * x[1] * t + x[0] * (2.0 * b + x[0]);
            let r_t = (rho2.max(0.0) + b * b).sqrt();
            [r_t, rho2.max(0.0), r_t - b, 0.0]
        };
        bench.check(
            "point_at r, h",
            &format!(
                "{RAY_START}
    let p = point_at(r, x.y, rho2, x.z);
    return vec4<f32>(p.r, p.h, 0.0, 0.0);"
            ),
            &points,
            2,
            Bound {
                rel: 0.0,
                abs: 1e-6 * p.top_radius_m,
            },
            |x| {
                let q = point(x);
                [q[0], q[2], 0.0, 0.0]
            },
        );
        // ρ² = t² + 2 r μ t + ρ₀² is a sum of terms far larger than itself
        // near the ground: held to 4 f32 roundings of the largest term.
        bench.check_scaled(
            "point_at ρ²",
            &format!(
                "{RAY_START}
    let p = point_at(r, x.y, rho2, x.z);
    return vec4<f32>(p.rho * p.rho, 0.0, 0.0, 0.0);"
            ),
            &points,
            1,
            Bound {
                rel: 1e-5,
                abs: 4.0 * f32::EPSILON as f64,
            },
            |x| {
                let (r, t) = (b + x[0], x[2]);
                (t * t).max((2.0 * r * x[1] * t).abs()).max(x[0] * 2.0 * b)
            },
            |x| [point(x)[1], 0.0, 0.0, 0.0],
        );

        // ladder_piece_end over [0, len] from t0 = x.x, piece x.z, with
        // optical depth x.w over the interval: exact up to f32 rounding
        // of its arithmetic.
        let pieces: Vec<[f64; 4]> = [1e3, 8e4, 1.5e6]
            .iter()
            .flat_map(|&len| {
                [0.0, 0.01, 0.3, 0.9].iter().flat_map(move |&f| {
                    [0.0, 0.5, 3.0, 40.0]
                        .iter()
                        .flat_map(move |&tau| [0.0, 2.0, 63.0].map(|k| [f * len, len, k, tau]))
                })
            })
            .collect();
        bench.check(
            "ladder_piece_end",
            "let depth = x.w * x.x / x.y;
    return vec4<f32>(ladder_piece_end(x.x, 0.0, x.y, u32(x.z), x.y / 3.0, x.w, depth), 0.0, 0.0, 0.0);",
            &pieces,
            1,
            Bound { rel: 1e-6, abs: 0.0 },
            |x| {
                let (t0, len, k, tau) = (x[0], x[1], x[2] as usize, x[3]);
                let s = Segment { t0: 0.0, t1: len };
                let max_len = (len as f32 / 3.0) as f64;
                let depth = (tau as f32 * t0 as f32 / len as f32) as f64;
                [ladder_piece_end(t0, s, k, max_len, tau, depth), 0.0, 0.0, 0.0]
            },
        );

        // optical_depth over [0, d] (the transmittance table's quadrature):
        // each node's altitude carries the f32 rounding of the radius, so
        // the depth is held to 1e-5 relative and 1e-6 absolute.
        let quad = RayQuadrature::new(p, bench.settings.scattering_gauss_order);
        bench.check(
            "optical_depth",
            &format!(
                "{RAY_START}
    return vec4<f32>(optical_depth(r, x.y, rho2, x.z), 0.0);"
            ),
            &rays,
            3,
            Bound {
                rel: 1e-5,
                abs: 1e-6,
            },
            |x| {
                let tau = optical_depth(p, &quad, b + x[0], x[1], x[2]);
                [tau.x, tau.y, tau.z, 0.0]
            },
        );

        // The path walk (path::scattering_segments and trace_path): its
        // nodes' count, the length they cover and ∑ e^−τ w in the first
        // channel, which is every scattering integral's quadrature.
        let envelope = ExtinctionEnvelope::of(&[p]);
        let walk = |x: [f64; 4]| {
            let (r, mu, d) = (b + x[0], x[1], x[2]);
            let mut segs = Vec::new();
            scattering_segments(&envelope, p, &quad, r, mu, d, &mut segs);
            let mut nodes = Vec::new();
            trace_path(p, &quad, r, mu, &segs, &mut nodes);
            let length: f64 = nodes.iter().map(|n| n.weight).sum();
            let dimmed: f64 = nodes.iter().map(|n| n.transmittance().x * n.weight).sum();
            [nodes.len() as f64, length, dimmed, 0.0]
        };
        let body = format!(
            "{RAY_START}
    var w = path_walk(r, x.y, rho2, x.z);
    var out = vec4<f32>(0.0);
    while path_next(&w) {{
        out += vec4<f32>(1.0, w.weight, exp(-w.optical_depth.x) * w.weight, 0.0);
    }}
    return out;"
        );
        // The count may differ by a piece where f32 rounding moves a piece's
        // end across its interval's (the ladder ends an interval within
        // 1e-9 of its length): one piece, 4 nodes, either way.
        bench.check(
            "path_walk nodes",
            &body,
            &rays,
            1,
            Bound {
                rel: 0.0,
                abs: bench.settings.scattering_gauss_order as f64,
            },
            walk,
        );
        // The length covered and the dimmed length, as fractions of the
        // ray: sums of ~100 f32 terms, held to 1e-5.
        let fractions = |x: [f64; 4]| {
            let w = walk(x);
            [0.0, w[1] / x[2].max(1.0), w[2] / x[2].max(1.0), 0.0]
        };
        let fraction_body = format!(
            "{RAY_START}
    var w = path_walk(r, x.y, rho2, x.z);
    var out = vec4<f32>(0.0);
    while path_next(&w) {{
        out += vec4<f32>(0.0, w.weight, exp(-w.optical_depth.x) * w.weight, 0.0);
    }}
    return out / max(x.z, 1.0);"
        );
        bench.check(
            "path_walk length",
            &fraction_body,
            &rays,
            3,
            Bound {
                rel: 0.0,
                abs: 1e-5,
            },
            fractions,
        );
    }
}

#[test]
fn texel_functions_match_their_rust_twins() {
    let Some((ctx, precomputer)) = setup() else {
        return;
    };
    let bench = Bench::new(&ctx, &precomputer, "mars");
    let grid = bench.model.scattering_grid();
    let res = &bench.settings.resolution;
    let texels: Vec<[f64; 4]> = (0..res.scattering_r)
        .flat_map(|ir| (0..res.scattering_mu).map(move |imu| [ir as f64, imu as f64, 0.0, 0.0]))
        .collect();
    // texel_r: ρ on the grid, then √(ρ² + b²), rounded once in f32.
    bench.check(
        "texel_r",
        "return vec4<f32>(texel_r(u32(x.x)), 0.0, 0.0, 0.0);",
        &texels,
        1,
        F32,
        |x| [grid.texel_r(x[0] as usize), 0.0, 0.0, 0.0],
    );
    // texel_mu: a cosine from distances of ~1e5–1e6 m against r ~3.4e6 m,
    // in f32: 1e-5 absolute, and the ground flag exactly.
    bench.check(
        "texel_mu",
        "let m = texel_mu(texel_r(u32(x.x)), u32(x.y));
    return vec4<f32>(m.mu, select(0.0, 1.0, m.ground), 0.0, 0.0);",
        &texels,
        2,
        Bound {
            rel: 0.0,
            abs: 1e-5,
        },
        |x| {
            let (mu, ground) = grid.texel_mu(grid.texel_r(x[0] as usize), x[1] as usize);
            [mu, if ground { 1.0 } else { 0.0 }, 0.0, 0.0]
        },
    );
    // The scattering density's μ axis (uniform in the view zenith angle)
    // and its lookup weights at the texels, as index + fraction (a texel
    // read as the end of the interval below is the same point): 1e-3 of a
    // texel, where f32's acos of a cosine near ±1 loses most.
    bench.check(
        "density_texel_mu, density_r_mu_weights",
        "let mu = density_texel_mu(u32(x.y));
    let w = density_r_mu_weights(texel_r(u32(x.x)), mu);
    return vec4<f32>(mu, f32(w.imu) + w.fmu, f32(w.ir) + w.fr, 0.0);",
        &texels,
        3,
        Bound {
            rel: 0.0,
            abs: 1e-3,
        },
        |x| {
            let mu = grid.density_texel_mu(x[1] as usize);
            let w = grid.density_r_mu_weights(grid.texel_r(x[0] as usize), mu);
            [mu, w.imu as f64 + w.fmu, w.ir as f64 + w.fr, 0.0]
        },
    );
    let angles: Vec<[f64; 4]> = (0..res.scattering_mu_s)
        .flat_map(|imus| {
            (0..res.scattering_nu).flat_map(move |inu| {
                [-0.9, -0.2, 0.0, 0.5, 0.99].map(|mu| [imus as f64, inu as f64, mu, 0.0])
            })
        })
        .collect();
    // μs is the CPU's, in the uniform (exact in f32); ν and the sun's
    // component across are sines and cosines of angles in [0, π]: 1e-5
    // absolute (a GPU's cos is good to ~1e-6 there).
    bench.check(
        "texel_mu_s, texel_nu, texel_sun_across",
        "let mu_s = texel_mu_s(u32(x.x));
    return vec4<f32>(mu_s, texel_nu(u32(x.y), x.z, mu_s), texel_sun_across(u32(x.y), mu_s), 0.0);",
        &angles,
        3,
        Bound {
            rel: 0.0,
            abs: 1e-5,
        },
        |x| {
            let mu_s = grid.texel_mu_s(x[0] as usize) as f32 as f64;
            [
                mu_s,
                grid.texel_nu(x[1] as usize, x[2], mu_s),
                grid.texel_sun_across(x[1] as usize, mu_s),
                0.0,
            ]
        },
    );
    let units: Vec<[f64; 4]> = (0..=64)
        .flat_map(|i| [-0.7, 0.0, 0.3].map(|mu| [i as f64 / 64.0, mu, 0.6, -1.0 + i as f64 / 32.0]))
        .collect();
    bench.check(
        "cos_azimuth_from_unit, clamp_nu",
        "return vec4<f32>(cos_azimuth_from_unit(x.x), clamp_nu(x.w, x.y, x.z), 0.0, 0.0);",
        &units,
        2,
        Bound {
            rel: 0.0,
            abs: 1e-6,
        },
        |x| {
            [
                cos_azimuth_from_unit(x[0]),
                clamp_nu(x[3], x[1], x[2]),
                0.0,
                0.0,
            ]
        },
    );
    // density_texel_nu and mie_shape_at (the kernels' p ⊛ p, read
    // linearly in the angle: acos_poly's 2e-6 rad against a shape that
    // changes by at most ~60 × its value a radian at a dusty peak).
    let kernels = PhaseKernels::compute(
        bench.params(),
        &bench.settings.density,
        bench.settings.resolution.scattering_mu,
    );
    let shape = kernels.mie_shape();
    let angles: Vec<[f64; 4]> = (0..=90)
        .flat_map(|i| {
            [-0.95, -0.3, 0.2, 0.9].map(|mu_v| {
                let phi = std::f64::consts::PI * i as f64 / 90.0;
                [mu_v, 0.4, phi.cos(), (2.0 * i as f64 / 90.0 - 1.0)]
            })
        })
        .collect();
    bench.check(
        "density_texel_nu, mie_shape_at",
        "let k = mie_shape_at(x.w);
    return vec4<f32>(density_texel_nu(x.x, x.y, x.z), k.x, k.y, k.z);",
        &angles,
        4,
        Bound {
            rel: 3e-4,
            abs: 1e-6,
        },
        |x| {
            let k = shape.at(x[3]);
            [ScatteringDensity::texel_nu(x[0], x[1], x[2]), k.x, k.y, k.z]
        },
    );
}
