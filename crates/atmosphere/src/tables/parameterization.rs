//! Mapping between table coordinates and ray geometry, following Bruneton
//! 2017 ("Precomputed Atmospheric Scattering: a New Implementation"),
//! sections on the transmittance, scattering and irradiance textures.
//!
//! All maps use unit coordinates x ∈ [0, 1] at sample positions
//! i / (n − 1); see [`super::grid`]. With ρ = √(r² − bottom²) and
//! H = √(top² − bottom²):
//!
//! - r ↦ ρ / H (dense near the ground where density changes fastest),
//! - μ ↦ the distance to the boundary the ray ends on, normalised between its
//!   extremes; the scattering table keeps rays that meet the ground in its
//!   first half (horizon at index 0, nadir at n/2 − 1) and the others in the
//!   second half (zenith at n/2, horizon at n − 1, with the distance
//!   remapped by [`unit_from_sky_distance`] to resolve the zenith), so no
//!   interpolation crosses the horizon,
//! - μs ↦ Bruneton's distance-based map, densest near the horizon,
//! - ν ↦ the sun's azimuth about the view's vertical, 1 − √(φ/π)
//!   ([`unit_from_azimuth`]).

use super::grid::{lerp_index, MuSNuWeights, RMuWeights};
use crate::math::acos_poly;
use crate::physics::geometry::{clamp_cosine, safe_sqrt, Shell};

/// The sky half's unit coordinate x of y, the distance to the top
/// boundary normalised between its extremes (zenith 0, horizon 1):
/// y = 3x² / (1 + 2x), inverted. Bruneton's x = y puts the first texel
/// off the zenith at 27° on Mars (y grows as θ² there), where a high sun's
/// multiply scattered aureole lies; this map is uniform in angle near the
/// zenith (first texel at 6° on Mars with 128 μ texels) and keeps 3/4 of
/// the texel density at the horizon (dy/dx = 4/3 there).
#[inline]
pub fn unit_from_sky_distance(y: f64) -> f64 {
    (y + (y * y + 3.0 * y).sqrt()) / 3.0
}

/// Inverse of [`unit_from_sky_distance`].
#[inline]
pub fn sky_distance_from_unit(x: f64) -> f64 {
    3.0 * x * x / (1.0 + 2.0 * x)
}

/// Transmittance table grid: x = μ, y = r.
#[derive(Debug, Clone, Copy)]
pub struct TransmittanceGrid {
    pub shell: Shell,
}

impl TransmittanceGrid {
    /// Unit coordinates (x_μ, x_r) of the ray (r, μ) (Bruneton's
    /// `GetTransmittanceTextureUvFromRMu` without the texel-centre remap).
    #[inline]
    pub fn unit_from_r_mu(&self, r: f64, mu: f64) -> (f64, f64) {
        let h = self.shell.horizon_length_m();
        let rho = safe_sqrt(r * r - self.shell.bottom_radius_m.powi(2));
        let d = self.shell.distance_to_top_boundary(r, mu);
        let d_min = self.shell.top_radius_m - r;
        let d_max = rho + h;
        let x_mu = if d_max > d_min {
            (d - d_min) / (d_max - d_min)
        } else {
            0.0
        };
        (x_mu, rho / h)
    }

    /// Inverse of [`Self::unit_from_r_mu`].
    pub fn r_mu_from_unit(&self, x_mu: f64, x_r: f64) -> (f64, f64) {
        let h = self.shell.horizon_length_m();
        let rho = h * x_r;
        let r = (rho * rho + self.shell.bottom_radius_m.powi(2)).sqrt();
        let d_min = self.shell.top_radius_m - r;
        let d_max = rho + h;
        let d = d_min + x_mu * (d_max - d_min);
        let mu = if d == 0.0 {
            1.0
        } else {
            clamp_cosine((h * h - rho * rho - d * d) / (2.0 * r * d))
        };
        (r, mu)
    }
}

/// Scattering table grid: (r, μ, μs, ν).
#[derive(Debug, Clone, Copy)]
pub struct ScatteringGrid {
    pub shell: Shell,
    /// cos of the largest sun zenith angle covered.
    pub mu_s_min: f64,
    /// Sizes (r, μ, μs, ν).
    pub dims: [usize; 4],
}

impl ScatteringGrid {
    fn half_mu(&self) -> usize {
        self.dims[1] / 2
    }

    /// Unit coordinate of r.
    #[inline]
    pub fn unit_from_r(&self, r: f64) -> f64 {
        let rho = safe_sqrt(r * r - self.shell.bottom_radius_m.powi(2));
        rho / self.shell.horizon_length_m()
    }

    /// Unit coordinate of μ within its half of the table.
    #[inline]
    pub fn unit_from_mu(&self, r: f64, mu: f64, intersects_ground: bool) -> f64 {
        let bottom = self.shell.bottom_radius_m;
        let h = self.shell.horizon_length_m();
        let rho = safe_sqrt(r * r - bottom * bottom);
        let r_mu = r * mu;
        let disc = r_mu * r_mu - r * r + bottom * bottom;
        if intersects_ground {
            let d = -r_mu - safe_sqrt(disc);
            let d_min = r - bottom;
            let d_max = rho;
            if d_max == d_min {
                0.0
            } else {
                ((d - d_min) / (d_max - d_min)).clamp(0.0, 1.0)
            }
        } else {
            let d = -r_mu + safe_sqrt(disc + h * h);
            let d_min = self.shell.top_radius_m - r;
            let d_max = rho + h;
            unit_from_sky_distance(((d - d_min) / (d_max - d_min)).clamp(0.0, 1.0))
        }
    }

    /// Unit coordinate of μs, independent of r: Bruneton 2017's map blended
    /// with one uniform in the sun's zenith angle, by
    /// [`MU_S_ANGLE_WEIGHT`] (see there for why).
    #[inline]
    pub fn unit_from_mu_s(&self, mu_s: f64) -> f64 {
        let bottom = self.shell.bottom_radius_m;
        let d_min = self.shell.top_radius_m - bottom;
        let d_max = self.shell.horizon_length_m();
        let d = self.shell.distance_to_top_boundary(bottom, mu_s);
        let a = (d - d_min) / (d_max - d_min);
        let big_d = self.shell.distance_to_top_boundary(bottom, self.mu_s_min);
        let big_a = (big_d - d_min) / (d_max - d_min);
        let x_bruneton = ((1.0 - a / big_a).max(0.0) / (1.0 + a)).clamp(0.0, 1.0);
        let x_angle = 1.0 - mu_s.clamp(-1.0, 1.0).acos() / self.mu_s_min.acos();
        blend_mu_s_units(x_bruneton, x_angle)
    }

    /// Unit coordinate of the sun's azimuth about the view's vertical,
    /// from ν at (μ, μs) (see [`cos_sun_azimuth`] and [`unit_from_azimuth`]).
    #[inline]
    pub fn unit_from_nu(mu: f64, mu_s: f64, nu: f64) -> f64 {
        unit_from_azimuth(cos_sun_azimuth(mu, mu_s, nu))
    }

    /// Interpolation weights for the (r, μ) part of a lookup.
    #[inline]
    pub fn r_mu_weights(&self, r: f64, mu: f64, intersects_ground: bool) -> RMuWeights {
        let (ir, fr) = lerp_index(self.unit_from_r(r), self.dims[0]);
        let half = self.half_mu();
        let x = self.unit_from_mu(r, mu, intersects_ground);
        let (imu, fmu) = if intersects_ground {
            // Reversed: index 0 is the horizon (x = 1), half − 1 the nadir.
            lerp_index(1.0 - x, half)
        } else {
            let (i, f) = lerp_index(x, half);
            (i + half, f)
        };
        RMuWeights { ir, fr, imu, fmu }
    }

    /// Interpolation weights for the (μs, ν) part of a lookup.
    #[inline]
    pub fn mu_s_nu_weights(&self, mu: f64, mu_s: f64, nu: f64) -> MuSNuWeights {
        self.mu_s_nu_weights_from_units(self.unit_from_mu_s(mu_s), Self::unit_from_nu(mu, mu_s, nu))
    }

    /// [`Self::mu_s_nu_weights`] with the sun's azimuth from `across` as
    /// well ([`sun_azimuth`]): what a lookup that knows the ray's vectors
    /// uses, exact near φ = 0 and π in f32 too.
    #[inline]
    pub fn mu_s_nu_weights_across(&self, mu: f64, mu_s: f64, nu: f64, across: f64) -> MuSNuWeights {
        let x_nu = unit_from_azimuth_angle(sun_azimuth(mu, mu_s, nu, across));
        self.mu_s_nu_weights_from_units(self.unit_from_mu_s(mu_s), x_nu)
    }

    /// Interpolation weights for the (μs, ν) part of a lookup at the unit
    /// coordinates (x_μs, x_ν).
    #[inline]
    pub fn mu_s_nu_weights_from_units(&self, x_mu_s: f64, x_nu: f64) -> MuSNuWeights {
        let (imus, fmus) = lerp_index(x_mu_s, self.dims[2]);
        let (inu, fnu) = lerp_index(x_nu, self.dims[3]);
        // Texels sit exactly on ν slices; snap rounding noise (and the
        // batch map's polynomial acos, 3·10⁻⁸ of a texel) so the lookup
        // reads one slice.
        let (inu, fnu) = if fnu < 1e-6 {
            (inu, 0.0)
        } else if fnu > 1.0 - 1e-6 {
            (inu + 1, 0.0)
        } else {
            (inu, fnu)
        };
        MuSNuWeights {
            imus,
            fmus,
            inu: inu.min(self.dims[3] - 1),
            fnu: if inu + 1 >= self.dims[3] { 0.0 } else { fnu },
        }
    }

    /// The unit coordinates (x_μs, x_ν) of many (μs, ν) pairs at one view
    /// zenith cosine μ, into `x_mu_s` and `x_nu`: [`Self::unit_from_mu_s`]
    /// and [`unit_from_azimuth_angle`] of [`sun_azimuth`] (with `across`,
    /// the sun's component across the view's vertical plane, per pair), the
    /// constants hoisted and the angle by
    /// [`crate::math::angle_from_cos_sin`], so the loop has no call and
    /// vectorises (the multiple-scattering integral evaluates it at every
    /// texel of every ray node).
    pub fn units_from_mu_s_nu(
        &self,
        mu: f64,
        mu_s: &[f64],
        nu: &[f64],
        across: &[f64],
        x_mu_s: &mut [f64],
        x_nu: &mut [f64],
    ) {
        let bottom = self.shell.bottom_radius_m;
        let top2 = self.shell.top_radius_m * self.shell.top_radius_m;
        let d_min = self.shell.top_radius_m - bottom;
        let d_max = self.shell.horizon_length_m();
        let big_d = self.shell.distance_to_top_boundary(bottom, self.mu_s_min);
        let big_a = (big_d - d_min) / (d_max - d_min);
        let sin2_mu = 1.0 - mu * mu;
        let inv_max_angle = 1.0 / self.mu_s_min.acos();
        let n = mu_s.len();
        let (nu, across) = (&nu[..n], &across[..n]);
        let (x_mu_s, x_nu) = (&mut x_mu_s[..n], &mut x_nu[..n]);
        for i in 0..n {
            let ms = mu_s[i];
            // unit_from_mu_s
            let disc = bottom * bottom * (ms * ms - 1.0) + top2;
            let d = (-bottom * ms + disc.max(0.0).sqrt()).max(0.0);
            let a = (d - d_min) / (d_max - d_min);
            let x_bruneton = ((1.0 - a / big_a).max(0.0) / (1.0 + a)).clamp(0.0, 1.0);
            let x_angle = 1.0 - acos_poly(ms) * inv_max_angle;
            x_mu_s[i] = blend_mu_s_units(x_bruneton, x_angle);
            // sun_azimuth, then unit_from_azimuth_angle
            let sin2_s = (1.0 - ms * ms).max(0.0);
            let s = (sin2_mu * sin2_s).max(0.0).sqrt();
            let (cos_phi, sin_phi) = if s > 1e-9 {
                let c = ((nu[i] - mu * ms) / s).clamp(-1.0, 1.0);
                (c, (across[i].abs() / sin2_s.sqrt()).min(1.0))
            } else {
                (1.0, 0.0)
            };
            let phi = crate::math::angle_from_cos_sin(cos_phi, sin_phi);
            x_nu[i] = 1.0 - (phi * std::f64::consts::FRAC_1_PI).sqrt();
        }
    }

    /// The view zenith cosine of the scattering density's μ index `imu`:
    /// uniform in the view zenith angle, zenith first, one axis for the
    /// whole sphere. The density integrates over every incoming
    /// direction, so it is smooth where a ray starts to meet the ground
    /// and needs no ground and sky halves; Bruneton's distance map, made
    /// for the radiance of such rays, leaves it 15–30° between texels
    /// looking steeply down from low altitudes (dust's order-2 density
    /// +30–48 % between texels there, ±4 % at them).
    pub fn density_texel_mu(&self, imu: usize) -> f64 {
        let n = self.dims[1];
        if imu == 0 {
            return 1.0;
        }
        if imu == n - 1 {
            return -1.0;
        }
        (std::f64::consts::PI * imu as f64 / (n - 1) as f64).cos()
    }

    /// Interpolation weights of a (r, μ) lookup in the scattering density
    /// ([`Self::density_texel_mu`]).
    #[inline]
    pub fn density_r_mu_weights(&self, r: f64, mu: f64) -> RMuWeights {
        let (ir, fr) = lerp_index(self.unit_from_r(r), self.dims[0]);
        let x = clamp_cosine(mu).acos() * std::f64::consts::FRAC_1_PI;
        let (imu, fmu) = lerp_index(x, self.dims[1]);
        RMuWeights { ir, fr, imu, fmu }
    }

    /// Radius (m) of the r index.
    pub fn texel_r(&self, ir: usize) -> f64 {
        let h = self.shell.horizon_length_m();
        let rho = h * ir as f64 / (self.dims[0] - 1) as f64;
        (rho * rho + self.shell.bottom_radius_m.powi(2)).sqrt()
    }

    /// (μ, intersects_ground) of the μ index at radius r.
    pub fn texel_mu(&self, r: f64, imu: usize) -> (f64, bool) {
        let bottom = self.shell.bottom_radius_m;
        let h = self.shell.horizon_length_m();
        let rho = safe_sqrt(r * r - bottom * bottom);
        let half = self.half_mu();
        if imu < half {
            let x = (half - 1 - imu) as f64 / (half - 1) as f64;
            let d_min = r - bottom;
            let d_max = rho;
            let d = d_min + (d_max - d_min) * x;
            // The nadir exactly at x = 0 (as the GPU, where f32 would
            // tilt it and its sun azimuth with it).
            let mu = if d == 0.0 || x == 0.0 {
                -1.0
            } else {
                clamp_cosine(-(rho * rho + d * d) / (2.0 * r * d))
            };
            (mu, true)
        } else {
            let x = (imu - half) as f64 / (half - 1) as f64;
            let d_min = self.shell.top_radius_m - r;
            let d_max = rho + h;
            let d = d_min + (d_max - d_min) * sky_distance_from_unit(x);
            // The zenith exactly at x = 0 (see the nadir).
            let mu = if d == 0.0 || x == 0.0 {
                1.0
            } else {
                clamp_cosine((h * h - rho * rho - d * d) / (2.0 * r * d))
            };
            (mu, false)
        }
    }

    /// μs of the μs index.
    pub fn texel_mu_s(&self, imus: usize) -> f64 {
        let x = imus as f64 / (self.dims[2] - 1) as f64;
        // The blended map has no closed inverse: bisect the sun's zenith
        // angle (x falls with it), to f64 precision.
        let (mut lo, mut hi) = (0.0f64, self.mu_s_min.acos());
        for _ in 0..MU_S_BISECTIONS {
            let mid = 0.5 * (lo + hi);
            if self.unit_from_mu_s(mid.cos()) > x {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        clamp_cosine((0.5 * (lo + hi)).cos())
    }

    /// ν of the ν index at (μ, μs): the sun's azimuth of that index about
    /// the view's vertical, so every index holds a possible geometry.
    pub fn texel_nu(&self, inu: usize, mu: f64, mu_s: f64) -> f64 {
        let cos_phi = cos_azimuth_from_unit(inu as f64 / (self.dims[3] - 1) as f64);
        let s = safe_sqrt((1.0 - mu * mu) * (1.0 - mu_s * mu_s));
        clamp_nu(mu * mu_s + s * cos_phi, mu, mu_s)
    }

    /// The sun's component across the view's vertical plane, sin φ √(1 −
    /// μs²), at the ν index `inu` (the argument `across` of
    /// [`sun_azimuth`]).
    pub fn texel_sun_across(&self, inu: usize, mu_s: f64) -> f64 {
        let y = 1.0 - inu as f64 / (self.dims[3] - 1) as f64;
        (std::f64::consts::PI * y * y).sin() * safe_sqrt(1.0 - mu_s * mu_s)
    }
}

/// The weight of the map uniform in the sun's zenith angle in the μs
/// coordinate, beside Bruneton 2017's (`ScatteringGrid::unit_from_mu_s`).
/// Bruneton's map spends its texels near the horizon: with 32 of them the
/// last interval spans sun zenith angles 0–36° on Mars (0–45° on Earth). A
/// view near the zenith sees the sun at an angle that is the sun's zenith
/// angle, so there the forward peak of dust's higher orders lies along μs
/// alone, and linear interpolation across that interval made the zenith
/// under a sun 20° up 53 % too bright in red and 175 % in blue (`mars`
/// against `aresky truth`). With a quarter of the uniform map and 38 μs
/// texels the top intervals are 10–12° wide, the horizon band keeps its
/// texels, and that zenith is within 4 % (`docs/validation/
/// resolution-study.md`, third round).
pub const MU_S_ANGLE_WEIGHT: f64 = 0.25;

/// Bisection steps of `ScatteringGrid::texel_mu_s` (the angle to 2⁻⁶⁰ of
/// its range).
const MU_S_BISECTIONS: usize = 60;

/// The μs coordinate from Bruneton's and the angle-uniform one.
#[inline]
pub fn blend_mu_s_units(x_bruneton: f64, x_angle: f64) -> f64 {
    ((1.0 - MU_S_ANGLE_WEIGHT) * x_bruneton + MU_S_ANGLE_WEIGHT * x_angle).clamp(0.0, 1.0)
}

/// Clamps ν = cos(view, sun) to [μμs − √((1−μ²)(1−μs²)), μμs + √(…)].
/// (max/min rather than `clamp`, which panics on NaN bounds.)
#[inline]
pub fn clamp_nu(nu: f64, mu: f64, mu_s: f64) -> f64 {
    let s = safe_sqrt((1.0 - mu * mu) * (1.0 - mu_s * mu_s));
    nu.max(mu * mu_s - s).min(mu * mu_s + s)
}

/// cos φ of the sun's azimuth φ about the view's vertical, from
/// ν = μ μs + cos φ √((1 − μ²)(1 − μs²)); 1 where the view or the sun is
/// vertical (then ν = μ μs whatever φ).
#[inline]
pub fn cos_sun_azimuth(mu: f64, mu_s: f64, nu: f64) -> f64 {
    let s = safe_sqrt((1.0 - mu * mu) * (1.0 - mu_s * mu_s));
    if s > 1e-9 {
        ((nu - mu * mu_s) / s).clamp(-1.0, 1.0)
    } else {
        1.0
    }
}

/// The sun's azimuth φ ∈ [0, π] about the view's vertical (radians), from
/// cos φ ([`cos_sun_azimuth`]) and `across` = sin φ √(1 − μs²), the sun's
/// component across the view's vertical plane. Along a ray that plane holds
/// the ray and the planet's centre at every point, so `across` is the same
/// at every point: a ray's texel gives it exactly, where acos of a cosine
/// rounded in f32 would lose φ near 0 and π (10⁻³ rad at φ = 0, a sixth of
/// a ν texel, enough to misread the forward peak by 1 %).
#[inline]
pub fn sun_azimuth(mu: f64, mu_s: f64, nu: f64, across: f64) -> f64 {
    let sin_s = safe_sqrt(1.0 - mu_s * mu_s);
    let sin_phi = if sin_s > 1e-9 {
        (across.abs() / sin_s).min(1.0)
    } else {
        0.0
    };
    crate::math::angle_from_cos_sin(cos_sun_azimuth(mu, mu_s, nu), sin_phi)
}

/// The sun's component across the vertical plane of a ray at `up` (the
/// unit vector from the planet's centre) along `view`, sin φ √(1 − μs²):
/// `sun` · (up × view) / |up × view|, 0 for a vertical ray (the argument
/// `across` of [`sun_azimuth`]).
#[inline]
pub fn sun_across(up: glam::DVec3, view: glam::DVec3, sun: glam::DVec3) -> f64 {
    let n = up.cross(view);
    let l = n.length();
    if l > 1e-9 {
        sun.dot(n) / l
    } else {
        0.0
    }
}

/// The 4th coordinate of the sun's azimuth angle φ (radians), 1 − √(φ/π)
/// ([`unit_from_azimuth`] of cos φ).
#[inline]
pub fn unit_from_azimuth_angle(phi: f64) -> f64 {
    1.0 - (phi.clamp(0.0, std::f64::consts::PI) * std::f64::consts::FRAC_1_PI).sqrt()
}

/// The 4th coordinate, u = 1 − √(φ/π): the sun's azimuth φ about the
/// view's vertical, densest toward the sun (φ = 0, u = 1) where a dusty
/// sky's multiply scattered aureole is sharp.
///
/// Why not Bruneton's u = (ν + 1)/2: most ν of a uniform grid are
/// impossible at a given (μ, μs) and clamp to the nearest possible one, so
/// a lookup at the edge of the possible range mixes the edge value with a
/// value up to a whole texel inside it (10 % low at the horizon toward a
/// Martian sun, measured against `aresky truth`), and the forward peak gets
/// one texel 44° wide.
#[inline]
pub fn unit_from_azimuth(cos_phi: f64) -> f64 {
    1.0 - (cos_phi.clamp(-1.0, 1.0).acos() / std::f64::consts::PI).sqrt()
}

/// cos φ of the unit coordinate u (inverse of [`unit_from_azimuth`]).
#[inline]
pub fn cos_azimuth_from_unit(u: f64) -> f64 {
    let y = (1.0 - u).clamp(0.0, 1.0);
    (std::f64::consts::PI * y * y).cos()
}

/// Irradiance table grid: x = μs ∈ [−0.2, 1] linear, y = r linear in altitude.
#[derive(Debug, Clone, Copy)]
pub struct IrradianceGrid {
    pub shell: Shell,
}

/// Lowest μs of the irradiance table (Bruneton 2017's choice).
pub const IRRADIANCE_MU_S_MIN: f64 = -0.2;

impl IrradianceGrid {
    #[inline]
    pub fn unit_from_r_mu_s(&self, r: f64, mu_s: f64) -> (f64, f64) {
        let x_r = (r - self.shell.bottom_radius_m)
            / (self.shell.top_radius_m - self.shell.bottom_radius_m);
        let x_mu_s = (mu_s - IRRADIANCE_MU_S_MIN) / (1.0 - IRRADIANCE_MU_S_MIN);
        (x_mu_s, x_r)
    }

    pub fn r_mu_s_from_unit(&self, x_mu_s: f64, x_r: f64) -> (f64, f64) {
        let r = self.shell.bottom_radius_m
            + x_r * (self.shell.top_radius_m - self.shell.bottom_radius_m);
        let mu_s = clamp_cosine(IRRADIANCE_MU_S_MIN + x_mu_s * (1.0 - IRRADIANCE_MU_S_MIN));
        (r, mu_s)
    }
}
