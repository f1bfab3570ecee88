// Transmittance and irradiance from the tables: the twins of
// aresky_atmosphere::tables::lookup.

fn optical_depth_to_top_atmosphere_boundary(r: f32, mu: f32) -> vec3<f32> {
    let uv = transmittance_unit_from_r_mu(r, mu);
    return sample_table_2d(optical_depth_texture, uv.x, uv.y, atmosphere.table_dims.xy);
}

// lookup::optical_depth_to_top_atmosphere_boundary with ρ = √(r² − bottom²)
// given (precise near the ground in f32).
fn optical_depth_to_top_atmosphere_boundary_rho(r: f32, rho: f32, mu: f32) -> vec3<f32> {
    let uv = transmittance_unit_from_r_rho_mu(r, rho, mu);
    return sample_table_2d(optical_depth_texture, uv.x, uv.y, atmosphere.table_dims.xy);
}

fn transmittance_to_top_atmosphere_boundary(r: f32, mu: f32) -> vec3<f32> {
    return exp(-optical_depth_to_top_atmosphere_boundary(r, mu));
}

// Transmittance over d metres along (r, μ) from two optical depths to the
// top (reversed rays for rays that meet the ground).
fn transmittance_along_ray(r: f32, mu: f32, d: f32, intersects_ground: bool) -> vec3<f32> {
    let p = point_along_ray(r, mu, d);
    let r_d = clamp_radius(p.x);
    var tau: vec3<f32>;
    if intersects_ground {
        tau = optical_depth_to_top_atmosphere_boundary(r_d, -p.y)
            - optical_depth_to_top_atmosphere_boundary(r, -mu);
    } else {
        tau = optical_depth_to_top_atmosphere_boundary(r, mu)
            - optical_depth_to_top_atmosphere_boundary(r_d, p.y);
    }
    return exp(-max(tau, vec3<f32>(0.0)));
}

// Fraction of the sun disc above the horizon (Bruneton's smoothstep).
fn sun_visible_fraction(r: f32, mu_s: f32) -> f32 {
    return sun_visible_fraction_rho(r, safe_sqrt(rho_squared(r)), mu_s);
}

// lookup::sun_visible_fraction with ρ given (see above).
fn sun_visible_fraction_rho(r: f32, rho: f32, mu_s: f32) -> f32 {
    let sin_theta_h = atmosphere.bottom_radius / r;
    let cos_theta_h = -rho / r;
    let e = sin_theta_h * atmosphere.sun_angular_radius;
    return smoothstep(-e, e, mu_s - cos_theta_h);
}

// AtmosphereModel::transmittance_to_sun (radius clamped to the shell).
fn transmittance_to_sun(r_in: f32, mu_s: f32) -> vec3<f32> {
    let r = clamp_radius(r_in);
    let v = sun_visible_fraction(r, mu_s);
    if v == 0.0 {
        return vec3<f32>(0.0);
    }
    return transmittance_to_top_atmosphere_boundary(r, mu_s) * v;
}

// transmittance_to_sun at radius r (in the shell) with ρ given.
// lookup::transmittance_to_sun with ρ given (see above).
fn transmittance_to_sun_rho(r: f32, rho: f32, mu_s: f32) -> vec3<f32> {
    let v = sun_visible_fraction_rho(r, rho, mu_s);
    if v == 0.0 {
        return vec3<f32>(0.0);
    }
    return exp(-optical_depth_to_top_atmosphere_boundary_rho(r, rho, mu_s)) * v;
}

// AtmosphereModel::transmittance_to_top (0 for rays that meet the ground).
fn transmittance_to_top(r_in: f32, mu: f32) -> vec3<f32> {
    let r = clamp_radius(r_in);
    if ray_intersects_ground(r, mu) {
        return vec3<f32>(0.0);
    }
    return transmittance_to_top_atmosphere_boundary(r, mu);
}

fn irradiance(r: f32, mu_s: f32) -> vec3<f32> {
    let uv = irradiance_unit_from_r_mu_s(r, mu_s);
    return sample_table_2d(irradiance_texture, uv.x, uv.y, atmosphere.table_dims.zw);
}
