//! The Monte Carlo reference against independent solutions: a direct
//! single-scattering integral, a successive-orders solution of a
//! homogeneous isotropic slab (written here), energy conservation of a
//! non-absorbing slab over a black ground, reciprocity, and reproducibility.

use aresky_atmosphere::params::file::parse_atmosphere_toml;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::physics::phase::rayleigh_phase;
use aresky_reference::{Reference, StopRule};
use glam::DVec3;

fn rule(rel_error: f64) -> StopRule {
    StopRule {
        rel_error,
        max_seconds: 60.0,
        ..StopRule::default()
    }
}

/// Whether `got` ± its standard error matches `want` within `k` standard
/// errors plus a relative slack `rel` (for the reference solution's own
/// discretisation).
fn agrees(got: f64, se: f64, want: f64, k: f64, rel: f64) -> bool {
    (got - want).abs() <= k * se + rel * want.abs()
}

/// Composite Simpson weight of node i of n (even) intervals, without h/3.
fn simpson(i: usize, n: usize) -> f64 {
    if i == 0 || i == n {
        1.0
    } else if i % 2 == 1 {
        4.0
    } else {
        2.0
    }
}

/// Single scattering by brute force: Simpson along the view ray with
/// Simpson optical depths to the camera and to the sun (the planet's
/// shadow included), from the shared physics functions only.
fn single_scattering(p: &AtmosphereParameters, camera: DVec3, view: DVec3, sun: DVec3) -> DVec3 {
    let (bottom, top) = (p.bottom_radius_m, p.top_radius_m);
    let hit = |o: DVec3, d: DVec3, r: f64| -> Option<(f64, f64)> {
        let b = o.dot(d);
        let disc = b * b - o.length_squared() + r * r;
        (disc >= 0.0).then(|| (-b - disc.sqrt(), -b + disc.sqrt()))
    };
    let end = match hit(camera, view, bottom) {
        Some((t, _)) if t > 0.0 => t,
        _ => hit(camera, view, top).unwrap().1,
    };
    let tau = |a: DVec3, d: DVec3, len: f64, n: usize| -> DVec3 {
        let h = len / n as f64;
        (0..=n)
            .map(|i| p.extinction_at((a + d * (i as f64 * h)).length() - bottom) * simpson(i, n))
            .sum::<DVec3>()
            * (h / 3.0)
    };
    let n = 4000;
    let h = end / n as f64;
    let nu = view.dot(sun);
    let mut sum = DVec3::ZERO;
    let mut tau_cam = DVec3::ZERO;
    let mut prev = camera;
    for i in 0..=n {
        let x = camera + view * (i as f64 * h);
        if i > 0 {
            tau_cam += tau(prev, view, h, 8);
        }
        prev = x;
        let blocked = matches!(hit(x, sun, bottom), Some((t, _)) if t > 0.0);
        let t_sun = if blocked {
            DVec3::ZERO
        } else {
            (-tau(x, sun, hit(x, sun, top).unwrap().1, 2000)).exp()
        };
        let hgt = x.length() - bottom;
        let f = p.rayleigh_scattering_at(hgt) * rayleigh_phase(nu)
            + p.mie_scattering_at(hgt) * p.mie_phase(nu);
        sum += (-tau_cam).exp() * f * t_sun * simpson(i, n);
    }
    sum * (h / 3.0) * p.solar_irradiance
}

#[test]
fn first_order_equals_a_direct_single_scattering_integral() {
    for name in ["earth", "mars-collienne"] {
        let p = preset(name).unwrap();
        let reference = Reference::new(p.clone());
        let camera = DVec3::Z * (p.bottom_radius_m + 500.0);
        for (view, sun) in [
            (DVec3::new(1.0, 0.0, 0.3), DVec3::new(0.0, 0.6, 0.8)),
            (DVec3::new(1.0, 0.2, 0.05), DVec3::new(1.0, 0.0, 0.1)),
        ] {
            let (view, sun) = (view.normalize(), sun.normalize());
            let (e, _) = reference.sky(camera, view, sun, &rule(0.002), 7);
            let want = single_scattering(&p, camera, view, sun);
            for c in 0..3 {
                // The order-1 part of each path has at most the total's
                // relative spread here (no variance from later events).
                let se = e.standard_error[c] * e.orders[0][c] / e.mean[c];
                assert!(
                    agrees(e.orders[0][c], 2.0 * se, want[c], 4.0, 2e-3),
                    "{name} {view} channel {c}: {} ± {se} vs {}",
                    e.orders[0][c],
                    want[c]
                );
            }
        }
    }
}

/// A plane-parallel slab: a planet of 9.9e8 m under 1 km of homogeneous,
/// non-absorbing aerosol of optical depth `tau` with Henyey–Greenstein `g`,
/// over a black ground; sun irradiance 1.
fn slab(tau: f64, g: f64) -> AtmosphereParameters {
    slab_with_phase(
        tau,
        &format!("{{ model = \"henyey-greenstein\", g = {g} }}"),
    )
}

/// Martian dust's phase function (the `mars` preset's, from Mie theory,
/// diffraction peak included) as a table of 721 angles.
fn dust_phase_table() -> String {
    let p = preset("mars").unwrap();
    let rows: Vec<String> = (0..=720)
        .map(|i| {
            let v = p.mie_phase((i as f64 * 0.25).to_radians().cos());
            format!("[{:e}, {:e}, {:e}]", v.x, v.y, v.z)
        })
        .collect();
    let angles: Vec<String> = (0..=720)
        .map(|i| format!("{:.2}", i as f64 * 0.25))
        .collect();
    format!(
        "{{ model = \"tabulated\", angles = [{}], values = [{}] }}",
        angles.join(", "),
        rows.join(", ")
    )
}

fn slab_with_phase(tau: f64, phase: &str) -> AtmosphereParameters {
    let sigma = tau / 1000.0;
    let text = format!(
        "name = \"slab\"\nbottom_radius = 9.9e8\ntop_radius = 990001000.0\n\
         wavelengths = [680.0, 550.0, 440.0]\nsolar_irradiance = [1.0, 1.0, 1.0]\n\
         sun_angular_radius = 0.004\nmax_sun_zenith_angle = 120.0\nground_albedo = [0.0, 0.0, 0.0]\n\
         [mie]\nscattering = [{sigma}, {sigma}, {sigma}]\nextinction = [{sigma}, {sigma}, {sigma}]\n\
         phase = {phase}\n\
         density = [{{ constant_term = 1.0 }}]\n"
    );
    parse_atmosphere_toml(&text, "slab").unwrap()
}

/// E_n(x) for n = 1, 2 (exponential integrals; series for x ≤ 1, continued
/// fraction above, as in Numerical Recipes' `expint`).
fn expint(n: u32, x: f64) -> f64 {
    if x == 0.0 {
        return if n == 1 {
            f64::INFINITY
        } else {
            1.0 / (n as f64 - 1.0)
        };
    }
    if x > 1.0 {
        let nm1 = n as f64 - 1.0;
        let mut b = x + n as f64;
        let mut c = 1e300;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..200 {
            let an = -(i as f64) * (nm1 + i as f64);
            b += 2.0;
            d = 1.0 / (an * d + b);
            c = b + an / c;
            let del = c * d;
            h *= del;
            if (del - 1.0).abs() < 1e-15 {
                break;
            }
        }
        return h * (-x).exp();
    }
    let nm1 = n as i32 - 1;
    let euler = 0.577_215_664_901_532_9;
    let mut ans = if nm1 != 0 {
        1.0 / nm1 as f64
    } else {
        -x.ln() - euler
    };
    let mut fact = 1.0;
    for i in 1..200 {
        fact *= -x / i as f64;
        let del = if i != nm1 {
            -fact / (i - nm1) as f64
        } else {
            let psi = -euler + (1..=nm1).map(|k| 1.0 / k as f64).sum::<f64>();
            fact * (-x.ln() + psi)
        };
        ans += del;
        if del.abs() < ans.abs() * 1e-15 {
            break;
        }
    }
    ans
}

/// Successive orders for the isotropic slab: the source function
/// J = Σ J_n with J_1(τ) = ω F/(4π) e^{−τ/μ0} and J_{n+1} = (ω/2) ∫ E1(|τ−τ'|)
/// J_n(τ') dτ' (piecewise-constant J on cells, E1 integrated exactly per
/// cell through E2), then the radiance leaving the top at cosine μ:
/// I = ∫ J(τ) e^{−τ/μ} dτ / μ.
fn isotropic_slab_reflection(tau_total: f64, mu0: f64, mu: f64) -> f64 {
    let n = 1500;
    let dt = tau_total / n as f64;
    let mid = |k: usize| (k as f64 + 0.5) * dt;
    // K[i][k] = ½ ∫_cell k E1(|τ_i − t|) dt.
    let e2 = |x: f64| expint(2, x.abs());
    let kernel: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            let ti = mid(i);
            (0..n)
                .map(|k| {
                    let (a, b) = (k as f64 * dt, (k + 1) as f64 * dt);
                    0.5 * if b <= ti {
                        e2(ti - b) - e2(ti - a)
                    } else if a >= ti {
                        e2(a - ti) - e2(b - ti)
                    } else {
                        2.0 - e2(ti - a) - e2(b - ti)
                    }
                })
                .collect()
        })
        .collect();
    let mut j_n: Vec<f64> = (0..n)
        .map(|k| 1.0 / (4.0 * std::f64::consts::PI) * (-mid(k) / mu0).exp())
        .collect();
    let mut j = j_n.clone();
    for _ in 0..200 {
        let next: Vec<f64> = kernel
            .iter()
            .map(|row| row.iter().zip(&j_n).map(|(a, b)| a * b).sum())
            .collect();
        let added: f64 = next.iter().sum();
        j.iter_mut().zip(&next).for_each(|(a, b)| *a += b);
        j_n = next;
        if added < 1e-12 * j.iter().sum::<f64>() {
            break;
        }
    }
    // Exact in-cell integral of e^{−τ/μ}/μ.
    (0..n)
        .map(|k| {
            let (a, b) = (k as f64 * dt, (k + 1) as f64 * dt);
            j[k] * ((-a / mu).exp() - (-b / mu).exp())
        })
        .sum()
}

/// Camera at the slab's top looking down at cosine `mu` (azimuth `phi`),
/// sun at cosine `mu0` in the x–z plane.
fn top_view(p: &AtmosphereParameters, mu: f64, phi: f64) -> (DVec3, DVec3) {
    let camera = DVec3::Z * p.top_radius_m;
    let s = (1.0 - mu * mu).sqrt();
    (camera, DVec3::new(s * phi.cos(), s * phi.sin(), -mu))
}

fn sun_at(mu0: f64) -> DVec3 {
    DVec3::new((1.0 - mu0 * mu0).sqrt(), 0.0, mu0)
}

#[test]
fn isotropic_slab_matches_successive_orders() {
    let tau = 0.5;
    let p = slab(tau, 0.0);
    let reference = Reference::new(p.clone());
    let mu0 = 0.6;
    for (mu, phi) in [(0.9, 0.3), (0.5, 2.0), (0.2, 4.0)] {
        let want = isotropic_slab_reflection(tau, mu0, mu);
        let (camera, view) = top_view(&p, mu, phi);
        let (e, _) = reference.sky(camera, view, sun_at(mu0), &rule(0.003), 11);
        assert!(
            agrees(e.mean.x, e.standard_error.x, want, 4.0, 1e-3),
            "μ = {mu}: {} ± {} vs successive orders {want}",
            e.mean.x,
            e.standard_error.x
        );
    }
}

#[test]
fn a_non_absorbing_slab_over_a_black_ground_conserves_energy() {
    let dust = dust_phase_table();
    for (tau, g) in [(0.5, Some(0.0)), (2.0, Some(0.7)), (1.0, None)] {
        // None: Martian dust's peaked phase function.
        let p = match g {
            Some(g) => slab(tau, g),
            None => slab_with_phase(tau, &dust),
        };
        let reference = Reference::new(p.clone());
        let mu0 = 0.7;
        let sun = sun_at(mu0);
        let top = DVec3::Z * p.top_radius_m;
        let ground = DVec3::Z * p.bottom_radius_m;
        // Up through the top, and down onto the ground (sun and sky).
        let (_, up) = reference.irradiance(top, -DVec3::Z, sun, &rule(0.003), 1);
        let (direct, down) = reference.irradiance(ground, DVec3::Z, sun, &rule(0.003), 2);
        let out = up.mean.x + down.mean.x + direct.x;
        let se = (up.standard_error.x.powi(2) + down.standard_error.x.powi(2)).sqrt();
        assert!(
            agrees(out, se, mu0, 4.0, 5e-4),
            "τ {tau}, g {g:?}: out {out} ± {se} vs in {mu0} (up {}, down {}, direct {})",
            up.mean.x,
            down.mean.x,
            direct.x
        );
    }
}

#[test]
fn reflection_is_reciprocal() {
    // f(ω_i → ω_o) = f(−ω_o → −ω_i): swap the sun with the view, reversed.
    let p = slab(1.0, 0.6);
    let reference = Reference::new(p.clone());
    let (camera, view) = top_view(&p, 0.8, 0.0);
    let sun = DVec3::new(-0.5, 0.4, 0.5).normalize();
    let (a, _) = reference.sky(camera, view, sun, &rule(0.004), 3);
    let (b, _) = reference.sky(camera, -sun, -view, &rule(0.004), 4);
    // L / μ_sun is symmetric.
    let (ra, rb) = (a.mean.x / sun.z, b.mean.x / (-view.z));
    let se = (a.standard_error.x / sun.z).hypot(b.standard_error.x / (-view.z));
    assert!(agrees(ra, se, rb, 4.0, 0.0), "{ra} vs {rb} (± {se})");
}

#[test]
fn answers_are_reproducible_on_any_number_of_threads() {
    let reference = Reference::new(preset("mars-collienne").unwrap());
    let r = reference.params().bottom_radius_m;
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            reference.sky(
                DVec3::Z * (r + 2.0),
                DVec3::new(1.0, 0.0, 0.2),
                DVec3::new(0.0, 1.0, 0.5),
                &StopRule {
                    rel_error: 0.05,
                    min_paths: 2048,
                    ..StopRule::default()
                },
                5,
            )
        })
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a, b);
    let mut other_seed = StopRule {
        rel_error: 0.05,
        min_paths: 2048,
        ..StopRule::default()
    };
    other_seed.seed = 2;
    let c = reference.sky(
        DVec3::Z * (r + 2.0),
        DVec3::new(1.0, 0.0, 0.2),
        DVec3::new(0.0, 1.0, 0.5),
        &other_seed,
        5,
    );
    assert_ne!(a.0.mean, c.0.mean, "another seed, other paths");
}

#[test]
fn peak_only_light_is_the_part_of_orders_two_and_up_within_the_peak() {
    // Transmitted light in a slab of forward-scattering aerosol over a
    // black ground, 10° from the sun: the same 8192 paths for every peak
    // angle, so the shares compare path by path.
    let p = slab(1.0, 0.8);
    let sun = sun_at(0.7);
    let camera = DVec3::Z * (p.bottom_radius_m + 1.0);
    let view = (sun + DVec3::new(-0.18, 0.0, 0.0)).normalize();
    let rule = StopRule {
        rel_error: 1e-9,
        min_paths: 8192,
        max_paths: 8192,
        max_seconds: 600.0,
        ..StopRule::default()
    };
    let peak = |deg: f64| {
        let r = Reference::with_peak_angles(p.clone(), DVec3::splat(deg.to_radians()));
        r.sky(camera, view, sun, &rule, 7).0
    };
    let whole = peak(180.0);
    // Every deflection is within 180°: all of orders ≥ 2.
    let higher = whole.mean - whole.orders[0];
    assert!(
        ((whole.peak - higher) / higher).abs().max_element() < 1e-9,
        "{:?} vs {higher:?}",
        whole.peak
    );
    assert_eq!(peak(0.0).peak, DVec3::ZERO, "no peak, no peak light");
    // Wider peaks hold more: 20° holds most of g 0.8's light, while 1°
    // holds almost none (deflections of < 1° reach a view 10° from the
    // sun only after ten of them).
    let shares: Vec<f64> = [1.0, 5.0, 20.0, 60.0]
        .iter()
        .map(|&d| {
            let e = peak(d);
            assert_eq!(e.mean, whole.mean, "the same paths");
            e.peak.x / higher.x
        })
        .collect();
    eprintln!("peak shares of orders ≥ 2 at 1, 5, 20, 60°: {shares:?}");
    assert!(shares.windows(2).all(|w| w[0] <= w[1]), "{shares:?}");
    assert!(shares[0] < 0.01 && shares[2] > 0.2, "{shares:?}");
    // The orders' standard errors are those of their own means.
    for k in 0..3 {
        let (m, s) = (whole.orders[k].x, whole.orders_standard_error[k].x);
        assert!(s > 0.0 && s < m, "order {}: {m} ± {s}", k + 1);
    }
}
