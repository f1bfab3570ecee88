//! The grid on which issue 9's report judges tables against the truth,
//! and the statistics it reports. Shared by the `validate` example (which
//! writes `docs/validation.md`) and the test suite's sample of it, so that
//! both ask the same questions. Nothing here is part of the truth itself:
//! the tables only enter as a closure that answers a [`Geometry`].

use crate::{Estimate, Reference, StopRule};
use aresky_atmosphere::params::AtmosphereParameters;
use glam::DVec3;

/// Where the camera is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Camera {
    /// At an altitude (metres) above the ground sphere.
    Ground { altitude_m: f64 },
    /// In orbit at an altitude (metres), looking at the limb and down
    /// through the atmosphere at the ground.
    Orbit { altitude_m: f64 },
}

impl Camera {
    pub fn label(&self) -> String {
        match *self {
            Camera::Ground { altitude_m } if altitude_m < 1000.0 => format!("{altitude_m} m"),
            Camera::Ground { altitude_m } => format!("{} km", altitude_m / 1000.0),
            Camera::Orbit { altitude_m } => format!("orbit {} km", altitude_m / 1000.0),
        }
    }
}

/// Which way the camera looks, in the frame where the sun lies in the
/// x–z plane at +x (azimuth 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum View {
    Zenith,
    /// `elevation_deg` above the horizontal, at an azimuth from the sun's.
    Horizon {
        elevation_deg: f64,
        azimuth_deg: f64,
    },
    /// `distance_deg` from the sun, at a position angle about it (0 =
    /// straight above the sun, 90 = to its side at constant azimuth sense).
    SunRing {
        distance_deg: f64,
        position_deg: f64,
    },
    /// From orbit: the ray that grazes the planet `tangent_altitude_m` above
    /// the ground, at an azimuth from the sun's.
    Limb {
        tangent_altitude_m: f64,
        azimuth_deg: f64,
    },
    /// From orbit: `nadir_deg` from the nadir toward an azimuth from the
    /// sun's, a ray that meets the ground (the air's light over it, the
    /// aerial perspective of a planet seen from space).
    Down {
        nadir_deg: f64,
        azimuth_deg: f64,
    },
}

impl View {
    pub fn label(&self) -> String {
        match *self {
            View::Zenith => "zenith".into(),
            View::Horizon {
                elevation_deg,
                azimuth_deg,
            } => format!("{elevation_deg}° up, {azimuth_deg}° az"),
            View::SunRing {
                distance_deg,
                position_deg,
            } => format!("{distance_deg}° from sun, pa {position_deg}°"),
            View::Limb {
                tangent_altitude_m,
                azimuth_deg,
            } => format!("limb {} km, {azimuth_deg}° az", tangent_altitude_m / 1000.0),
            View::Down {
                nadir_deg,
                azimuth_deg,
            } => format!("{nadir_deg:.1}° from the nadir, {azimuth_deg}° az"),
        }
    }
}

/// One query of the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    pub camera: Camera,
    pub sun_zenith_deg: f64,
    pub view: View,
}

/// Positions and directions of a case (metres, planet centre at 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    pub camera: DVec3,
    pub view: DVec3,
    pub sun: DVec3,
}

impl Geometry {
    /// Degrees between the view and the sun.
    pub fn sun_distance_deg(&self) -> f64 {
        self.view.dot(self.sun).clamp(-1.0, 1.0).acos().to_degrees()
    }
}

fn spherical(elevation_deg: f64, azimuth_deg: f64) -> DVec3 {
    let (e, a) = (elevation_deg.to_radians(), azimuth_deg.to_radians());
    DVec3::new(e.cos() * a.cos(), e.cos() * a.sin(), e.sin())
}

impl Case {
    /// A stable name (the truth cache's key).
    pub fn id(&self) -> String {
        format!(
            "{} | sun {}° | {}",
            self.camera.label(),
            self.sun_zenith_deg,
            self.view.label()
        )
    }

    pub fn geometry(&self, params: &AtmosphereParameters) -> Geometry {
        let bottom = params.bottom_radius_m;
        let sun = spherical(90.0 - self.sun_zenith_deg, 0.0);
        let (camera, altitude) = match self.camera {
            Camera::Ground { altitude_m } | Camera::Orbit { altitude_m } => {
                (DVec3::Z * (bottom + altitude_m), altitude_m)
            }
        };
        let view = match self.view {
            View::Zenith => DVec3::Z,
            View::Horizon {
                elevation_deg,
                azimuth_deg,
            } => spherical(elevation_deg, azimuth_deg),
            View::SunRing {
                distance_deg,
                position_deg,
            } => {
                // Rotate the sun direction by `distance` toward the
                // direction `position` about it (0 = toward the zenith).
                let up = (DVec3::Z - sun * sun.z).normalize_or(DVec3::X);
                let side = sun.cross(up);
                let pa = position_deg.to_radians();
                let axis = up * pa.cos() + side * pa.sin();
                let d = distance_deg.to_radians();
                (sun * d.cos() + axis * d.sin()).normalize()
            }
            View::Limb {
                tangent_altitude_m,
                azimuth_deg,
            } => {
                // Depression below the local horizontal of the ray whose
                // closest approach is at the tangent radius: its nadir
                // angle θ has r sin θ = tangent radius.
                let r = bottom + altitude;
                let dep = ((bottom + tangent_altitude_m) / r).clamp(-1.0, 1.0).acos();
                spherical(-dep.to_degrees(), azimuth_deg)
            }
            View::Down {
                nadir_deg,
                azimuth_deg,
            } => spherical(nadir_deg - 90.0, azimuth_deg),
        };
        Geometry { camera, view, sun }
    }
}

/// Sun zenith angles of the report (degrees). 20°: for a view near the
/// zenith the forward peak then lies along μs, which Bruneton's μs map put
/// in one 36° interval (the zenith was 40–100 % too bright with dust).
pub const SUN_ZENITHS_DEG: [f64; 9] = [0.0, 20.0, 45.0, 75.0, 85.0, 89.0, 91.0, 95.0, 100.0];

/// [`SUN_ZENITHS_DEG`] as text: "0, 20, …, 95 and 100°".
pub fn sun_zeniths_text() -> String {
    let n: Vec<String> = SUN_ZENITHS_DEG.iter().map(|z| format!("{z}")).collect();
    format!("{} and {}°", n[..n.len() - 1].join(", "), n[n.len() - 1])
}

/// The report's views for a camera: near the ground the zenith, the
/// horizon ring every 30° (to 180°: the sky is mirror-symmetric about the
/// sun's vertical) and a ring 1–30° around the sun; from orbit the limb
/// and the ground below it every 30° (at [`down_nadir_deg`] for `params`).
pub fn views(camera: Camera, params: &AtmosphereParameters) -> Vec<View> {
    match camera {
        Camera::Ground { .. } => {
            let mut v = vec![View::Zenith];
            for az in (0..=180).step_by(30) {
                v.push(View::Horizon {
                    elevation_deg: 2.0,
                    azimuth_deg: az as f64,
                });
            }
            for d in [1.0, 3.0, 10.0, 30.0] {
                for pa in [0.0, 90.0] {
                    v.push(View::SunRing {
                        distance_deg: d,
                        position_deg: pa,
                    });
                }
            }
            v
        }
        Camera::Orbit { altitude_m } => {
            let nadir_deg = down_nadir_deg(params, altitude_m);
            (0..=180)
                .step_by(30)
                .flat_map(|az| {
                    [
                        View::Limb {
                            tangent_altitude_m: 10_000.0,
                            azimuth_deg: az as f64,
                        },
                        View::Down {
                            nadir_deg,
                            azimuth_deg: az as f64,
                        },
                    ]
                })
                .collect()
        }
    }
}

/// The nadir angle (degrees) of the report's views of the ground from
/// orbit: the depression below the horizontal of the ray from
/// `altitude_m` that grazes 10 km (26.2° on Mars from 400 km, 19.6° on
/// Earth). Until the limb views were mended these were the report's
/// "limb" views (the depression taken for the elevation's complement),
/// and the truth cache keeps their answers.
pub fn down_nadir_deg(params: &AtmosphereParameters, altitude_m: f64) -> f64 {
    let bottom = params.bottom_radius_m;
    ((bottom + 10_000.0) / (bottom + altitude_m))
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees()
}

/// The cameras of the report.
pub fn cameras() -> [Camera; 3] {
    [
        Camera::Ground { altitude_m: 2.0 },
        Camera::Ground {
            altitude_m: 10_000.0,
        },
        Camera::Orbit {
            altitude_m: 400_000.0,
        },
    ]
}

/// Every case of the report for one atmosphere. Views that look below the
/// horizon from the ground are left out (they see the ground).
pub fn grid(params: &AtmosphereParameters) -> Vec<Case> {
    let mut out = Vec::new();
    for camera in cameras() {
        for &sun_zenith_deg in &SUN_ZENITHS_DEG {
            for view in views(camera, params) {
                let case = Case {
                    camera,
                    sun_zenith_deg,
                    view,
                };
                if let Camera::Ground { .. } = camera {
                    if case.geometry(params).view.z < 0.5f64.to_radians().sin() {
                        continue;
                    }
                }
                out.push(case);
            }
        }
    }
    out
}

/// The sun bands of the targets table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum SunBand {
    /// Sun zenith ≤ 85°.
    Day,
    /// 85–90°.
    LowSun,
    /// 0–10° below the horizon.
    Twilight,
}

impl SunBand {
    /// Every band, in the report's column order.
    pub const ALL: [SunBand; 3] = [SunBand::Day, SunBand::LowSun, SunBand::Twilight];

    pub fn of(sun_zenith_deg: f64) -> SunBand {
        if sun_zenith_deg <= 85.0 {
            SunBand::Day
        } else if sun_zenith_deg <= 90.0 {
            SunBand::LowSun
        } else {
            SunBand::Twilight
        }
    }

    pub fn label(&self) -> &'static str {
        match self {
            SunBand::Day => "sun zenith ≤ 85°",
            SunBand::LowSun => "sun zenith 85–90°",
            SunBand::Twilight => "twilight, sun 0–10° below the horizon",
        }
    }

    /// (p95, max) targets of issue 9.
    pub fn targets(&self) -> (f64, f64) {
        match self {
            SunBand::Day => (0.015, 0.03),
            SunBand::LowSun => (0.02, 0.05),
            SunBand::Twilight => (0.05, 0.10),
        }
    }
}

/// A case answered by the truth and by the tables.
#[derive(Debug, Clone)]
pub struct Compared {
    pub case: Case,
    pub truth: DVec3,
    pub truth_standard_error: DVec3,
    pub tables: DVec3,
}

impl Compared {
    /// Relative error per channel, (tables − truth) / truth.
    pub fn relative_error(&self) -> DVec3 {
        (self.tables - self.truth) / self.truth
    }

    /// The largest |relative error| over channels.
    pub fn worst_error(&self) -> f64 {
        self.relative_error().abs().max_element()
    }

    /// [`Self::worst_error`] less twice the truth's relative standard
    /// error, at least 0: the part of the error the truth's noise cannot
    /// explain (at 95 % confidence).
    pub fn excess_error(&self) -> f64 {
        (self.worst_error() - 2.0 * self.truth_rel_error()).max(0.0)
    }

    /// The truth's largest relative standard error over channels.
    pub fn truth_rel_error(&self) -> f64 {
        (self.truth_standard_error / self.truth).max_element()
    }
}

/// Runs the truth on a case (the same streams whatever the order).
pub fn truth_of(reference: &Reference, case: &Case, rule: &StopRule, stream: u64) -> Estimate {
    let g = case.geometry(reference.params());
    reference.sky(g.camera, g.view, g.sun, rule, stream).0
}

/// p95 and max of `error` over cases whose truth is above `floor`
/// (W m⁻² sr⁻¹ nm⁻¹, every channel), and how many counted.
pub fn band_statistics(
    rows: &[&Compared],
    floor: f64,
    error: fn(&Compared) -> f64,
) -> Option<(f64, f64, usize)> {
    let mut e: Vec<f64> = rows
        .iter()
        .filter(|c| c.truth.min_element() > floor)
        .map(|c| error(c))
        .collect();
    if e.is_empty() {
        return None;
    }
    e.sort_by(f64::total_cmp);
    let p95 = e[((0.95 * e.len() as f64).ceil() as usize).clamp(1, e.len()) - 1];
    Some((p95, *e.last().unwrap(), e.len()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use aresky_atmosphere::params::presets::preset;

    /// The orbit's views are what their names say: the limb ray's closest
    /// approach to the planet's centre is the tangent radius, ahead of the
    /// camera (it grazes, it does not meet the ground); the view down
    /// meets the ground, `nadir_deg` from the nadir. (The limb views once
    /// pointed 26° from the nadir, the depression taken for the
    /// elevation's complement.)
    #[test]
    fn orbit_views_graze_the_limb_and_meet_the_ground_where_named() {
        for name in ["mars", "earth"] {
            let p = preset(name).unwrap();
            let altitude_m = 400e3;
            let nadir_deg = down_nadir_deg(&p, altitude_m);
            let mut limbs = 0;
            for case in grid(&p) {
                if !matches!(case.camera, Camera::Orbit { .. }) {
                    continue;
                }
                let g = case.geometry(&p);
                let v = g.view.normalize();
                let along = -g.camera.dot(v);
                let closest = (g.camera + v * along).length();
                match case.view {
                    View::Limb {
                        tangent_altitude_m, ..
                    } => {
                        limbs += 1;
                        assert!(along > 0.0, "{name}: {}", case.id());
                        let want = p.bottom_radius_m + tangent_altitude_m;
                        assert!(
                            (closest - want).abs() < 1.0,
                            "{name}: {} at {closest}",
                            case.id()
                        );
                    }
                    View::Down { .. } => {
                        assert!(closest < p.bottom_radius_m, "{name}: {}", case.id());
                        let from_nadir = (-v.dot(g.camera.normalize())).acos().to_degrees();
                        assert!(
                            (from_nadir - nadir_deg).abs() < 1e-9,
                            "{name}: {}",
                            case.id()
                        );
                    }
                    _ => panic!("{name}: {} from orbit", case.id()),
                }
            }
            assert_eq!(limbs, 7 * SUN_ZENITHS_DEG.len(), "{name}");
            // 26.2° on Mars, 19.6° on Earth (the labels of the report).
            let want = if name == "mars" { 26.2 } else { 19.6 };
            assert!((nadir_deg - want).abs() < 0.05, "{name}: {nadir_deg}");
        }
    }
}
