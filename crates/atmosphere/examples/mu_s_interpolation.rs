//! How the scattering tables' μs axis should be interpolated across the
//! terminator: a direct single-scattering integral (the tests' own, no
//! tables) at the default table's μs texels and between them, against
//! linear, geometric (what the lookups use under a low sun), L^½ and L^¼
//! interpolation and a Catmull–Rom cubic in ln L. Sun zenith angles
//! 84–100°, a view 2° above the horizon:
//!
//! `cargo run --release -p aresky-atmosphere --example mu_s_interpolation -- [PRESET] [ALTITUDE_M] [AZIMUTH_DEG]`
//!
//! Measured (earth, 2 m, 180°): between the texels at 90.4° and 91.3°
//! geometric is 31–44 % low, linear 40–216 % high, L^¼ 7–9 % low.

#[path = "../tests/common/mod.rs"]
mod common;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::tables::TableResolution;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map(String::as_str).unwrap_or("earth");
    let h: f64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(2.0);
    let az: f64 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(180.0);
    let p = preset(name).unwrap();
    let grid = aresky_atmosphere::precompute::scattering_grid(&p, &TableResolution::default());
    let cam = common::camera_at(&p, h);
    let view = common::direction(88.0, az);
    let l =
        |z: f64| common::single_scattering(&p, cam, view, common::direction(z, 0.0), 4000, 300).y;
    let n = grid.dims[2];
    let zs: Vec<f64> = (0..n)
        .map(|i| grid.texel_mu_s(i).acos().to_degrees())
        .collect();
    let lt: Vec<f64> = zs.iter().map(|&z| l(z)).collect();
    for i in (1..n - 2).rev() {
        let (z0, z1) = (zs[i + 1], zs[i]);
        if !(84.0..=100.0).contains(&z0) {
            continue;
        }
        let (a, b) = (l(z0), l(z1));
        for f in [0.25, 0.5, 0.75] {
            let z = z0 + (z1 - z0) * f;
            let t = l(z);
            if t <= 0.0 {
                continue;
            }
            let pw = |q: f64| ((1.0 - f) * a.powf(q) + f * b.powf(q)).powf(1.0 / q);
            let geo = if a > 0.0 && b > 0.0 {
                (a.ln() * (1.0 - f) + b.ln() * f).exp()
            } else {
                0.0
            };
            let lin = a * (1.0 - f) + b * f;
            // Catmull-Rom on ln L over uniform texel steps.
            let (m1, p0, p1, p2) = (lt[i + 2], a, b, lt[i - 1]);
            let cubic = if [m1, p0, p1, p2].iter().all(|v| *v > 0.0) {
                let (y0, y1, y2, y3) = (m1.ln(), p0.ln(), p1.ln(), p2.ln());
                let t = f;
                let v = 0.5
                    * (2.0 * y1
                        + (-y0 + y2) * t
                        + (2.0 * y0 - 5.0 * y1 + 4.0 * y2 - y3) * t * t
                        + (-y0 + 3.0 * y1 - 3.0 * y2 + y3) * t * t * t);
                v.exp()
            } else {
                0.0
            };
            println!(
                "{z0:6.2}–{z1:6.2} at {z:6.2}: truth {t:.3e}  lin {:+6.1}  geo {:+6.1}  p½ {:+6.1}  p¼ {:+6.1}  cubic-ln {:+6.1} %",
                100.0 * (lin / t - 1.0),
                100.0 * (geo / t - 1.0),
                100.0 * (pw(0.5) / t - 1.0),
                100.0 * (pw(0.25) / t - 1.0),
                100.0 * (cubic / t - 1.0)
            );
        }
    }
}
