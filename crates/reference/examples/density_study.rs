//! Where dust's order-2 error by day lives: the scattering density J₂ on
//! its texels, between them in ν, or the S table (the resolution study's
//! eighth round, `docs/validation/resolution-study.md`).
//!
//! Everything is computed in the δ-M scaled twin, the medium the chain
//! computes orders ≥ 2 in (`ChainParams::delta_scaled`):
//! - `rays`: the twin's order 2 from its S table at the camera, and its J₂
//!   integrated along the view ray, against the twin's truth of order 2;
//! - `density`: the density's F_R and F_M (radiance convolved with the
//!   normalised phase, W m⁻² sr⁻¹ nm⁻¹) against a brute-force sphere
//!   integral of the exact single scattering (plus the ground's reflected
//!   sunlight), on texels and between them; then F_M interpolated in ν as
//!   the table does, plain and divided by a kernel K(ν) (p, or p ⊛ p) that
//!   is multiplied back after.
//!
//! ```sh
//! cargo run --release -p aresky-reference --example density_study -- mars rays
//! cargo run --release -p aresky-reference --example density_study -- mars density
//! ```

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::physics::phase::rayleigh_phase;
use aresky_atmosphere::precompute::medium::CpuMedium;
use aresky_atmosphere::precompute::order_chain::ChainParams;
use aresky_atmosphere::precompute::path::{trace_path, ExtinctionEnvelope, PathNode};
use aresky_atmosphere::precompute::phase_convolution::PhaseConvolution;
use aresky_atmosphere::precompute::quadrature::{gauss_legendre, RayQuadrature};
use aresky_atmosphere::precompute::radiance::PreviousOrder;
use aresky_atmosphere::precompute::scattering_density::{
    compute_scattering_density, DensityGroup, GroundIrradiance, PhaseKernels, ScatteringDensity,
};
use aresky_atmosphere::precompute::{precompute, scattering_grid, PrecomputeSettings};
use aresky_atmosphere::tables::lookup::transmittance_along_ray;
use aresky_atmosphere::tables::parameterization::{
    cos_azimuth_from_unit, sun_across, unit_from_azimuth_angle, ScatteringGrid,
};
use aresky_atmosphere::tables::{Table4D, TableSet};
use aresky_reference::validation::{Camera, Case, View};
use aresky_reference::{Reference, StopRule};
use glam::DVec3;
use rayon::prelude::*;
use std::f64::consts::PI;

fn percent(a: DVec3, b: DVec3) -> String {
    let e = 100.0 * (a / b - DVec3::ONE);
    format!("{:+.1} {:+.1} {:+.1}", e.x, e.y, e.z)
}

/// The twin's tables of order 1 and its order-2 density, split into F_R
/// and F_M.
struct Twin {
    params: AtmosphereParameters,
    settings: PrecomputeSettings,
    single: TableSet,
    grid: ScatteringGrid,
    f_r: Table4D,
    f_m: Table4D,
    /// F_M at the texels, to be interpolated as it is.
    f_m_plain: Table4D,
    /// What the table's F_M is divided by (order 2: p ⊛ p).
    f_m_shape: Option<PhaseConvolution>,
}

impl Twin {
    fn new(params: &AtmosphereParameters) -> Self {
        let converged = PrecomputeSettings::converged_orders();
        let twin = params
            .delta_scaled(&converged.density)
            .expect("an atmosphere whose aerosol peak δ-M truncates");
        let settings = PrecomputeSettings::with_orders(2);
        let single = precompute(&twin, &PrecomputeSettings::with_orders(1), &|_| {}).unwrap();
        let grid = scattering_grid(&twin, &settings.resolution);
        let kernels = PhaseKernels::compute(&twin, &settings.density, grid.dims[1]);
        let density = compute_scattering_density(
            &[DensityGroup {
                params: &twin,
                kernels: &kernels,
                optical_depth: &single.optical_depth,
                previous: PreviousOrder::Single {
                    rayleigh: &single.scattering,
                    mie: &single.single_mie_scattering,
                },
                ground: GroundIrradiance::Direct,
            }],
            &grid,
            &settings.density,
        );
        // One group: F_R rgb then F_M rgb per texel.
        let dims = density.table.dims;
        let n: usize = dims.iter().product();
        let split = |o: usize| Table4D {
            dims,
            data: (0..3 * n)
                .map(|i| density.table.data[6 * (i / 3) + o + i % 3])
                .collect(),
        };
        // F_M as the density held it before it was stored ÷ its shape
        // (the shape multiplied back at each texel's own ν).
        let mut f_m_plain = split(3);
        if let Some(shape) = density.mie_shape.first().filter(|_| density.mie_divided) {
            let [_, n_mu, n_mus, n_nu] = dims;
            for (i, texel) in f_m_plain.data.chunks_exact_mut(3).enumerate() {
                let (imu, imus, inu) = ((i / (n_nu * n_mus)) % n_mu, (i / n_nu) % n_mus, i % n_nu);
                let nu = ScatteringDensity::texel_nu(
                    grid.density_texel_mu(imu),
                    grid.texel_mu_s(imus),
                    cos_azimuth_from_unit(inu as f64 / (n_nu - 1) as f64),
                );
                let k = shape.at(nu);
                for (c, v) in texel.iter_mut().enumerate() {
                    *v *= k[c] as f32;
                }
            }
        }
        Twin {
            f_r: split(0),
            f_m: split(3),
            f_m_plain,
            f_m_shape: density.mie_divided.then(|| density.mie_shape[0].clone()),
            params: twin,
            settings,
            single,
            grid,
        }
    }

    /// F_R, F_M from the density table at (r, μ_v, μs, the sun's azimuth
    /// φ_v from the view's vertical plane, radians), as the chain reads it.
    fn table(&self, r: f64, mu_v: f64, mu_s: f64, phi_v: f64) -> (DVec3, DVec3) {
        let (sin_v, sin_s) = ((1.0 - mu_v * mu_v).sqrt(), (1.0 - mu_s * mu_s).sqrt());
        let nu = mu_v * mu_s + sin_v * sin_s * phi_v.cos();
        let rm = self.grid.density_r_mu_weights(r, mu_v);
        let sn = self
            .grid
            .mu_s_nu_weights_across(mu_v, mu_s, nu, -sin_s * phi_v.sin());
        let shape = self.f_m_shape.as_ref().map_or(DVec3::ONE, |s| s.at(nu));
        (self.f_r.sample(&rm, &sn), self.f_m.sample(&rm, &sn) * shape)
    }

    /// F_R, F_M by brute force: the sphere integral of the exact single
    /// scattering (`evaluate::single`) and the ground's reflected direct
    /// sunlight, polar pieces cut at the horizon, the sun and the view
    /// (48 Gauss–Legendre nodes each), 720 azimuths.
    fn brute(&self, r: f64, mu_v: f64, mu_s: f64, phi_v: f64) -> (DVec3, DVec3) {
        let p = &self.params;
        let model = AtmosphereModel::new(p.clone(), self.single.clone());
        let shell = p.shell();
        let bottom = p.bottom_radius_m;
        let sun = DVec3::new((1.0 - mu_s * mu_s).sqrt(), 0.0, mu_s);
        let sin_v = (1.0 - mu_v * mu_v).sqrt();
        let v = DVec3::new(sin_v * phi_v.cos(), sin_v * phi_v.sin(), mu_v);
        let horizon = (-(1.0 - (bottom / r).powi(2)).sqrt()).acos();
        let mut cuts = vec![0.0, PI, horizon - 0.02, horizon, horizon + 0.02];
        for c in [mu_s.acos(), mu_v.acos()] {
            cuts.extend([-0.08, -0.02, 0.0, 0.02, 0.08].map(|d| c + d));
        }
        cuts.retain(|c| (0.0..=PI).contains(c));
        cuts.sort_by(f64::total_cmp);
        cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
        let (x, w) = gauss_legendre(48);
        let polar: Vec<(f64, f64)> = cuts
            .windows(2)
            .flat_map(|c| {
                let (a, b) = (c[0], c[1]);
                x.iter().zip(&w).map(move |(x, w)| {
                    let th = 0.5 * (a + b) + 0.5 * (b - a) * x;
                    (th, 0.5 * (b - a) * w * th.sin())
                })
            })
            .collect();
        let n_az = 720;
        let d_phi = 2.0 * PI / n_az as f64;
        polar
            .par_iter()
            .map(|&(th, w_th)| {
                let (mu, sin) = (th.cos(), th.sin());
                let ground = shell.ray_intersects_ground(r, mu);
                let d = shell.distance_to_nearest_boundary(r, mu, ground);
                let (mut f_r, mut f_m) = (DVec3::ZERO, DVec3::ZERO);
                for k in 0..n_az {
                    let phi = (k as f64 + 0.5) * d_phi;
                    let omega = DVec3::new(sin * phi.cos(), sin * phi.sin(), mu);
                    let nu = omega.dot(sun);
                    let mut l = model.single_scattering(r, mu, mu_s, nu, d);
                    let mu_s_ground = (r * mu_s + d * nu) / bottom;
                    if ground && mu_s_ground > 0.0 {
                        let t = transmittance_along_ray(
                            &model.tables.optical_depth,
                            model.transmittance_grid(),
                            r,
                            mu,
                            d,
                            true,
                        );
                        let e = p.solar_irradiance
                            * model.transmittance_to_sun(bottom, mu_s_ground)
                            * mu_s_ground;
                        l += t * p.ground_albedo / PI * e;
                    }
                    let c = omega.dot(v);
                    let dw = w_th * d_phi;
                    f_r += l * rayleigh_phase(c) * dw;
                    f_m += l * p.mie_phase(c) * dw;
                }
                (f_r, f_m)
            })
            .reduce(|| (DVec3::ZERO, DVec3::ZERO), |a, b| (a.0 + b.0, a.1 + b.1))
    }

    /// The sun's azimuth (degrees from the view's vertical plane) at the
    /// table's ν texel `i` (they fall from 180° to 0° with the index).
    fn nu_texel_azimuth_deg(&self, i: usize) -> f64 {
        let n_nu = self.grid.dims[3];
        cos_azimuth_from_unit(i as f64 / (n_nu - 1) as f64)
            .acos()
            .to_degrees()
    }

    /// p ⊛ p of the twin's aerosol phase (`precompute::phase_convolution`).
    fn phase_convolution(&self) -> PhaseConvolution {
        PhaseConvolution::new(|mu| self.params.mie_phase(mu), 400, 4096, 3601)
    }
}

/// The twin's order 2: its S table at the camera and its J₂ integrated
/// along the view ray, against the twin's truth of order 2.
fn rays(params: &AtmosphereParameters, twin: &Twin, sweep: bool) {
    let p = &twin.params;
    let one = AtmosphereModel::new(p.clone(), twin.single.clone());
    let two = AtmosphereModel::new(
        p.clone(),
        precompute(p, &twin.settings, &|_| {}).expect("precompute"),
    );
    let medium = CpuMedium::new(p, &twin.settings);
    let quad = RayQuadrature::new(p, twin.settings.scattering_gauss_order);
    let envelope = ExtinctionEnvelope::of(&[p]);
    let shell = p.shell();
    // ∫ T J₂ dt from the camera (moved to the top if outside) along `view`,
    // F_M interpolated ÷ its shape (`shaped`) or as it is: the Rayleigh
    // density's part and the Mie density's.
    let parts = |camera: DVec3, view: DVec3, sun: DVec3, shaped: bool| -> (DVec3, DVec3) {
        let (mut camera, view) = (camera, view.normalize());
        let top = p.top_radius_m;
        if camera.length() > top {
            let rmu = camera.dot(view);
            let disc = rmu * rmu - camera.length_squared() + top * top;
            camera += view * (-rmu - disc.sqrt());
        }
        let r = camera.length();
        let up = camera / r;
        let (mu, mu_s, nu) = (up.dot(view), up.dot(sun), view.dot(sun));
        let across = sun_across(up, view, sun);
        let ground = shell.ray_intersects_ground(r, mu);
        let d = shell.distance_to_nearest_boundary(r, mu, ground);
        let mut nodes: Vec<PathNode> = Vec::new();
        trace_path(
            p,
            &quad,
            r,
            mu,
            &medium.scattering_segments(&envelope, r, mu, d),
            &mut nodes,
        );
        let (b_r, b_m) = (p.rayleigh_scattering_per_m(), p.mie_scattering_per_m());
        nodes
            .iter()
            .map(|n| {
                let mu_s_n = ((r * mu_s + n.t * nu) / n.r).clamp(-1.0, 1.0);
                let rm = twin.grid.density_r_mu_weights(n.r, n.mu);
                let sn = twin.grid.mu_s_nu_weights_across(n.mu, mu_s_n, nu, across);
                let f_m = match (shaped, &twin.f_m_shape) {
                    (true, Some(s)) => twin.f_m.sample(&rm, &sn) * s.at(nu),
                    _ => twin.f_m_plain.sample(&rm, &sn),
                };
                let w = n.transmittance() * n.weight;
                (
                    w * b_r * n.rayleigh_density * twin.f_r.sample(&rm, &sn),
                    w * b_m * n.mie_density * f_m,
                )
            })
            .fold((DVec3::ZERO, DVec3::ZERO), |a, b| (a.0 + b.0, a.1 + b.1))
    };
    let along = |camera: DVec3, view: DVec3, sun: DVec3, shaped: bool| {
        let (r, m) = parts(camera, view, sun, shaped);
        r + m
    };
    if sweep {
        // S against ∫ J₂ dt across the azimuth from the sun, 2 m, sun 85°,
        // 2° up: where the table's ν texels fall, and between them.
        let n_nu = twin.grid.dims[3];
        let azimuths: Vec<f64> = (0..n_nu).map(|i| twin.nu_texel_azimuth_deg(i)).collect();
        let texels: Vec<String> = azimuths.iter().map(|a| format!("{a:.1}")).collect();
        println!("ν texels' azimuths (°): {}", texels.join(", "));
        // ∫ J₂ dt at the ν texels about each azimuth, interpolated in ν as
        // the S table is (÷ p_R), and with its Mie density's part ÷ p ⊛ p.
        println!("| azimuth | S table vs ∫ J₂ dt | ∫ J₂ dt of the ν texels, interpolated ÷ p_R | Rayleigh part ÷ p_R, Mie part ÷ p ⊛ p |");
        println!("|---|---|---|---|");
        let geometry = |az: f64| {
            let case = Case {
                camera: Camera::Ground { altitude_m: 2.0 },
                sun_zenith_deg: 85.0,
                view: View::Horizon {
                    elevation_deg: 2.0,
                    azimuth_deg: az,
                },
            };
            case.geometry(params)
        };
        let shape = twin
            .f_m_shape
            .as_ref()
            .expect("a dusty twin's order 2 is shaped");
        for az in (0..=60).map(|i| 3.0 * i as f64) {
            let g = geometry(az);
            let at = |m: &AtmosphereModel| m.sky_radiance(g.camera, g.view, g.sun).radiance;
            let exact = along(g.camera, g.view, g.sun, true);
            // The texels about az (azimuths fall with the index).
            let i = (0..n_nu - 1)
                .find(|&i| azimuths[i + 1] <= az)
                .unwrap_or(n_nu - 2);
            let x = |deg: f64| unit_from_azimuth_angle(deg.to_radians());
            let (a, b) = (azimuths[i], azimuths[i + 1]);
            let f = (x(az) - x(a)) / (x(b) - x(a));
            let nu = |deg: f64| {
                let g = geometry(deg);
                g.view.normalize().dot(g.sun.normalize())
            };
            let part = |deg: f64| {
                let g = geometry(deg);
                parts(g.camera, g.view, g.sun, true)
            };
            let ((ra, ma), (rb, mb)) = (part(a), part(b));
            let p_r = |deg: f64| rayleigh_phase(nu(deg));
            let k = |deg: f64| shape.at(nu(deg));
            let lerp = |u: DVec3, v: DVec3| u * (1.0 - f) + v * f;
            let plain = lerp((ra + ma) / p_r(a), (rb + mb) / p_r(b)) * p_r(az);
            let split =
                lerp(ra / p_r(a), rb / p_r(b)) * p_r(az) + lerp(ma / k(a), mb / k(b)) * k(az);
            println!(
                "| {az}° | {} | {} | {} |",
                percent(at(&two) - at(&one), exact),
                percent(plain, exact),
                percent(split, exact)
            );
        }
        return;
    }
    let truth = Reference::new(p.clone());
    let rule = StopRule {
        rel_error: 0.01,
        max_seconds: 30.0,
        ..StopRule::default()
    };
    let (ground, high) = (
        Camera::Ground { altitude_m: 2.0 },
        Camera::Ground { altitude_m: 10e3 },
    );
    let horizon = |azimuth_deg| View::Horizon {
        elevation_deg: 2.0,
        azimuth_deg,
    };
    let limb = View::Limb {
        tangent_altitude_m: 10e3,
        azimuth_deg: 120.0,
    };
    let cases = [
        (ground, 85.0, horizon(0.0)),
        (ground, 85.0, horizon(120.0)),
        (high, 85.0, horizon(120.0)),
        (ground, 91.0, horizon(120.0)),
        (ground, 85.0, horizon(180.0)),
        (ground, 75.0, horizon(150.0)),
        (Camera::Orbit { altitude_m: 400e3 }, 75.0, limb),
        (ground, 45.0, View::Zenith),
    ];
    println!("| case | twin's truth, order 2: σ | S table vs truth | ∫ J₂ dt vs truth: F_M as it is | ÷ p ⊛ p |");
    println!("|---|---:|---|---|---|");
    for (i, (camera, sun_zenith_deg, view)) in cases.into_iter().enumerate() {
        let case = Case {
            camera,
            sun_zenith_deg,
            view,
        };
        let g = case.geometry(params);
        let (t, _) = truth.sky(g.camera, g.view, g.sun, &rule, i as u64);
        let at = |m: &AtmosphereModel| m.sky_radiance(g.camera, g.view, g.sun).radiance;
        let order_2 = t.orders[1];
        println!(
            "| {} | {:.1} % | {} | {} | {} |",
            case.id().replace(" | ", ", "),
            100.0 * (t.orders_standard_error[1] / order_2).max_element(),
            percent(at(&two) - at(&one), order_2),
            percent(along(g.camera, g.view, g.sun, false), order_2),
            percent(along(g.camera, g.view, g.sun, true), order_2),
        );
    }
}

/// The density against its brute-force integral, on texels and between
/// them in ν (plain, and divided by a kernel multiplied back after).
fn density(twin: &Twin) {
    let grid = &twin.grid;
    let [_, n_mu, _, n_nu] = grid.dims;
    let bottom = twin.params.bottom_radius_m;
    let r0 = grid.texel_r(0);
    // The density's view texel nearest 2° up, and the ν texels' azimuths.
    let mu_v = (0..n_mu)
        .map(|k| grid.density_texel_mu(k))
        .min_by(|a, b| (a - 0.035).abs().total_cmp(&(b - 0.035).abs()))
        .unwrap();
    let azimuth_deg = |i: usize| twin.nu_texel_azimuth_deg(i);
    println!("| where | F_R table vs brute force | F_M table vs brute force |");
    println!("|---|---|---|");
    for (alt, mu_v, az, sun_deg) in [
        (2.0, 0.035, 0.0, 85.0),
        (2.0, 0.035, 20.0, 85.0),
        (2.0, 0.035, 120.0, 85.0),
        (2.0, 0.035, 180.0, 85.0),
        (2000.0, 0.035, 120.0, 85.0),
        (2.0, 0.5, 120.0, 85.0),
        (2.0, 0.035, 120.0, 75.0),
        (2.0, 1.0, 0.0, 45.0),
        (
            0.0,
            mu_v,
            azimuth_deg(2),
            grid.texel_mu_s(17).acos().to_degrees(),
        ),
        (
            0.0,
            mu_v,
            azimuth_deg(n_nu - 1),
            grid.texel_mu_s(17).acos().to_degrees(),
        ),
        (
            0.0,
            mu_v,
            azimuth_deg(2),
            grid.texel_mu_s(24).acos().to_degrees(),
        ),
    ] {
        let r = (bottom + alt).max(r0);
        let (mu_s, phi) = (f64::to_radians(sun_deg).cos(), f64::to_radians(az));
        let (b, t) = (
            twin.brute(r, mu_v, mu_s, phi),
            twin.table(r, mu_v, mu_s, phi),
        );
        println!(
            "| {alt} m, μ_v {mu_v:.4}, {az:.1}° az, sun {sun_deg:.2}° | {} | {} |",
            percent(t.0, b.0),
            percent(t.1, b.1)
        );
    }
    println!();
    let kernel = twin.phase_convolution();
    println!("| ground, μ_v {mu_v:.4}: sun, azimuth (between ν texels) | F_M interpolated in ν vs brute force: plain | ÷ p | ÷ p ⊛ p |");
    println!("|---|---|---|---|");
    for (j, lo, az) in [
        (17, 2, 120.0),
        (17, 1, 140.0),
        (17, 3, 95.0),
        (24, 2, 120.0),
        (17, 6, 45.0),
        (17, 9, 13.0),
    ] {
        let mu_s = grid.texel_mu_s(j);
        let (a, b) = (azimuth_deg(lo), azimuth_deg(lo + 1));
        let x = |deg: f64| unit_from_azimuth_angle(deg.to_radians());
        let f = (x(az) - x(a)) / (x(b) - x(a));
        let brute = |deg: f64| twin.brute(r0, mu_v, mu_s, deg.to_radians()).1;
        let (fa, fb, at) = (brute(a), brute(b), brute(az));
        let gamma = |deg: f64| {
            let s = (1.0 - mu_v * mu_v).sqrt() * (1.0 - mu_s * mu_s).sqrt();
            (mu_v * mu_s + s * deg.to_radians().cos()).acos()
        };
        let phase = |deg: f64| twin.params.mie_phase(gamma(deg).cos());
        let conv = |deg: f64| kernel.at(gamma(deg).cos());
        let over = |k: &dyn Fn(f64) -> DVec3| (fa / k(a) * (1.0 - f) + fb / k(b) * f) * k(az);
        println!(
            "| {:.2}°, {az}° ({a:.1}–{b:.1}°) | {} | {} | {} |",
            mu_s.acos().to_degrees(),
            percent(fa * (1.0 - f) + fb * f, at),
            percent(over(&phase), at),
            percent(over(&conv), at),
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("mars", String::as_str);
    let params = preset(name).expect("preset");
    let twin = Twin::new(&params);
    match args.get(2).map_or("rays", String::as_str) {
        "rays" => rays(&params, &twin, false),
        "sweep" => rays(&params, &twin, true),
        "density" => density(&twin),
        other => eprintln!("unknown study {other:?}: rays or density"),
    }
}
