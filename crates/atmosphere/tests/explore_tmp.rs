mod common;
use aresky_atmosphere::{evaluate::AtmosphereModel, params::presets, precompute::*};
use common::*;

#[test]
#[ignore]
fn explore_transmittance() {
    for name in ["earth", "mars-collienne"] {
        let p = presets::preset(name).unwrap();
        let tables = precompute(&p, &PrecomputeSettings::with_orders(1), &|_| {}).unwrap();
        let m = AtmosphereModel::new(p.clone(), tables);
        let mut worst: f64 = 0.0;
        for h in [0.0, 500.0, 2000.0, 10000.0, 30000.0, 55000.0] {
            for mu in [-0.9, -0.5, -0.2, -0.1, -0.05, 0.0, 0.02, 0.05, 0.1, 0.3, 0.6, 1.0] {
                let r = p.bottom_radius_m + h;
                let dir = glam::DVec3::new((1.0f64 - mu * mu).sqrt(), 0.0, mu);
                let refv = transmittance_to_top(&p, glam::DVec3::new(0.0, 0.0, r), dir, 20000);
                let t = m.transmittance_to_top(r, mu);
                let e = max_rel_err(t, refv);
                if e > 1e-3 { println!("{name} h={h} mu={mu} err {:.4}% T={:.3e}", e * 100.0, refv.z); }
                worst = worst.max(e);
            }
        }
        println!("{name} worst transmittance {:.4}%", worst * 100.0);
    }
}

#[test]
#[ignore]
fn explore_double() {
    for name in ["earth", "mars-collienne"] {
        let p = presets::preset(name).unwrap();
        let o1 = AtmosphereModel::new(p.clone(), precompute(&p, &PrecomputeSettings::with_orders(1), &|_| {}).unwrap());
        let o2 = AtmosphereModel::new(p.clone(), precompute(&p, &PrecomputeSettings::with_orders(2), &|_| {}).unwrap());
        for (h, vz, sz, az) in [(0.0, 0.0, 30.0, 0.0), (0.0, 60.0, 60.0, 180.0), (0.0, 80.0, 80.0, 0.0), (0.0, 45.0, 85.0, 90.0), (1000.0, 89.0, 88.0, 10.0), (0.0, 30.0, 0.0, 0.0)] {
            let cam = camera_at(&p, h);
            let v = direction(vz, 0.0);
            let s = direction(sz, az);
            let r = double_scattering(&o1, cam, v, s, 40, 48, 48);
            let t = o2.sky_radiance(cam, v, s).radiance - o1.sky_radiance(cam, v, s).radiance;
            let tot = o2.sky_radiance(cam, v, s).radiance;
            println!("{name} h={h} vz={vz} sz={sz} az={az}: L2 model {:.4e} ref {:.4e} rel err {:.2}% (of total {:.2}%)", t.y, r.y, 100.0 * max_rel_err(t, r), 100.0*((t-r).abs()/tot).max_element());
        }
    }
}
