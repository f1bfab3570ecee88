//! Ray geometry in a spherical shell (Bruneton 2017, section "Distance to the
//! top/bottom atmosphere boundary"). A ray starts at radius `r` (metres) with
//! `mu` the cosine of its zenith angle.

/// The atmosphere's spherical shell, radii in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shell {
    pub bottom_radius_m: f64,
    pub top_radius_m: f64,
}

/// `v / |v|` without overflow or underflow (scaled by its largest component
/// first, so `[1e200, 0, 0]` is the x axis); `None` for a zero or
/// non-finite vector.
pub fn unit_direction(v: glam::DVec3) -> Option<glam::DVec3> {
    if !v.is_finite() {
        return None;
    }
    let m = v.abs().max_element();
    if m == 0.0 {
        return None;
    }
    let u = v / m;
    Some(u / u.length())
}

pub fn clamp_cosine(mu: f64) -> f64 {
    mu.clamp(-1.0, 1.0)
}

pub fn safe_sqrt(a: f64) -> f64 {
    a.max(0.0).sqrt()
}

impl Shell {
    pub fn clamp_radius(&self, r: f64) -> f64 {
        r.clamp(self.bottom_radius_m, self.top_radius_m)
    }

    /// H = √(top² − bottom²): the distance to the top boundary along a ray
    /// tangent to the ground, metres.
    pub fn horizon_length_m(&self) -> f64 {
        safe_sqrt(self.top_radius_m.powi(2) - self.bottom_radius_m.powi(2))
    }

    /// Distance (m) along the ray to the top boundary, solving
    /// |x + d v|² = top², largest root.
    pub fn distance_to_top_boundary(&self, r: f64, mu: f64) -> f64 {
        let disc = r * r * (mu * mu - 1.0) + self.top_radius_m * self.top_radius_m;
        (-r * mu + safe_sqrt(disc)).max(0.0)
    }

    /// Distance (m) along the ray to the ground sphere, smallest root.
    pub fn distance_to_bottom_boundary(&self, r: f64, mu: f64) -> f64 {
        let disc = r * r * (mu * mu - 1.0) + self.bottom_radius_m * self.bottom_radius_m;
        (-r * mu - safe_sqrt(disc)).max(0.0)
    }

    /// Whether the ray (r, μ) meets the ground: μ < 0 and r²(μ² − 1) + bottom² ≥ 0.
    pub fn ray_intersects_ground(&self, r: f64, mu: f64) -> bool {
        mu < 0.0 && r * r * (mu * mu - 1.0) + self.bottom_radius_m * self.bottom_radius_m >= 0.0
    }

    /// Distance to the boundary the ray ends on (ground if it meets it).
    pub fn distance_to_nearest_boundary(&self, r: f64, mu: f64, intersects_ground: bool) -> f64 {
        if intersects_ground {
            self.distance_to_bottom_boundary(r, mu)
        } else {
            self.distance_to_top_boundary(r, mu)
        }
    }

    /// Cosine of the zenith angle of the horizon seen from radius r (≤ 0).
    pub fn mu_horizon(&self, r: f64) -> f64 {
        -safe_sqrt(1.0 - (self.bottom_radius_m / r).powi(2))
    }

    /// Radius and zenith cosine at distance d along the ray (r, μ).
    pub fn point_along_ray(&self, r: f64, mu: f64, d: f64) -> (f64, f64) {
        let r_d = (d * d + 2.0 * r * mu * d + r * r).sqrt();
        let mu_d = if r_d > 0.0 {
            clamp_cosine((r * mu + d) / r_d)
        } else {
            1.0
        };
        (r_d, mu_d)
    }
}
