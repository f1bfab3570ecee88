use aresky_atmosphere::{evaluate::AtmosphereModel, params::presets, precompute::*};
use glam::DVec3;
use std::time::Instant;
fn main() {
    let name = std::env::args().nth(1).unwrap_or("earth".into());
    let orders: usize = std::env::args().nth(2).map(|s| s.parse().unwrap()).unwrap_or(4);
    let p = presets::preset(&name).unwrap();
    let t0 = Instant::now();
    let last = std::sync::Mutex::new(Instant::now());
    let mut st = PrecomputeSettings::with_orders(orders);
    if let Some(pol) = std::env::args().nth(3) { st.density.polar = pol.parse().unwrap(); }
    let tables = precompute(&p, &st, &|s| {
        let mut l = last.lock().unwrap();
        eprintln!("{:?} at {:.2}s (+{:.2})", s, t0.elapsed().as_secs_f64(), l.elapsed().as_secs_f64());
        *l = Instant::now();
    }).unwrap();
    eprintln!("total {:.2}s", t0.elapsed().as_secs_f64());
    let m = AtmosphereModel::new(p.clone(), tables);
    let cam = DVec3::new(0.0, 0.0, p.bottom_radius_m + 1.0);
    for sz in [0.0f64, 30.0, 60.0, 80.0, 88.0, 90.0, 94.0] {
        let s = DVec3::new(sz.to_radians().sin(), 0.0, sz.to_radians().cos());
        let up = m.sky_radiance(cam, DVec3::Z, s);
        let hor = m.sky_radiance(cam, DVec3::new(-1.0, 0.0, 0.05), s);
        let (es, ek) = m.sun_and_sky_irradiance(cam, DVec3::Z, s);
        println!("sz {sz:5.1} zenith {:.4e} {:.4e} {:.4e}  horizon-anti {:.4e} {:.4e} {:.4e} Esun {:.3} Esky {:.4}", up.radiance.x, up.radiance.y, up.radiance.z, hor.radiance.x, hor.radiance.y, hor.radiance.z, es.y, ek.y);
    }
}
