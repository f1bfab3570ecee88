// Ray geometry in a spherical shell: the twins of
// aresky_atmosphere::physics::geometry (lengths in metres, angles as cosines).

fn clamp_cosine(mu: f32) -> f32 {
    return clamp(mu, -1.0, 1.0);
}

fn safe_sqrt(a: f32) -> f32 {
    return sqrt(max(a, 0.0));
}

fn clamp_radius(r: f32) -> f32 {
    return clamp(r, atmosphere.bottom_radius, atmosphere.top_radius);
}

// r² − bottom², as (r − b)(r + b) to keep f32 precision near the ground.
// No Rust twin: the CPU computes r² − b² directly, in f64, which has the
// precision this form keeps in f32.
fn rho_squared(r: f32) -> f32 {
    let b = atmosphere.bottom_radius;
    return (r - b) * (r + b);
}

fn horizon_length_m() -> f32 {
    let b = atmosphere.bottom_radius;
    let t = atmosphere.top_radius;
    return safe_sqrt((t - b) * (t + b));
}

// Largest root of |x + d v|² = top².
fn distance_to_top_boundary(r: f32, mu: f32) -> f32 {
    let t = atmosphere.top_radius;
    let disc = r * mu * r * mu - (r - t) * (r + t);
    return max(-r * mu + safe_sqrt(disc), 0.0);
}

// Smallest root of |x + d v|² = bottom².
fn distance_to_bottom_boundary(r: f32, mu: f32) -> f32 {
    let disc = r * mu * r * mu - rho_squared(r);
    return max(-r * mu - safe_sqrt(disc), 0.0);
}

fn ray_intersects_ground(r: f32, mu: f32) -> bool {
    return mu < 0.0 && r * mu * r * mu - rho_squared(r) >= 0.0;
}

fn mu_horizon(r: f32) -> f32 {
    return -safe_sqrt(rho_squared(r)) / r;
}

// (radius, zenith cosine) at distance d along (r, μ).
fn point_along_ray(r: f32, mu: f32, d: f32) -> vec2<f32> {
    let r_d = sqrt(max(d * d + 2.0 * r * mu * d + r * r, 0.0));
    var mu_d = 1.0;
    if r_d > 0.0 {
        mu_d = clamp_cosine((r * mu + d) / r_d);
    }
    return vec2<f32>(r_d, mu_d);
}
