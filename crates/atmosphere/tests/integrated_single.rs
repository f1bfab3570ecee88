//! Single scattering integrated along each view ray (`evaluate::single`)
//! against the tests' own direct integral (no tables, a point sun), by day,
//! under a low sun, in twilight and 1° from the sun in dust; and the table
//! of multiple scattering (`precompute::multiple`) against the chain it is
//! derived from.

mod common;
use aresky_atmosphere::evaluate::AtmosphereModel;
use aresky_atmosphere::params::presets::preset;
use aresky_atmosphere::precompute::multiple::with_multiple_scattering;
use aresky_atmosphere::precompute::{precompute, PrecomputeSettings};
use aresky_atmosphere::tables::TableResolution;
use glam::DVec3;

/// Small scattering tables, the default transmittance (the sun's optical
/// depth is read from it).
fn settings(orders: usize) -> PrecomputeSettings {
    PrecomputeSettings {
        resolution: TableResolution {
            transmittance_mu: 512,
            transmittance_r: 128,
            ..TableResolution::small()
        },
        ..PrecomputeSettings::with_orders(orders)
    }
}

/// (classic, integrated) models of `name` with `orders` orders.
fn models(name: &str, orders: usize) -> (AtmosphereModel, AtmosphereModel) {
    let p = preset(name).unwrap();
    let s = settings(orders);
    let classic = precompute(&p, &s, &|_| {}).unwrap();
    let integrated = AtmosphereModel::new(
        p.clone(),
        with_multiple_scattering(&p, classic.clone(), &s).unwrap(),
    );
    assert!(integrated.integrates_single_scattering());
    (AtmosphereModel::new(p, classic), integrated)
}

/// A view `elevation_deg` up, `azimuth_deg` from the sun's azimuth, with
/// the sun at `sun_zenith_deg`.
fn geometry(sun_zenith_deg: f64, elevation_deg: f64, azimuth_deg: f64) -> (DVec3, DVec3) {
    (
        common::direction(90.0 - elevation_deg, azimuth_deg),
        common::direction(sun_zenith_deg, 0.0),
    )
}

#[test]
fn integrated_single_scattering_matches_a_direct_integral() {
    // (atmosphere, altitude m, sun zenith °, view elevation °, azimuth °,
    // bound): by day, a low sun, twilight (Earth's worst views), and dust
    // 1° below a sun 85° from the zenith.
    let cases = [
        ("earth", 2.0, 45.0, 30.0, 90.0, 0.005),
        ("earth", 2.0, 89.0, 2.0, 120.0, 0.005),
        ("earth", 2.0, 91.0, 2.0, 180.0, 0.01),
        ("earth", 10_000.0, 100.0, 2.0, 30.0, 0.01),
        ("earth", 10_000.0, 95.0, 2.0, 120.0, 0.01),
        ("mars", 2.0, 85.0, 4.0, 0.0, 0.005),
    ];
    let mut classic_worst = 0.0f64;
    for name in ["earth", "mars"] {
        let (classic, mut integrated) = models(name, 1);
        // The direct integral's sun is a point (as `aresky truth`'s).
        integrated.params.sun_angular_radius_rad = 1e-9;
        let p = &integrated.params;
        for &(_, h, sun_z, el, az, bound) in cases.iter().filter(|c| c.0 == name) {
            let cam = common::camera_at(p, h);
            let (view, sun) = geometry(sun_z, el, az);
            let direct = common::single_scattering(p, cam, view, sun, 8000, 400);
            let got = integrated.sky_radiance(cam, view, sun).radiance;
            let old = classic.sky_radiance(cam, view, sun).radiance;
            let err = common::max_rel_err(got, direct);
            let old_err = common::max_rel_err(old, direct);
            println!(
                "{name} {h} m, sun {sun_z}°, {el}° up, {az}°: integrated {:.3} %, tables {:.2} %",
                100.0 * err,
                100.0 * old_err
            );
            assert!(err < bound, "{name} sun {sun_z} az {az}: {err}");
            classic_worst = classic_worst.max(old_err);
        }
    }
    // The twilight cases are what the tables cannot interpolate.
    assert!(classic_worst > 0.1, "{classic_worst}");
}

/// With one order, the tables hold only single scattering, so their
/// multiple scattering is zero; with two orders the Rayleigh part holds
/// the order-2 light, and the Mie part is zero without δ-M (the same
/// nodes give the same single scattering, bit for bit) and the stronger
/// beam's excess with it (dust: about the truncated share f of single Mie
/// scattering, 1.2 % in blue at a thin column's 1.8°). On Mars both are
/// some 1e-3 of the scattering table's largest value (4.96e-3 and 5.40e-3
/// of 6.11): the CO₂'s order-2 light is faint beside the dust's aureole.
#[test]
fn multiple_scattering_tables_hold_what_single_scattering_leaves() {
    for (name, orders) in [("earth", 1), ("earth", 2), ("mars", 2)] {
        let (classic, integrated) = models(name, orders);
        let m = integrated.tables.multiple_scattering.as_ref().unwrap();
        let largest = |d: &[f32]| d.iter().fold(0.0f32, |a, &b| a.max(b));
        let (rayleigh, mie) = (largest(&m.rayleigh.data), largest(&m.mie.data));
        let scale = largest(&classic.tables.scattering.data);
        println!("{name} {orders}: M_R {rayleigh:e}, M_M {mie:e}, S {scale:e}");
        match (name, orders) {
            ("earth", 1) => assert!(rayleigh < 1e-6 * scale && mie == 0.0),
            ("earth", 2) => assert!(rayleigh > 1e-3 * scale && mie == 0.0),
            _ => assert!(rayleigh > 1e-4 * scale && mie > 1e-4 * scale),
        }
    }
}

/// Order 2's Mie part read apart (÷ p ⊛ p, `tables::MieQuotient`) between
/// the ν texels of small tables, against tables of 4× the ν texels (whose
/// own texels lie between those, where the interpolation is least
/// exact): dust 2° up under a sun 85° from the zenith, where order 2's
/// aureole is narrower than the texels. Read apart, the coarse tables
/// follow the fine ones far closer than with order 2 whole in the
/// Rayleigh table (÷ p_R); single scattering, integrated per ray, is the
/// same in all of them.
#[test]
fn mie_quotient_read_apart_follows_finer_nu_texels() {
    let p = preset("mars").unwrap();
    let with_nu = |nu: usize| PrecomputeSettings {
        resolution: TableResolution {
            scattering_nu: nu,
            ..settings(2).resolution
        },
        ..settings(2)
    };
    // (order 2's Mie part apart, whole in the Rayleigh table).
    let models = |s: &PrecomputeSettings| {
        let tables = precompute(&p, s, &|_| {}).unwrap();
        assert!(tables.mie_quotient.is_some());
        let mut whole = tables.clone();
        whole.mie_quotient = None;
        let pair = |t| AtmosphereModel::new(p.clone(), with_multiple_scattering(&p, t, s).unwrap());
        (pair(tables), pair(whole))
    };
    let coarse = models(&with_nu(8));
    let (fine, _) = models(&with_nu(29));
    let cam = common::camera_at(&p, 2.0);
    let (mut apart_worst, mut whole_worst) = (0.0f64, 0.0f64);
    for az in (90..=175).step_by(5) {
        let (view, sun) = geometry(85.0, 2.0, az as f64);
        let want = fine.sky_radiance(cam, view, sun).radiance;
        let apart = common::max_rel_err(coarse.0.sky_radiance(cam, view, sun).radiance, want);
        let whole = common::max_rel_err(coarse.1.sky_radiance(cam, view, sun).radiance, want);
        println!(
            "{az}° from the sun: apart {:.2} %, whole {:.2} %",
            100.0 * apart,
            100.0 * whole
        );
        apart_worst = apart_worst.max(apart);
        whole_worst = whole_worst.max(whole);
    }
    // Measured: apart ≤ 4.8 % (140–170°), whole up to 24 % (the small
    // tables' 8 ν texels are 26° apart; the default's 14, 14°).
    assert!(
        apart_worst < 0.3 * whole_worst,
        "apart {apart_worst}, whole {whole_worst}"
    );
    assert!(apart_worst < 0.06, "apart {apart_worst}");
}
