//! Tables whose bottom is a site's real altitude (`with_ground_elevation`):
//! the profiles keep their absolute altitudes, so the column above the
//! site is the analytic column of the original profiles from there.

use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::params::AtmosphereParameters;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_atmosphere::tables::TableResolution;
use glam::DVec3;

/// ∫ β ρ dh from `from_m` (absolute altitude above the original bottom) to
/// the top, for single-layer exponential profiles, without the [0, 1]
/// clamp (the true exponential): β H (e^(−h₀/H) − e^(−h_top/H)).
fn analytic_vertical_optical_depth(p: &AtmosphereParameters, from_m: f64) -> DVec3 {
    let top = p.top_radius_m - p.bottom_radius_m;
    let column = |beta: DVec3, profile: &aresky_atmosphere::params::density::DensityProfile| {
        assert_eq!(profile.layers.len(), 1, "one exponential layer");
        let l = profile.layers[0];
        assert!(l.linear_term_per_m == 0.0 && l.constant_term == 0.0 && l.exp_term == 1.0);
        let h = -1.0 / l.exp_scale_per_m;
        beta * h * ((-from_m / h).exp() - (-top / h).exp())
    };
    let mut tau = DVec3::ZERO;
    if let Some(c) = &p.rayleigh {
        tau += column(c.scattering_per_m, &c.density);
    }
    if let Some(c) = &p.mie {
        tau += column(c.extinction_per_m, &c.density);
    }
    assert!(p.absorption.is_none());
    tau
}

fn vertical_optical_depth(p: &AtmosphereParameters, above_bottom_m: f64) -> DVec3 {
    let settings = PrecomputeSettings {
        resolution: TableResolution::small(),
        ..PrecomputeSettings::with_orders(1)
    };
    let model = AtmosphereModel::new(p.clone(), precompute(p, &settings, &|_| {}).unwrap());
    let t = model.transmittance_to_top(p.bottom_radius_m + above_bottom_m, 1.0);
    DVec3::new(-t.x.ln(), -t.y.ln(), -t.z.ln())
}

#[test]
fn the_column_above_the_camera_is_the_one_from_its_true_altitude() {
    let mars = preset("mars").unwrap();
    // Gale's floor (−4.5 km), the datum, Olympus Mons' summit (+21 km).
    for site_m in [-4500.0, 0.0, 21_000.0] {
        let at_site = mars.with_ground_elevation(site_m).unwrap();
        assert_eq!(at_site.bottom_radius_m, mars.bottom_radius_m + site_m);
        assert_eq!(at_site.top_radius_m, mars.top_radius_m);
        let camera_m = 2.0;
        let got = vertical_optical_depth(&at_site, camera_m);
        let want = analytic_vertical_optical_depth(&mars, site_m + camera_m);
        let err = ((got - want) / want).abs().max_element();
        println!("site {site_m} m: τ {got:.4?}, analytic {want:.4?}, error {err:.1e}");
        assert!(err < 2e-3, "site {site_m} m: {got:?} vs {want:?}");
    }
    // The datum's tables put 1.5× too little air over Gale (e^(4.5/11)).
    let datum = vertical_optical_depth(&mars, 2.0);
    let gale = analytic_vertical_optical_depth(&mars, -4498.0);
    assert!((gale / datum).min_element() > 1.4, "{gale:?} vs {datum:?}");
}

#[test]
fn raised_profiles_are_the_old_ones_shifted() {
    // Earth's ozone is two linear layers (a tent at 10–40 km): raising the
    // ground keeps every absolute altitude's density, exactly.
    let earth = preset("earth").unwrap();
    for dh in [1500.0, 12_000.0, -800.0] {
        let p = earth.with_ground_elevation(dh).unwrap();
        for (old, new, scale) in [
            (
                &earth.absorption.as_ref().unwrap().density,
                &p.absorption.as_ref().unwrap().density,
                p.absorption.as_ref().unwrap().extinction_per_m.x
                    / earth.absorption.as_ref().unwrap().extinction_per_m.x,
            ),
            (
                &earth.rayleigh.as_ref().unwrap().density,
                &p.rayleigh.as_ref().unwrap().density,
                p.rayleigh.as_ref().unwrap().scattering_per_m.x
                    / earth.rayleigh.as_ref().unwrap().scattering_per_m.x,
            ),
        ] {
            // Where the old profile is defined (≥ its ground); below it, the
            // Mars case below checks the extended exponential.
            for a in (0..=600)
                .map(|i| i as f64 * 100.0)
                .filter(|a| a + dh >= 0.0)
            {
                let (want, got) = (old.density(a + dh), scale * new.density(a));
                assert!(
                    (want - got).abs() < 1e-12 + 1e-9 * want,
                    "Δ {dh} m, altitude {a} m: {got} vs {want}"
                );
            }
        }
    }
    // Below the datum the exponential exceeds 1: the coefficient carries it.
    let mars = preset("mars").unwrap();
    let low = mars.with_ground_elevation(-4500.0).unwrap();
    let k = low.rayleigh.as_ref().unwrap().scattering_per_m.x
        / mars.rayleigh.as_ref().unwrap().scattering_per_m.x;
    let h = -1.0 / mars.rayleigh.as_ref().unwrap().density.layers[0].exp_scale_per_m;
    assert!((k - (4500.0 / h).exp()).abs() < 1e-9, "k = {k}");
    for bad in [f64::NAN, 1e9, -1e9] {
        let e = mars.with_ground_elevation(bad).unwrap_err().to_string();
        assert!(e.contains("ground_elevation_m"), "{e}");
    }
}
