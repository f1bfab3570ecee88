mod common;
use aresky_atmosphere::{evaluate::AtmosphereModel, params::presets, precompute::*, precompute::scattering_density::DensityQuadrature};
use common::*;

#[test]
#[ignore]
fn explore_double_conv() {
    let name = std::env::var("ATM").unwrap_or("earth".into());
    let p = presets::preset(&name).unwrap();
    let o1 = AtmosphereModel::new(p.clone(), precompute(&p, &PrecomputeSettings::with_orders(1), &|_| {}).unwrap());
    for (polar, az) in [(24usize, 32usize), (32, 32), (48,32)] {
        let mut s = PrecomputeSettings::with_orders(2);
        s.density = DensityQuadrature { polar, azimuth: az, ..Default::default() };
        let o2 = AtmosphereModel::new(p.clone(), precompute(&p, &s, &|_| {}).unwrap());
        for (h, vz, sz, az) in [(0.0, 80.0, 80.0, 0.0), (0.0, 45.0, 85.0, 90.0), (1000.0, 89.0, 88.0, 10.0), (0.0, 60.0, 60.0, 180.0)] {
            let cam = camera_at(&p, h);
            let v = direction(vz, 0.0);
            let sd = direction(sz, az);
            let t = o2.sky_radiance(cam, v, sd).radiance - o1.sky_radiance(cam, v, sd).radiance;
            println!("polar {polar} az {az} h={h} vz={vz} sz={sz}: L2 {:.4e}", t.y);
        }
    }
    for n in [48usize] {
        for (h, vz, sz, az) in [(0.0, 80.0, 80.0, 0.0), (0.0, 45.0, 85.0, 90.0), (1000.0, 89.0, 88.0, 10.0), (0.0, 60.0, 60.0, 180.0)] {
            let cam = camera_at(&p, h);
            let r = double_scattering(&o1, cam, direction(vz, 0.0), direction(sz, az), 400, n, n);
            println!("ref n={n} h={h} vz={vz} sz={sz}: L2 {:.4e}", r.y);
        }
    }
}
