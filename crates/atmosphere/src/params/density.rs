//! Density profiles (Bruneton 2017 `DensityProfile`): layers of
//! exp_term·exp(exp_scale·h) + linear_term·h + constant_term, clamped to
//! [0, 1], with h the altitude above the ground in metres.

/// One layer. `width_m` is ignored for the last layer (it extends to the top).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DensityLayer {
    /// Layer thickness, metres.
    pub width_m: f64,
    /// Dimensionless factor of the exponential term.
    pub exp_term: f64,
    /// m⁻¹ (−1 / scale height for an exponential profile).
    pub exp_scale_per_m: f64,
    /// m⁻¹.
    pub linear_term_per_m: f64,
    /// Dimensionless.
    pub constant_term: f64,
}

impl DensityLayer {
    /// An exponential layer exp(−h / H), `scale_height_m` = H.
    pub fn exponential(scale_height_m: f64) -> Self {
        DensityLayer {
            exp_term: 1.0,
            exp_scale_per_m: -1.0 / scale_height_m,
            ..Default::default()
        }
    }

    /// Uniform density 1 (a homogeneous layer).
    pub fn constant() -> Self {
        DensityLayer {
            constant_term: 1.0,
            ..Default::default()
        }
    }

    /// Layer density at altitude `altitude_m`, clamped to [0, 1].
    pub fn density(&self, altitude_m: f64) -> f64 {
        let d = self.exp_term * (self.exp_scale_per_m * altitude_m).exp()
            + self.linear_term_per_m * altitude_m
            + self.constant_term;
        d.clamp(0.0, 1.0)
    }
}

/// Layers stacked from the ground up; altitudes are absolute (above ground),
/// not relative to the layer's base, as in Bruneton 2017.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DensityProfile {
    pub layers: Vec<DensityLayer>,
}

impl DensityProfile {
    pub fn new(layers: Vec<DensityLayer>) -> Self {
        DensityProfile { layers }
    }

    /// Density ratio (dimensionless, in [0, 1]) at `altitude_m`; 0 without layers.
    pub fn density(&self, altitude_m: f64) -> f64 {
        let mut base = 0.0;
        for (i, layer) in self.layers.iter().enumerate() {
            if i + 1 == self.layers.len() || altitude_m < base + layer.width_m {
                return layer.density(altitude_m);
            }
            base += layer.width_m;
        }
        0.0
    }

    /// Altitudes (m) where the density may have a kink: the boundaries
    /// between layers and, for linear layers, where the clamp to [0, 1]
    /// starts or stops acting. Quadrature splits there.
    pub fn kink_altitudes_m(&self) -> Vec<f64> {
        let mut out = Vec::new();
        let mut base = 0.0;
        let n = self.layers.len();
        for (i, layer) in self.layers.iter().enumerate() {
            let top = if i + 1 == n {
                f64::INFINITY
            } else {
                base + layer.width_m
            };
            if layer.exp_term == 0.0 && layer.linear_term_per_m != 0.0 {
                for level in [0.0, 1.0] {
                    let h = (level - layer.constant_term) / layer.linear_term_per_m;
                    if h > base && h < top {
                        out.push(h);
                    }
                }
            }
            if i + 1 < n {
                out.push(top);
            }
            base = top;
        }
        out
    }

    /// The profile above a ground `elevation_m` higher than this one's
    /// (lower if negative), in the same absolute altitudes: with a the new
    /// altitude, ρ'(a) = ρ(a + elevation_m) / k. k ≥ 1 keeps ρ' within
    /// Bruneton's [0, 1] where a lowered ground reaches densities above 1
    /// (below the datum an exponential exceeds 1): the caller multiplies
    /// the component's coefficients by k. Returns (profile, k).
    ///
    /// Each layer's terms become e·exp(s·Δ)/k, l/k, (c + l·Δ)/k and its top
    /// moves down by Δ; layers wholly below the new ground are dropped. A
    /// density the old profile clamped to 1 above the old ground is
    /// divided by k too (no preset has one).
    pub fn raised(&self, elevation_m: f64) -> (DensityProfile, f64) {
        let dh = elevation_m;
        let n = self.layers.len();
        let mut layers = Vec::new();
        let mut base = 0.0;
        for (i, l) in self.layers.iter().enumerate() {
            let last = i + 1 == n;
            let top = base + l.width_m;
            base = top;
            if !last && top <= dh {
                continue;
            }
            let new_base = layers.iter().map(|l: &DensityLayer| l.width_m).sum::<f64>();
            layers.push(DensityLayer {
                width_m: if last { l.width_m } else { top - dh - new_base },
                exp_term: l.exp_term * (l.exp_scale_per_m * dh).exp(),
                exp_scale_per_m: l.exp_scale_per_m,
                linear_term_per_m: l.linear_term_per_m,
                constant_term: l.constant_term + l.linear_term_per_m * dh,
            });
        }
        // The largest unclamped density over the added depth [0, −Δ] of the
        // first layer (elsewhere the old profile's values hold).
        let k = match layers.first() {
            Some(first) if dh < 0.0 => (0..=64)
                .map(|j| {
                    let a = -dh * j as f64 / 64.0;
                    first.exp_term * (first.exp_scale_per_m * a).exp()
                        + first.linear_term_per_m * a
                        + first.constant_term
                })
                .fold(1.0, f64::max),
            _ => 1.0,
        };
        for l in &mut layers {
            l.exp_term /= k;
            l.linear_term_per_m /= k;
            l.constant_term /= k;
        }
        (DensityProfile { layers }, k)
    }

    /// Smallest exponential scale height (m) among the layers, if any.
    pub fn min_scale_height_m(&self) -> Option<f64> {
        self.layers
            .iter()
            .filter(|l| l.exp_term != 0.0 && l.exp_scale_per_m != 0.0)
            .map(|l| 1.0 / l.exp_scale_per_m.abs())
            .reduce(f64::min)
    }
}
