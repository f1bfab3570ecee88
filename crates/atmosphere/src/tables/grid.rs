//! Dense f32 RGB grids with multilinear interpolation. Sample positions are
//! vertex-centred: index i ↔ unit coordinate i / (n − 1), which is the
//! texel-centred GPU convention of Bruneton 2017 after its
//! `GetTextureCoordFromUnitRange` remapping.

use glam::DVec3;

/// Index of the lower neighbour and the interpolation weight of the upper one
/// for a unit coordinate `x` on `n` samples. Total: a NaN `x` reads the
/// first sample, so no input can index outside the table.
#[inline]
pub fn lerp_index(x: f64, n: usize) -> (usize, f64) {
    let x = if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
    let f = x * (n - 1) as f64;
    let i = (f as usize).min(n - 2);
    (i, f - i as f64)
}

#[inline]
fn read(data: &[f32], texel: usize) -> DVec3 {
    let o = 3 * texel;
    DVec3::new(data[o] as f64, data[o + 1] as f64, data[o + 2] as f64)
}

/// A 2D RGB table, row-major [y][x] with x the fast index.
#[derive(Debug, Clone, PartialEq)]
pub struct Table2D {
    pub width: usize,
    pub height: usize,
    pub data: Vec<f32>,
}

impl Table2D {
    pub fn new(width: usize, height: usize) -> Self {
        Table2D {
            width,
            height,
            data: vec![0.0; 3 * width * height],
        }
    }

    pub fn get(&self, x: usize, y: usize) -> DVec3 {
        read(&self.data, y * self.width + x)
    }

    pub fn set(&mut self, x: usize, y: usize, v: DVec3) {
        let o = 3 * (y * self.width + x);
        self.data[o..o + 3].copy_from_slice(&v.as_vec3().to_array());
    }

    /// Bilinear sample at unit coordinates (x, y) ∈ [0, 1]².
    #[inline]
    pub fn sample(&self, x: f64, y: f64) -> DVec3 {
        self.sample_at(&self.weights(x, y))
    }

    /// The interpolation weights of unit coordinates (x, y), for every
    /// table of this size.
    #[inline]
    pub fn weights(&self, x: f64, y: f64) -> Bilinear {
        let (ix, fx) = lerp_index(x, self.width);
        let (iy, fy) = lerp_index(y, self.height);
        Bilinear { ix, fx, iy, fy }
    }

    /// Bilinear sample with weights from [`Table2D::weights`].
    #[inline]
    pub fn sample_at(&self, w: &Bilinear) -> DVec3 {
        let (ix, iy) = (w.ix, w.iy);
        let a = self.get(ix, iy).lerp(self.get(ix + 1, iy), w.fx);
        let b = self.get(ix, iy + 1).lerp(self.get(ix + 1, iy + 1), w.fx);
        a.lerp(b, w.fy)
    }
}

/// Indices and weights of a bilinear lookup in a [`Table2D`].
#[derive(Debug, Clone, Copy)]
pub struct Bilinear {
    ix: usize,
    fx: f64,
    iy: usize,
    fy: f64,
}

impl Bilinear {
    /// The lookup's four (texel, weight) taps in a table `width` texels
    /// wide (texel = y · width + x), for tables laid out like a
    /// [`Table2D`] with any number of channels.
    #[inline]
    pub fn taps(&self, width: usize) -> [(usize, f64); 4] {
        let t = self.iy * width + self.ix;
        let (fx, fy) = (self.fx, self.fy);
        [
            (t, (1.0 - fx) * (1.0 - fy)),
            (t + 1, fx * (1.0 - fy)),
            (t + width, (1.0 - fx) * fy),
            (t + width + 1, fx * fy),
        ]
    }
}

/// A 4D RGB table indexed [r][μ][μs][ν] (ν fastest).
#[derive(Debug, Clone, PartialEq)]
pub struct Table4D {
    /// Sizes (r, μ, μs, ν).
    pub dims: [usize; 4],
    pub data: Vec<f32>,
}

/// Interpolation indices and weights of the (r, μ) part of a 4D lookup. The
/// μ index is already offset into the half of the table the ray belongs to.
#[derive(Debug, Clone, Copy)]
pub struct RMuWeights {
    pub ir: usize,
    pub fr: f64,
    pub imu: usize,
    pub fmu: f64,
}

/// Interpolation indices and weights of the (μs, ν) part of a 4D lookup.
#[derive(Debug, Clone, Copy)]
pub struct MuSNuWeights {
    pub imus: usize,
    pub fmus: f64,
    pub inu: usize,
    pub fnu: f64,
}

impl Table4D {
    pub fn new(dims: [usize; 4]) -> Self {
        Table4D {
            dims,
            data: vec![0.0; 3 * dims.iter().product::<usize>()],
        }
    }

    #[inline]
    pub fn texel_index(&self, ir: usize, imu: usize, imus: usize, inu: usize) -> usize {
        ((ir * self.dims[1] + imu) * self.dims[2] + imus) * self.dims[3] + inu
    }

    pub fn get(&self, ir: usize, imu: usize, imus: usize, inu: usize) -> DVec3 {
        read(&self.data, self.texel_index(ir, imu, imus, inu))
    }

    /// Interpolation linear in r and μ, and in (μs, ν) a blend, by
    /// `geometric` ∈ [0, 1] ([`shadow_weight`] of the lookup's μs), of
    /// linear and geometric (linear in ln(L + floor)) interpolation.
    ///
    /// Across the terminator the radiance falls about exponentially with
    /// the sun's depression (μs) and with its azimuth away from the view (ν;
    /// at twilight by e every 10° of azimuth). There linear interpolation
    /// between texels overshoots (+100 % for Earth's twilight horizon
    /// against `aresky truth`), and geometric interpolation is exact for an
    /// exponential. Where the sun is well up the light is not exponential
    /// in either, and a geometric mean would lose energy (the geometric mean
    /// is at most the arithmetic one: non-absorbing dust lost 1–3 %), so
    /// the lookup is linear there. (Geometric in r or μ would be wrong:
    /// ground rays at the ground have zero length, and zero texels would
    /// pull neighbours to 0.)
    #[inline]
    pub fn sample_in_mu_s_nu(
        &self,
        rm: &RMuWeights,
        sn: &MuSNuWeights,
        floor: f64,
        geometric: f64,
    ) -> DVec3 {
        if geometric == 0.0 || (sn.fmus == 0.0 && sn.fnu == 0.0) {
            return self.sample(rm, sn);
        }
        let corner = |imus: usize, inu: usize| {
            let w = MuSNuWeights {
                imus,
                fmus: 0.0,
                inu,
                fnu: 0.0,
            };
            self.sample(rm, &w)
        };
        let (mut ln, mut lin) = (DVec3::ZERO, DVec3::ZERO);
        for (ds, ws) in [(0, 1.0 - sn.fmus), (1, sn.fmus)] {
            for (dn, wn) in [(0, 1.0 - sn.fnu), (1, sn.fnu)] {
                let w = ws * wn;
                // Also skips NaN weights: never a tap past the edge.
                if w.is_nan() || w == 0.0 {
                    continue;
                }
                let c = corner(sn.imus + ds, sn.inu + dn);
                lin += c * w;
                let v = c.max(DVec3::ZERO) + floor;
                ln += DVec3::new(v.x.ln(), v.y.ln(), v.z.ln()) * w;
            }
        }
        let geo = DVec3::new(
            unfloor(ln.x, floor),
            unfloor(ln.y, floor),
            unfloor(ln.z, floor),
        );
        lin + (geo - lin) * geometric
    }

    /// Quadrilinear interpolation with precomputed weights.
    #[inline]
    pub fn sample(&self, rm: &RMuWeights, sn: &MuSNuWeights) -> DVec3 {
        let mut acc = DVec3::ZERO;
        let nu_taps: &[(usize, f64)] = if sn.fnu == 0.0 {
            &[(0, 1.0)]
        } else {
            &[(0, 1.0 - sn.fnu), (1, sn.fnu)]
        };
        for (dr, wr) in [(0, 1.0 - rm.fr), (1, rm.fr)] {
            for (dm, wm) in [(0, 1.0 - rm.fmu), (1, rm.fmu)] {
                for (ds, ws) in [(0, 1.0 - sn.fmus), (1, sn.fmus)] {
                    let w = wr * wm * ws;
                    // Also skips NaN weights: never a tap past the edge.
                    if w.is_nan() || w == 0.0 {
                        continue;
                    }
                    for &(dn, wn) in nu_taps {
                        let t =
                            self.texel_index(rm.ir + dr, rm.imu + dm, sn.imus + ds, sn.inu + dn);
                        acc += read(&self.data, t) * (w * wn);
                    }
                }
            }
        }
        acc
    }
}

/// A 4D table with `channels` interleaved values per texel, same indexing
/// as [`Table4D`]: the scattering density's Rayleigh and Mie parts (6 per
/// wavelength group, groups side by side, so that one lookup's weights
/// serve every group).
#[derive(Debug, Clone, PartialEq)]
pub struct Table4DChannels {
    pub dims: [usize; 4],
    pub channels: usize,
    pub data: Vec<f32>,
}

impl Table4DChannels {
    pub fn new(dims: [usize; 4], channels: usize) -> Self {
        Table4DChannels {
            dims,
            channels,
            data: vec![0.0; channels * dims.iter().product::<usize>()],
        }
    }
}

/// exp(ln_v) − floor: 0 where it is only rounding (every tap was 0, as in
/// the planet's shadow or a vacuum).
#[inline]
pub fn unfloor(ln_v: f64, floor: f64) -> f64 {
    let v = ln_v.exp();
    if v <= floor * (1.0 + 1e-6) {
        0.0
    } else {
        v - floor
    }
}

/// The weight of geometric interpolation in (μs, ν) for a lookup at the
/// sun zenith cosine μs: 1 with the sun at or below the horizon, 0 from
/// μs = 0.1 (the sun 84° from the zenith) up, smoothstep between (see
/// [`Table4D::sample_in_mu_s_nu`]).
#[inline]
pub fn shadow_weight(mu_s: f64) -> f64 {
    let t = ((SHADOW_WEIGHT_MU_S - mu_s) / SHADOW_WEIGHT_MU_S).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// μs above which the (μs, ν) lookups are linear.
pub const SHADOW_WEIGHT_MU_S: f64 = 0.1;
